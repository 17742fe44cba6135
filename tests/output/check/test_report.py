"""check's human report: what each table shows, at what precision, under which title."""

from __future__ import annotations

import io
from pathlib import Path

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


def _table(text: str, title: str) -> list[list[str]]:
    """The body rows of the table under ``title``: cells split on runs of spaces."""
    lines = text.split(title, 1)[1].splitlines()
    rule = next(n for n, ln in enumerate(lines) if ln.strip().startswith("─"))
    rows = []
    for ln in lines[rule + 1 :]:
        if not ln.strip():
            break
        rows.append(ln.split())
    return rows


MODE_WORDS = {"pitch", "roll-yaw-1", "roll-yaw-2", "ring"}


@pytest.mark.parametrize("config", ["debra-delp-wheel.toml", "debra-delp-damped.toml"])
def test_every_root_with_the_wheel_and_dampers_names_its_mode(config: str) -> None:
    a = _analysis(config)
    text = _report(a)
    rows = _table(text, "All roots λ with")
    assert [r[0] for r in rows if r[0] not in MODE_WORDS] == []
    names = [r[0] for r in rows]
    rings = len(a.case.spacecraft.dampers)
    assert sorted(names) == sorted(
        ["pitch"] * 2 + ["roll-yaw-1"] * 2 + ["roll-yaw-2"] * 2 + ["ring"] * rings
    )
    # The labels agree with the modes table above, whose roots are labelled apart (by
    # their eigenvectors): each mode's frequency is that of its two rows.
    modes = {r[0]: float(r[2]) for r in _table(text, "Characteristic roots λ and modes")}
    for name, re, im in rows:
        if name != "ring":
            assert abs(float(im)) == pytest.approx(modes[name], abs=1.5e-6), name
        else:  # the ring's own root: real, damped
            assert float(im) == 0.0 and float(re) < 0.0


@pytest.mark.parametrize(
    "config", ["debra-delp-wheel.toml", "debra-delp-damped.toml", "psiaki.toml"]
)
def test_every_krein_row_names_its_mode(config: str) -> None:
    a = _analysis(config)
    text = _report(a)
    rows = _table(text, "energy (Krein) sign")
    assert [r[0] for r in rows] == ["roll-yaw-1", "roll-yaw-2"]
    if not a.augmented or not a.case.spacecraft.dampers:
        # No ring: the Krein system is the body's own, so its frequencies are the
        # modes table's, mode by mode.
        modes = {r[0]: r[2] for r in _table(text, "Characteristic roots λ and modes")}
        assert {r[0]: r[1] for r in rows} == {k: modes[k] for k in ("roll-yaw-1", "roll-yaw-2")}


def test_the_rigid_debra_delp_negative_energy_mode_is_roll_yaw_1() -> None:
    # Its rings locked, the damped DeBra–Delp body is the rigid one: the mode the damper
    # destabilizes is its slow roll–yaw mode, at the rigid body's roll-yaw-1 frequency.
    a = _analysis("debra-delp-damped.toml")
    rows = _table(_report(a), "energy (Krein) sign")
    assert rows[0] == ["roll-yaw-1", f"{a.rigid_modes[1].frequency_over_omega:.6f}", "negative"]
    assert rows[1][0::2] == ["roll-yaw-2", "positive"]


@pytest.mark.parametrize(
    ("config", "wheel", "system"),
    [
        ("debra-delp-wheel.toml", True, "with the wheel, the damper locked"),
        ("debra-delp-damped.toml", False, "the damper locked"),
        ("psiaki.toml", False, "rigid body"),
    ],
)
def test_titles_name_the_wheel_only_when_there_is_one(
    config: str, wheel: bool, system: str
) -> None:
    a = _analysis(config)
    report = _report(a)
    text = " ".join(report.split())
    assert ("wheel" in text) == wheel
    lines = [ln.rstrip() for ln in report.splitlines()]
    assert f"Roll–yaw oscillatory modes ({system}): energy (Krein) sign" in lines  # one line
    if a.augmented:
        what = "the wheel and the damper" if wheel else "the damper"
        assert f"Characteristic roots λ and modes, with {what} (rigid body beside)" in text
        states = "the wheel and the damper's state" if wheel else "the damper's state"
        assert f"All roots λ with {states}" in text
        assert f"Stability margin with {what}:" in text


def test_growth_is_written_at_three_figures_without_a_padded_exponent() -> None:
    text = " ".join(_report(_analysis("debra-delp-damped.toml")).split())
    assert "Largest growth rate Re λ/Ω = 0.00797 (8.27e-6 /s): an e-fold in 20 orbits." in text


