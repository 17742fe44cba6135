"""Config validation: every bad input gets a clear message naming key, value and expectation.

The messages are part of the interface (sgp4 tests its TLE errors word for word),
so the texts are asserted exactly.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers import write
from hypothesis import given
from hypothesis import strategies as st

from ggstab.config import MAX_CONFIG_BYTES, load_case
from ggstab.errors import ConfigError


def issues_of(tmp_path: Path, text: str) -> list[str]:
    path = write(tmp_path, "c.toml", text)
    with pytest.raises(ConfigError) as info:
        load_case(path)
    assert info.value.source == str(path)
    return [str(issue) for issue in info.value.issues]


def test_valid_minimal_config_converts_to_si(tmp_path: Path) -> None:
    case = load_case(
        write(
            tmp_path,
            "demo.toml",
            """
[spacecraft]
inertia_kg_m2 = [95, 110.0, 20.0]   # an integer moment is fine
[orbit]
altitude_km = 500
""",
        )
    )
    assert case.spacecraft.name == "demo"  # defaults to the file stem
    np.testing.assert_array_equal(np.diag(case.spacecraft.inertia_tensor_kg_m2), [95, 110, 20])
    assert case.spacecraft.attitude == (0, 1, 2)
    assert case.orbit is not None
    assert case.orbit.body == "Earth"
    # [m], from R_Earth = 6378.1363 km (docs/theory.md, Conventions) plus 500 km
    assert case.orbit.radius_m == pytest.approx(6878.1363e3, rel=1e-15)
    assert case.orbit.altitude_m == pytest.approx(500e3, rel=1e-12)
    mu = 398600.4418e9  # [m^3/s^2]
    assert case.orbit.omega_rad_s == pytest.approx((mu / 6878.1363e3**3) ** 0.5, rel=1e-14)


def test_orbit_forms_agree(tmp_path: Path) -> None:
    """Altitude, radius, period and mean motion describing one orbit give one rate."""
    radius_km = 7000.0
    mu_km3 = 398600.4418
    period_s = 2 * np.pi * (radius_km**3 / mu_km3) ** 0.5
    forms = [
        f"radius_km = {radius_km}",
        f"altitude_km = {radius_km - 6378.1363}",
        f"period_min = {period_s / 60!r}",
        f"mean_motion_rev_per_day = {86400 / period_s!r}",
        f"mu_km3_s2 = {mu_km3}\nbody_radius_km = 6378.1363\naltitude_km = {radius_km - 6378.1363}",
    ]
    rates = []
    for n, form in enumerate(forms):
        case = load_case(
            write(
                tmp_path,
                f"o{n}.toml",
                f"[spacecraft]\ninertia_kg_m2 = [95.0, 110.0, 20.0]\n[orbit]\n{form}\n",
            )
        )
        assert case.orbit is not None
        assert case.orbit.radius_m == pytest.approx(7000e3, rel=1e-12)
        rates.append(case.orbit.omega_rad_s)
    np.testing.assert_allclose(rates, rates[0], rtol=1e-12)


def test_other_bodies_and_attitude(tmp_path: Path) -> None:
    case = load_case(
        write(
            tmp_path,
            "m.toml",
            """
[spacecraft]
inertia_kg_m2 = [95.0, 110.0, 20.0]
[attitude]
along_track = "b3"
orbit_normal = "b1"
radial = "b2"
[orbit]
body = "Mars"
altitude_km = 400
""",
        )
    )
    assert case.spacecraft.attitude == (2, 0, 1)
    np.testing.assert_array_equal(np.diag(case.spacecraft.flight_tensor()), [20, 95, 110])
    assert case.orbit is not None and case.orbit.body == "Mars"
    assert case.orbit.radius_m == pytest.approx(3796.19e3)


def test_unknown_keys_suggest_the_right_one(tmp_path: Path) -> None:
    assert issues_of(
        tmp_path,
        """
