"""JUnit XML, the test-report format CI systems (GitLab, Jenkins, GitHub) display."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass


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
        XML with a UTF-8 declaration (escaping done by ElementTree).
    """
    counts = {
        "tests": str(len(cases)),
        "failures": str(sum(c.outcome == "failure" for c in cases)),
        "errors": str(sum(c.outcome == "error" for c in cases)),
    }
    root = ET.Element("testsuites", {"name": "ggstab", **counts})
    ts = ET.SubElement(root, "testsuite", {"name": suite, **counts})
    for c in cases:
        case = ET.SubElement(ts, "testcase", classname=suite, name=c.name)
        if c.outcome != "passed":
            ET.SubElement(case, c.outcome, message=c.message, type=c.kind).text = c.details
        if c.output is not None:
            ET.SubElement(case, "system-out").text = c.output
    ET.indent(root)
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
    )
