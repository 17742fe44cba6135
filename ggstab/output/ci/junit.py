"""JUnit XML, the test-report format CI systems (GitLab, Jenkins, GitHub) display."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass

from ggstab.output.io.text import xml_text


@dataclass(frozen=True)
class TestCase:
    """One test case: passed, failed (``failure``) or errored (``error``)."""

    name: str
    outcome: str = "passed"  # passed | failure | error
    kind: str = ""  # the type attribute of a failure or error
    message: str = ""
    details: str = ""
    output: str | None = None


def junit_xml(suite: str, cases: Sequence[TestCase]) -> str:
    """Return a JUnit XML document with one test suite.

    Parameters
    ----------
    suite : str
        Suite (and class) name, e.g. ``ggstab.check``.
    cases : sequence of TestCase

    Returns
    -------
    str
        XML 1.0 with a UTF-8 declaration: characters XML cannot hold (controls,
        lone surrogates, U+FFFE/U+FFFF) shown as escapes by
        :func:`~ggstab.output.io.text.xml_text`; ElementTree escapes the rest.
    """
    x = xml_text
    counts = {
        "tests": str(len(cases)),
        "failures": str(sum(c.outcome == "failure" for c in cases)),
        "errors": str(sum(c.outcome == "error" for c in cases)),
    }
    root = ET.Element("testsuites", {"name": "ggstab", **counts})
    ts = ET.SubElement(root, "testsuite", {"name": x(suite), **counts})
    for c in cases:
        case = ET.SubElement(ts, "testcase", classname=x(suite), name=x(c.name))
        if c.outcome != "passed":
            failure = ET.SubElement(case, c.outcome, message=x(c.message), type=x(c.kind))
            failure.text = x(c.details)
        if c.output is not None:
            ET.SubElement(case, "system-out").text = x(c.output)
    ET.indent(root)
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
    )