[spacecraft]
inertia_kgm2 = [1.0, 2.0, 2.5]
[orbit]
altitude_kn = 500
""",
    ) == [
        "spacecraft.inertia_kgm2: unknown key; did you mean 'inertia_kg_m2'? "
        "(allowed here: name, inertia_kg_m2, inertia_tensor_kg_m2, components)",
        "orbit.altitude_kn: unknown key; did you mean 'altitude_km'? (allowed here: body, "
        "mu_km3_s2, body_radius_km, altitude_km, radius_km, period_min, mean_motion_rev_per_day, "
        "eccentricity, semi_major_axis_km, perigee_altitude_km, inclination_deg, raan_deg, "
        "arg_perigee_deg, mean_anomaly_deg, epoch, tle)",
        "spacecraft: missing mass properties: give inertia_kg_m2 (principal moments about b1, "
        "b2, b3), inertia_tensor_kg_m2 (full 3x3 tensor) or [[spacecraft.components]] "
        "(a mass model)",
        "orbit: expected exactly one of altitude_km, radius_km, period_min, "
        "mean_motion_rev_per_day; got none",
    ]


def test_unknown_top_level_table(tmp_path: Path) -> None:
    issues = issues_of(tmp_path, "[spacecraft]\ninertia_kg_m2 = [2.0, 3.0, 4.0]\n[orbitt]\n")
    assert issues == [
        "orbitt: unknown key; did you mean [orbit]? "
        "(allowed here: schema_version, spacecraft, attitude, orbit, wheel, damper, aero, srp, "
        "magnetic, surface, environment, design)"
    ]
    # Case-insensitive: a capital is a near miss too, named as the table is written.
    issues = issues_of(tmp_path, "[Spacecraft]\ninertia_kg_m2 = [2.0, 3.0, 4.0]\n")
    assert issues == [
        "spacecraft: required table is missing",
        "Spacecraft: unknown key; did you mean [spacecraft]? "
        "(allowed here: schema_version, spacecraft, attitude, orbit, wheel, damper, aero, srp, "
        "magnetic, surface, environment, design)",
    ]
    issues = issues_of(
        tmp_path, "[spacecraft]\ninertia_kg_m2 = [2.0, 3.0, 4.0]\n[orbit]\nAltitude_km = 700.0\n"
    )
    assert any(
        i.startswith("orbit.Altitude_km: unknown key; did you mean 'altitude_km'?") for i in issues
    ), issues


def test_wrong_types_and_values_all_at_once(tmp_path: Path) -> None:
    assert issues_of(
        tmp_path,
        """
[spacecraft]
name = 7
inertia_kg_m2 = [95.0, "110", -20.0]
[orbit]
body = "earht"
altitude_km = true
""",
    ) == [
        "spacecraft.name: expected a string, got 7",
        'spacecraft.inertia_kg_m2[1]: expected a number (kg m^2), got "110" (a string)',
        "spacecraft.inertia_kg_m2[2]: expected a number > 0 (kg m^2), got -20.0",
        "orbit.altitude_km: expected a number (km), got true (a boolean)",
    ]


def test_non_finite_and_zero_moments(tmp_path: Path) -> None:
    assert issues_of(tmp_path, "[spacecraft]\ninertia_kg_m2 = [inf, nan, 0.0]\n") == [
        "spacecraft.inertia_kg_m2[0]: expected a finite number (kg m^2), got inf",
        "spacecraft.inertia_kg_m2[1]: expected a finite number (kg m^2), got nan",
        "spacecraft.inertia_kg_m2[2]: expected a number > 0 (kg m^2), got 0.0",
    ]


def test_wrong_array_length(tmp_path: Path) -> None:
    assert issues_of(tmp_path, "[spacecraft]\ninertia_kg_m2 = [1.0, 2.0]\n") == [
        "spacecraft.inertia_kg_m2: expected an array of 3 values, got 2"
    ]
    assert issues_of(tmp_path, "[spacecraft]\ninertia_kg_m2 = 5.0\n") == [
        "spacecraft.inertia_kg_m2: expected an array (kg m^2), got 5.0"
    ]


def test_triangle_inequality(tmp_path: Path) -> None:
    assert issues_of(tmp_path, "[spacecraft]\ninertia_kg_m2 = [100.0, 300.0, 150.0]\n") == [
        "spacecraft.inertia_kg_m2: moments [100, 300, 150] violate the triangle inequality: "
        "300 > 150 + 100 = 250 (by 50, more than the 5e-10 of the smallest moment allowed "
        "for round-off); no rigid body has these moments (each must be at most the sum of "
        "the other two)"
    ]


def test_flat_plate_is_accepted(tmp_path: Path) -> None:
    """I1 = I2 + I3 exactly (a thin plate normal to b1) is a real, limiting body."""
    case = load_case(write(tmp_path, "p.toml", "[spacecraft]\ninertia_kg_m2 = [0.3, 0.2, 0.1]\n"))
    assert case.spacecraft.name == "p"


def test_tensor_not_symmetric(tmp_path: Path) -> None:
    assert issues_of(
        tmp_path,
        """
