"""check's human report: what each table shows, at what precision, under which title."""

from __future__ import annotations

import io

import pytest
from helpers import CONFIGS

from ggstab.assess.analysis import Analysis, analyze
from ggstab.config import load_case
from ggstab.output.check.report import moment_texts, render


def _analysis(name: str) -> Analysis:
    return analyze(load_case(str(CONFIGS / name)))


def _report(a: Analysis) -> str:
    from rich.console import Console

    buffer = io.StringIO()
    render(a, Console(file=buffer, width=160, no_color=True, force_terminal=False))
    return buffer.getvalue()


def _row(text: str, label: str) -> str:
    [line] = [ln for ln in text.splitlines() if ln.startswith(label)]
    return line[len(label) :].strip()


def test_a_mass_model_shows_its_mass_and_centre_of_mass() -> None:
    a = _analysis("cubesat-boom.toml")
    text = _report(a)
    # 8 + 0.2 + 0.5 kg; centre of mass (0.2 * 0.55 + 0.5 * 1.05) / 8.7 = 0.0729885 m on b3
    assert _row(text, "mass") == "8.7 kg"
    assert _row(text, "centre of mass") == "(0, 0, 0.07299) m  in body axes (b1, b2, b3)"


def test_a_body_given_by_its_inertia_has_no_mass_rows() -> None:
    text = _report(_analysis("shuttle.toml"))
    assert not [ln for ln in text.splitlines() if ln.startswith(("mass ", "centre of mass "))]


@pytest.mark.parametrize(
    ("config", "expected"),
    [
        # The mass model's computed moments: four figures, not 0.615402298851.
        ("cubesat-boom.toml", ["0.6154", "0.6487", "0.08667"]),
        # Large moments in full, never 1.2e+06.
        ("shuttle.toml", ["1200000", "8800000", "9100000"]),
        ("psiaki.toml", ["95", "110", "20"]),
    ],
)
def test_inertias_read_at_four_significant_figures(config: str, expected: list[str]) -> None:
    text = _report(_analysis(config))
    shown = [_row(text, f"I{n}").split(")", 1)[1].split()[0] for n in (1, 2, 3)]
    assert shown == expected
    assert "e+" not in text.split("Ratios", 1)[0]


def test_moments_that_differ_are_written_differently() -> None:
    # A near-symmetric body: its verdict lives in the sixth figure, which four hide.
    assert moment_texts([100.0001, 100.0, 1.0]) == ["100.0001", "100", "1"]
    assert moment_texts([1.0 + 2**-52, 1.0, 0.5]) == ["1.0000000000000002", "1", "0.5"]
    assert moment_texts([2.0, 2.0, 1.0]) == ["2", "2", "1"]  # equal moments stay equal