def _pair(cell: str) -> tuple[float, float]:
    """Parse a modes-table root written as a conjugate pair, ``a±bi``."""
    re, im = cell.rstrip("i").split("±")
    return float(re), float(im)


def test_a_growing_damped_mode_is_written_as_its_conjugate_pair() -> None:
    # With a damper the roots have no ±λ symmetry: the growing roll–yaw mode's partners
    # are its conjugate only, so the table must not write "±(a+bi)", which would also
    # claim a decaying mirror. The listing of every root (with the ring's state) is the
    # authority on which roots exist.
    text = _report(_analysis("debra-delp-damped.toml"))
    modes = {r[0]: r[1] for r in _table(text, "Characteristic roots λ and modes")}
    everything = _table(text, "All roots λ with")
    assert "(" not in modes["roll-yaw-1"]
    re, im = _pair(modes["roll-yaw-1"])
    assert re > 0.0
    listed = [(float(r[1]), float(r[2])) for r in everything if r[0] == "roll-yaw-1"]
    flat = [x for pair in sorted(listed) for x in pair]
    assert flat == pytest.approx([re, -im, re, im], abs=6e-5)
    assert not any(float(r[1]) == pytest.approx(-re, abs=6e-5) for r in everything)


def test_an_undamped_oscillatory_instability_is_written_as_a_quartet() -> None:
    # A conservative system's roots come as ±λ and conjugates: four roots ±(a+bi).
    text = _report(_analysis("roll-yaw-oscillatory.toml"))
    modes = {r[0]: r[1] for r in _table(text, "Characteristic roots λ and modes")}
    assert modes["roll-yaw-1"].startswith("±(") or modes["roll-yaw-2"].startswith("±(")


def test_a_mode_no_damper_reaches_keeps_its_mirror_root(tmp_path: Path) -> None:
    # A yaw ring damps roll–yaw only: the divergent pitch pair is still ±λ, so it is
    # written "±x", while the damped roll–yaw modes are conjugate pairs. Between c = 0
    # (conservative: quartets) and c → 0⁺ every form written is a set of true roots.
    for c in ("0.0", "1e-9"):
        path = tmp_path / f"ring-{c}.toml"
        path.write_text(
            '[spacecraft]\nname = "r"\ninertia_kg_m2 = [100.0, 85.0, 140.0]\n'
            "[orbit]\naltitude_km = 500\n"
            '[[damper]]\nkind = "ring"\naxis = "b3"\ninertia_kg_m2 = 1.0\n'
            f"damping_N_m_s = {c}\n"
        )
        a = analyze(load_case(str(path)))
        modes = {r[0]: r[1] for r in _table(_report(a), "Characteristic roots λ and modes")}
        assert modes["pitch"].startswith("±") and not modes["pitch"].startswith("±(")
        roots = a.roots_over_omega
        for name in ("roll-yaw-1", "roll-yaw-2"):
            cell = modes[name]
            if cell.startswith("±("):  # claims −λ: it must be a root
                re, im = (float(x) for x in cell[2:-2].replace("-", "+-").split("+") if x)
                assert min(abs(roots + complex(re, im))) < 1e-3, (c, name)
            else:
                re, im = _pair(cell)
                assert min(abs(roots - complex(re, im))) < 1e-3, (c, name)


@pytest.mark.parametrize(
    "config", ["debra-delp-wheel.toml", "debra-delp-damped.toml", "cubesat-boom.toml"]
)
def test_every_table_fits_80_columns_uncut(config: str) -> None:
    # rich cuts a cell that does not fit with "…": at 80 columns a number must never be
    # cut (the modes table of a damped body has seven columns). The title rule may
    # shorten a long name and path: it is the first line, not a table.
    from rich.console import Console

    buffer = io.StringIO()
    render(_analysis(config), Console(file=buffer, width=80, no_color=True, force_terminal=False))
    cut = [line for line in buffer.getvalue().splitlines()[1:] if "…" in line]
    assert cut == []


@pytest.mark.parametrize(
    ("seconds", "written"),
    [
        (60.0 * 56.123, "56.12 min"),
        (60.0 * 484.14, "484.14 min"),
        (3600.0 * 33.6, "33.6 h"),
        (86400.0 * 84.02, "84.02 d"),
        (86400.0 * 1.5e5, "1.5e+05 d"),
    ],
)
def test_durations_change_unit_rather_than_widen(seconds: float, written: str) -> None:
    from ggstab.output.check.report import _duration

    assert _duration(seconds) == written
    assert len(written) <= 10