[spacecraft]
inertia_tensor_kg_m2 = [[100.0, 1.0, 0.0], [2.0, 100.0, 0.0], [0.0, 0.0, 50.0]]
""",
    ) == ["spacecraft.inertia_tensor_kg_m2: not symmetric: [0][1] = 1 but [1][0] = 2"]


def test_tensor_not_positive_definite(tmp_path: Path) -> None:
    assert issues_of(
        tmp_path,
        """
[spacecraft]
inertia_tensor_kg_m2 = [[100.0, 200.0, 0.0], [200.0, 100.0, 0.0], [0.0, 0.0, 50.0]]
""",
    ) == [
        "spacecraft.inertia_tensor_kg_m2: not positive definite: principal moments "
        "[-100, 50, 300]; every principal moment of a real body is > 0 (a point mass, or "
        "masses on one line, has a zero moment)"
    ]


def test_tensor_violating_triangle_inequality(tmp_path: Path) -> None:
    # Positive definite, but principal moments 10, 20, 100 cannot belong to a body.
    c, s = np.cos(0.3), np.sin(0.3)
    r = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    t = r @ np.diag([10.0, 20.0, 100.0]) @ r.T
    rows = ", ".join("[" + ", ".join(repr(float(v)) for v in row) + "]" for row in t)
    issues = issues_of(tmp_path, f"[spacecraft]\ninertia_tensor_kg_m2 = [{rows}]\n")
    assert len(issues) == 1
    assert issues[0].startswith(
        "spacecraft.inertia_tensor_kg_m2: principal moments [10, 20, 100] "
        "violate the triangle inequality: 100 > 10 + 20 = 30"
    )


def test_tensor_shape(tmp_path: Path) -> None:
    assert issues_of(
        tmp_path,
        """
[spacecraft]
inertia_tensor_kg_m2 = [[100.0, 0.0], [0.0, 100.0, 0.0], [0.0, 0.0, 50.0]]
""",
    ) == ["spacecraft.inertia_tensor_kg_m2[0]: expected an array of 3 values, got 2"]


def test_both_or_neither_inertia(tmp_path: Path) -> None:
    both = """
[spacecraft]
inertia_kg_m2 = [95.0, 110.0, 20.0]
inertia_tensor_kg_m2 = [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]]
"""
    assert issues_of(tmp_path, both) == [
        "spacecraft: give one of inertia_kg_m2, inertia_tensor_kg_m2 or components, "
        "not inertia_kg_m2 and inertia_tensor_kg_m2"
    ]
    assert issues_of(tmp_path, "[spacecraft]\nname = 'x'\n") == [
        "spacecraft: missing mass properties: give inertia_kg_m2 (principal moments about b1, "
        "b2, b3), inertia_tensor_kg_m2 (full 3x3 tensor) or [[spacecraft.components]] "
        "(a mass model)"
    ]


def test_missing_spacecraft_table(tmp_path: Path) -> None:
    assert issues_of(tmp_path, "") == ["spacecraft: required table is missing"]


def test_attitude_must_be_a_permutation(tmp_path: Path) -> None:
    assert issues_of(
        tmp_path,
        """
[spacecraft]
inertia_kg_m2 = [95.0, 110.0, 20.0]
[attitude]
along_track = "b1"
radial = "b1"
""",
    ) == [
        "attitude: b1 is on both along_track and radial; each body axis goes on "
        "exactly one orbit axis"
    ]
    assert issues_of(
        tmp_path,
        """
[spacecraft]
inertia_kg_m2 = [95.0, 110.0, 20.0]
[attitude]
radial = "z"
""",
    ) == ["attitude.radial: expected one of 'b1', 'b2' or 'b3', got \"z\" (a string)"]


def test_orbit_errors(tmp_path: Path) -> None:
    base = "[spacecraft]\ninertia_kg_m2 = [95.0, 110.0, 20.0]\n[orbit]\n"
    assert issues_of(tmp_path, base + 'body = "earht"\naltitude_km = 500\n') == [
        'orbit.body: unknown central body "earht"; expected one of earth, moon, mars '
        "(did you mean 'earth'?), or give mu_km3_s2 and body_radius_km"
    ]
    assert issues_of(tmp_path, base + "altitude_km = -5\n") == [
        "orbit.altitude_km: expected a number > 0 (km, above the surface of Earth), got -5"
    ]
    assert issues_of(tmp_path, base + 'body = "moon"\nradius_km = 1000\n') == [
        "orbit.radius_km: orbit radius 1000.0 km is below the surface of Moon (radius 1737.4 km)"
    ]
    assert issues_of(tmp_path, base + "period_min = 60\n") == [
        # r = (mu T^2 / 4 pi^2)^(1/3) = (398600.4418 * 3600^2 / 39.478)^(1/3) = 5076.9 km
        "orbit.period_min: orbit radius 5076.9 km (from period_min = 60) is below the "
        "surface of Earth (radius 6378.1 km)"
    ]
    assert issues_of(tmp_path, base + "altitude_km = 500\nperiod_min = 90\n") == [
        "orbit: expected exactly one of altitude_km, radius_km, period_min, "
        "mean_motion_rev_per_day; got altitude_km, period_min"
    ]
    assert issues_of(tmp_path, base + "mu_km3_s2 = 1000.0\naltitude_km = 50\n") == [
        "orbit.altitude_km: altitude needs the body's radius: add body_radius_km, "
        "or give radius_km"
    ]
    assert issues_of(tmp_path, base + 'body = "mars"\nmu_km3_s2 = 1.0\nradius_km = 9e3\n') == [
        "orbit.mu_km3_s2: give either body or mu_km3_s2 (with body_radius_km), not both"
    ]


@pytest.mark.parametrize(
    ("version", "shown"),
    [("2", "2"), ("1.0", "1.0"), ("true", "true (a boolean)"), ('"1"', '"1" (a string)')],
)
def test_schema_version(tmp_path: Path, version: str, shown: str) -> None:
    """Only the integer 1: pydantic's Literal[1] alone accepts 1.0 and true (equal to 1)."""
    assert issues_of(
        tmp_path, f"schema_version = {version}\n[spacecraft]\ninertia_kg_m2 = [2.0, 3.0, 4.0]\n"
    ) == [f"schema_version: expected the integer 1, got {shown}"]


def test_malformed_toml_reports_line_and_column(tmp_path: Path) -> None:
    issues = issues_of(tmp_path, '[spacecraft]\nname = "x" y\n')
    assert len(issues) == 1
    assert issues[0].startswith("invalid TOML: ")
    assert "(at line 2, column 12)" in issues[0]


def test_unreadable_files(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="no such file"):
        load_case(tmp_path / "missing.toml")
    with pytest.raises(ConfigError, match="is a directory, expected a TOML file"):
        load_case(tmp_path)
    big = tmp_path / "big.toml"
    big.write_bytes(b"#" * (MAX_CONFIG_BYTES + 1))
    with pytest.raises(ConfigError, match=f"config files are limited to {MAX_CONFIG_BYTES} bytes"):
        load_case(big)
    latin = tmp_path / "latin.toml"
    latin.write_bytes(b'[spacecraft]\nname = "caf\xe9"\n')
    with pytest.raises(ConfigError, match="not UTF-8 text"):
        load_case(latin)


def test_error_text_lists_every_problem_under_the_file(tmp_path: Path) -> None:
    path = write(tmp_path, "c.toml", "[spacecraft]\ninertia_kg_m2 = [inf, nan, 1.0]\n")
    with pytest.raises(ConfigError) as info:
        load_case(path)
    assert str(info.value).splitlines() == [
        f"{path}: 2 problems",
        "  spacecraft.inertia_kg_m2[0]: expected a finite number (kg m^2), got inf",
        "  spacecraft.inertia_kg_m2[1]: expected a finite number (kg m^2), got nan",
    ]


def test_attitude_duplicate_through_a_default(tmp_path: Path) -> None:
    assert issues_of(
        tmp_path,
        """
[spacecraft]
inertia_kg_m2 = [95.0, 110.0, 20.0]
[attitude]
along_track = "b2"
""",
    ) == [
        "attitude: b2 is on both along_track and orbit_normal (orbit_normal by default: give "
        "all three axes); each body axis goes on exactly one orbit axis"
    ]


def test_huge_and_empty_values(tmp_path: Path) -> None:
    assert issues_of(
        tmp_path, '[spacecraft]\nname = ""\ninertia_kg_m2 = [1.7e308, 1.0, 1.0]\n'
    ) == [
        "spacecraft.name: expected a non-empty string",
        "spacecraft.inertia_kg_m2[0]: expected a number from 1e-30 to 1e30 (kg m^2), got 1.7e+308",
    ]


def test_byte_order_mark_is_accepted(tmp_path: Path) -> None:
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf[spacecraft]\ninertia_kg_m2 = [95.0, 110.0, 20.0]\n")
    assert load_case(path).spacecraft.name == "bom"


def test_component_errors(tmp_path: Path) -> None:
    assert issues_of(
        tmp_path,
        """
[[spacecraft.components]]
name = "bus"
shape = "boxx"
mass_kg = 4.0
[[spacecraft.components]]
shape = "rod"
mass_kg = -0.1
lenght_m = 3.0
[[spacecraft.components]]
mass_kg = 1
""",
    ) == [
        "spacecraft.components[0].shape: expected one of point, box, cylinder, rod, plate, boom, "
        "got \"boxx\" (did you mean 'box'?)",
        "spacecraft.components[1].mass_kg: expected a number > 0 (kg), got -0.1",
        "spacecraft.components[1].length_m: required key is missing",
        "spacecraft.components[1].lenght_m: unknown key; did you mean 'length_m'? (allowed "
        "here: name, mass_kg, position_m, orientation_deg, shape, length_m, diameter_m)",
        "spacecraft.components[2].shape: required key is missing; expected one of point, box, "
        "cylinder, rod, plate, boom",
    ]
    assert issues_of(
        tmp_path,
        """
[[spacecraft.components]]
shape = "point"
mass_kg = 1.0
[[spacecraft.components]]
shape = "point"
mass_kg = 1.0
position_m = [0.0, 0.0, 2.0]
""",
    ) == [
        "spacecraft.components: not positive definite: the components' principal "
        "moments [0, 2, 2]; every principal moment of a real body is > 0 (a point mass, or "
        "masses on one line, has a zero moment)"
    ]
    assert issues_of(
        tmp_path,
        """
[[spacecraft.components]]
name = "a"
shape = "box"
mass_kg = 1.0
size_m = [1.0, 2.0, 3.0]
[[spacecraft.components]]
name = "a"
shape = "point"
mass_kg = 1.0
""",
    ) == [
        'spacecraft.components: name "a" is used by components [0], [1]; names must be '
        "unique (sweeps address components by name)"
    ]


def test_a_component_of_unknown_shape_still_gets_its_other_keys_checked(tmp_path: Path) -> None:
    text = (
        '[spacecraft]\n[[spacecraft.components]]\nshape = "blob"\nmass_kg = -1\n'
        'position_m = [0, "x", 0]\n'
    )
    assert issues_of(tmp_path, text) == [
        "spacecraft.components[0].shape: expected one of point, box, cylinder, rod, plate, boom, "
        "got \"blob\" (did you mean 'box'?)",
        "spacecraft.components[0].mass_kg: expected a number > 0 (kg), got -1",
        'spacecraft.components[0].position_m[1]: expected a number (m), got "x" (a string)',
    ]


# --- refused numbers are echoed exactly -------------------------------------------------


def test_a_refused_number_is_shown_with_the_digits_that_refuse_it(tmp_path: Path) -> None:
    # 0.9900001 against a limit of 0.99 was printed "got 0.99" (%g keeps 6 digits).
    orbit = "[orbit]\nsemi_major_axis_km = 8000.0\neccentricity = {e}\n"
    body = "[spacecraft]\ninertia_kg_m2 = [150.0, 99.0, 102.0]\n"
    [issue] = issues_of(tmp_path, body + orbit.format(e="0.9900001"))
    assert issue.startswith("orbit.eccentricity: expected at most 0.99, got 0.9900001: ")
    [issue] = issues_of(tmp_path, body + orbit.format(e="1.0000000000000002"))
    assert "got 1.0000000000000002" in issue
    [issue] = issues_of(tmp_path, body + "[orbit]\naltitude_km = -1e-7\n")
    assert issue.endswith("got -1e-7")


@pytest.mark.parametrize(
    ("x", "text"),
    [(0.9900001, "0.9900001"), (1e30, "1e30"), (1e-30, "1e-30"), (2.0, "2"), (-0.5, "-0.5"),
     (1e16, "1e16"), (123456789.125, "123456789.125"), (0.1 + 0.2, "0.30000000000000004")],
)  # fmt: skip
def test_message_numbers_are_short_and_exact(x: float, text: str) -> None:
    from ggstab.config.messages import number

    assert number(x) == text


@given(st.floats(allow_nan=False, allow_infinity=False))
def test_message_numbers_read_back_as_the_same_float(x: float) -> None:
    from ggstab.config.messages import number

    assert float(number(x)) == x
