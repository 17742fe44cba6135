"""Load a sweep spec (TOML), reporting every problem at once.

::

    [sweep]
    name = "boom length study"
    base = "cubesat.toml"          # a config file (relative to the spec), or [base] inline
    mode = "grid"                  # grid (every combination), zip (together), monte-carlo
    samples = 10000                # monte-carlo: number of cases
    seed = 2026                    # monte-carlo: reproducible draws

    [[sweep.parameters]]
    path = "spacecraft.components.boom.length_m"
    range = { start = 0.5, stop = 8.0, num = 76 }     # or values = [...], scale = "log"

    [simulation]                   # optional: simulate every valid case too
    orbits = 5
    angles_deg = [1.0, 1.0, 1.0]   # yaw, pitch, roll; rates_deg_s = [0, 0, 0]
    samples_per_orbit = 100        # or sample_s

    [requirement]
    min_stable_fraction = 0.95     # or all_stable = true; and/or all_bounded = true,
    max_cone_deg = 20, min_upright_fraction = 0.99 (these need [simulation])
"""

from __future__ import annotations

import math
import os
import stat
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import ValidationError

from ggstab.config import case_from_dict, read_toml
from ggstab.config.messages import issues_from_pydantic, number, quoted
from ggstab.domain import Case, SimulationSettings
from ggstab.errors import ConfigError, ConfigIssue
from ggstab.sweep.derived import derived_paths
from ggstab.sweep.paths import NumericPath, resolve
from ggstab.sweep.schema import ParameterModel, SimulationModel, SpecModel, SweepTable
from ggstab.sweep.spec import (
    MAX_INDEX,
    Distribution,
    Parameter,
    Requirement,
    SweepSimulation,
    SweepSpec,
    ValueList,
    ValueRange,
    Values,
)

#: What each distribution takes (every other key given with it is an error).
DISTRIBUTION_KEYS = {
    "normal": ("mean", "std", "rel_std"),
    "truncnormal": ("mean", "std", "rel_std", "low", "high"),
    "uniform": ("low", "high", "rel_half_width"),
}
_TAKES = {
    "normal": "mean (default: the base value) and std or rel_std",
    "truncnormal": "mean (default: the base value), std or rel_std, and low and/or high",
    "uniform": "low and high, or rel_half_width",
}
_MC_KEYS = ("distribution", "mean", "std", "rel_std", "low", "high", "rel_half_width")


def load_spec(path: str | Path) -> SweepSpec:
    """Read and validate a sweep spec, reporting every problem at once.

    Parameters
    ----------
    path : str or Path
        The spec (TOML).

    Returns
    -------
    SweepSpec

    Raises
    ------
    ConfigError
        For the spec, or for its base config (named by its own path).
    """
    source = str(path)
    data = read_toml(source)
    if "problem" in data and "sweep" not in data:
        raise ConfigError(
            source,
            [
                ConfigIssue(
                    "",
                    "this is a design spec, not a sweep spec: run it with ggstab design "
                    "(a sweep spec has a [sweep] table)",
                )
            ],
        )
    if "spacecraft" in data and "sweep" not in data:
        raise ConfigError(
            source,
            [
                ConfigIssue(
                    "",
                    (
                        "this is a spacecraft config, not a sweep spec: a spec has a [sweep] "
                        "table naming it as base (see the docs: commands/sweep)"
                    ),
                )
            ],
        )
    try:
        model = SpecModel.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(
            source, issues_from_pydantic(exc.errors(include_url=False), SpecModel)
        ) from None
    table = model.sweep
    issues: list[ConfigIssue] = []
    base = spec_base(source, "sweep.base", table.base, model.base)
    # The base's relations are the base's: its own file (or base. keys) names them.
    derived = derived_paths(base, "base." if table.base is None else "")

    simulation = None
    sim_issues: list[ConfigIssue] = []
    sim_at = len(issues)  # the [simulation] table's issues come before the parameters'
    if model.simulation is not None:
        simulation, sim_issues = spec_simulation(model.simulation, base)
    parameters = []
    for n, p in enumerate(table.parameters):
        key = f"sweep.parameters[{n}]"
        try:
            numeric = resolve(base, p.path, simulation)
        except ValueError as exc:
            issues.append(ConfigIssue(f"{key}.path", str(exc)))
            continue
        if numeric.target[:2] == ("simulation", "rates") and base.orbit is None:
            issues.append(
                ConfigIssue(
                    f"{key}.path",
                    f"{numeric.text}: initial rates in deg/s need the orbit rate, but the "
                    "base has no [orbit] table (add one, e.g. [orbit] altitude_km = 700)",
                )
            )
            continue
        setter = next((d for d in derived if d.path.target == numeric.target), None)
        if setter is not None:
            names = " or ".join(f"design.{v}" for v in sorted(setter.expression.names))
            instead = f"vary the variable ({names})" if names else "it reads no variable"
            issues.append(
                ConfigIssue(
                    f"{key}.path",
                    f"{numeric.text} is set by [design.set] from "
                    f"{quoted(setter.expression.text)}; {instead}",
                )
            )
            continue
        param, problems = _parameter(p, numeric, table.mode, key)
        issues += problems
        if param is not None:
            parameters.append(param)
    if simulation is not None and model.simulation is not None:
        # The default sampling follows the fastest start rate any case can have, as
        # simulate's does (its paths were resolved against the first settings, whose
        # start is the same).
        faster = rate_samples_per_orbit(model.simulation, base, parameters)
        if faster is not None:
            simulation, sim_issues = spec_simulation(model.simulation, base, faster)
    issues[sim_at:sim_at] = sim_issues
    paths = [p.path.text for p in parameters]
    for dup in sorted({t for t in paths if paths.count(t) > 1}):
        issues.append(ConfigIssue("sweep.parameters", f"path {dup} is given more than once"))
    issues += _mode_issues(table, parameters)
    issues += _rod_size_issues([*parameters, *(Parameter(d.path) for d in derived)])
    if model.simulation is not None and model.simulation.sample_s is not None:
        moved = [*(p.path for p in parameters), *(d.path for d in derived)]
        orbit = next((p.text for p in moved if p.target[0] == "orbit"), None)
        if orbit is not None:
            issues.append(
                ConfigIssue(
                    "simulation.sample_s",
                    f"the sweep varies {orbit}, so a sample interval in s would give each "
                    "case its own number of samples, but the cases of a chunk are simulated "
                    "as one batch with the same number; give samples_per_orbit instead",
                )
            )
    requirement = Requirement()
    if model.requirement is not None:
        r = model.requirement
        if r.all_stable and r.min_stable_fraction is not None:
            issues.append(
                ConfigIssue("requirement", "give all_stable or min_stable_fraction, not both")
            )
        gates = {
            "all_bounded": bool(r.all_bounded),
            "max_cone_deg": r.max_cone_deg is not None,
            "min_upright_fraction": r.min_upright_fraction is not None,
            "max_settling_days": r.max_settling_days is not None,
        }
        if model.simulation is None:
            issues += [
                ConfigIssue(
                    f"requirement.{key}",
                    f"{key} = {_given(getattr(r, key))} needs a [simulation] table: "
                    "without one no case is simulated",
                )
                for key, given in gates.items()
                if given
            ]
        if (
            r.max_settling_days is not None
            and model.simulation is not None
            and base.magnetic_dampers is None
        ):
            issues.append(
                ConfigIssue(
                    "requirement.max_settling_days",
                    f"max_settling_days = {_given(r.max_settling_days)} is judged on the "
                    "measured settling of magnetic damping, but the base has no "
                    '[[damper]] kind = "hysteresis" or "eddy"',
                )
            )
        if r.allow_yaw_free is not None and not r.all_bounded:
            issues.append(
                ConfigIssue(
                    "requirement.allow_yaw_free",
                    f"allow_yaw_free = {_given(r.allow_yaw_free)} qualifies all_bounded, "
                    "which is not set: add all_bounded = true (or remove allow_yaw_free)",
                )
            )
        if r.max_pointing_error_deg is not None and base.disturbances is None:
            issues.append(
                ConfigIssue(
                    "requirement.max_pointing_error_deg",
                    f"max_pointing_error_deg = {_given(r.max_pointing_error_deg)} needs a "
                    "pointing budget: the base names no disturbance ([aero], [srp], "
                    "[magnetic] or [[surface]])",
                )
            )
        requirement = Requirement(
            bool(r.all_stable),
            r.min_stable_fraction,
            bool(r.all_bounded),
            r.max_cone_deg,
            r.min_upright_fraction,
            r.allow_yaw_free is not False,
            r.max_pointing_error_deg,
            r.max_settling_days,
        )
    if issues:
        raise ConfigError(source, issues)
    spec = SweepSpec(
        source=source,
        name=table.name or Path(source).stem,
        mode=table.mode,
        base=base,
        parameters=tuple(parameters),
        samples=table.samples or 0,
        seed=table.seed if table.seed is not None else 0,
        requirement=requirement,
        simulation=simulation,
        derived=derived,
    )
    # Counted from the spec (lazy ranges): no value array exists yet.
    if spec.n_cases > MAX_INDEX:
        where = "sweep.samples" if table.mode == "monte-carlo" else "sweep.parameters"
        raise ConfigError(
            source,
            [
                ConfigIssue(
                    where,
                    f"{spec.n_cases} cases; a sweep numbers its cases as 64-bit integers, "
                    f"so it can have at most {MAX_INDEX}",
                )
            ],
        )
    return spec


#: Standard deviations of a normal distribution a start rate's sampling covers: all
#: but 6e-5 of the draws (the few beyond get 15 or more samples a turn, not 20).
RATE_SIGMAS = 4.0


def rate_samples_per_orbit(
    table: SimulationModel, base: Case, parameters: list[Parameter]
) -> int | None:
    """Return the default samples per orbit for the fastest start rate, if above the floor.

    As ``simulate`` samples a run (:func:`~ggstab.simulate.resolution.fastest_motion`):
    a start turning at ω needs :data:`~ggstab.simulate.resolution.SAMPLES_PER_PERIOD`
    samples per turn. Every case of a sweep has the same samples (a chunk is one
    batch), so the rate is the largest any case can start with: a listed value, the
    end of a range or of a uniform or truncated window, or a normal's mean plus
    :data:`RATE_SIGMAS` standard deviations, per axis, combined as a vector. None when
    the spec gives its sampling, the base has no orbit, or the floor suffices.
    """
    from ggstab.simulate.resolution import (
        FLOOR_SAMPLES_PER_ORBIT,
        START_RATE,
        FastestMode,
        default_samples_per_orbit,
    )
    from ggstab.simulate.run import MAX_SAMPLE_POINTS

    if table.samples_per_orbit is not None or table.sample_s is not None or base.orbit is None:
        return None
    bound = [abs(r) for r in table.rates_deg_s]
    for p in parameters:
        if p.path.target[:2] != ("simulation", "rates"):
            continue
        i = int(p.path.target[2])
        if p.values is not None:
            bound[i] = max(abs(p.values.min()), abs(p.values.max()))
        elif p.distribution is not None:
            d = p.distribution
            low, high = d.low, d.high
            if d.kind != "uniform":
                low = max(low, d.mean - RATE_SIGMAS * d.std)
                high = min(high, d.mean + RATE_SIGMAS * d.std)
            bound[i] = max(abs(low), abs(high))
    rate = math.radians(math.hypot(*bound)) / base.orbit.omega_rad_s
    mode = FastestMode(START_RATE, rate)
    chosen = default_samples_per_orbit(mode, table.orbits, MAX_SAMPLE_POINTS).samples_per_orbit
    return chosen if chosen > FLOOR_SAMPLES_PER_ORBIT else None


def spec_simulation(
    table: SimulationModel, base: Case, default_per_orbit: int = 100
) -> tuple[SweepSimulation, list[ConfigIssue]]:
    """Return a spec's ``[simulation]`` in SI (degrees become radians here, once).

    ``default_per_orbit`` is the sampling when the spec gives none.
    """
    # Imported here: a spec without [simulation] does not load the integrator.
    from ggstab.simulate.run import MAX_SAMPLE_POINTS, sample_grid

    issues = []
    omega = base.orbit.omega_rad_s if base.orbit is not None else None
    if table.samples_per_orbit is not None and table.sample_s is not None:
        issues.append(ConfigIssue("simulation", "give samples_per_orbit or sample_s, not both"))
    if not table.settle_from_deg > table.settle_to_deg:
        issues.append(
            ConfigIssue(
                "simulation.settle_to_deg",
                f"expected less than settle_from_deg ({table.settle_from_deg:g}), got "
                f"{table.settle_to_deg:g}: the settling is from one to the other",
            )
        )
    if omega is None and any(r != 0.0 for r in table.rates_deg_s):
        issues.append(
            ConfigIssue(
                "simulation.rates_deg_s",
                f"initial rates {_listed(table.rates_deg_s)} deg/s need the orbit rate, but "
                "the base has no [orbit] table (add one, e.g. [orbit] altitude_km = 700)",
            )
        )
    if omega is None and table.sample_s is not None:
        issues.append(
            ConfigIssue(
                "simulation.sample_s",
                "a sample interval in s needs the orbit rate, but the base has no [orbit] "
                "table; give samples_per_orbit instead",
            )
        )
    per_orbit = table.samples_per_orbit
    if per_orbit is None and table.sample_s is None:
        per_orbit = default_per_orbit
    angles, rates = _triple(table.angles_deg), _triple(table.rates_deg_s)
    settings = SimulationSettings(
        orbits=table.orbits,
        angles_rad=_triple([math.radians(a) for a in angles]),
        rates_rad_s=_triple([math.radians(r) for r in rates]),
        samples_per_orbit=per_orbit,
        sample_s=table.sample_s if per_orbit is None else None,
        rtol=table.rtol,
        settle_from_deg=table.settle_from_deg,
        settle_to_deg=table.settle_to_deg,
    )
    spacing, n_samples = math.nan, 0
    if per_orbit is not None and per_orbit > MAX_SAMPLE_POINTS:
        issues.append(
            ConfigIssue(
                "simulation.samples_per_orbit",
                f"expected a number <= {MAX_SAMPLE_POINTS}, got {per_orbit}",
            )
        )
    elif per_orbit is not None or omega is not None:
        spacing, n_samples = sample_grid(settings, omega)
        every = (
            f"{per_orbit} per orbit"
            if per_orbit is not None or table.sample_s is None
            else f"every {number(table.sample_s)} s"
        )
        if n_samples > MAX_SAMPLE_POINTS:
            issues.append(
                ConfigIssue(
                    "simulation",
                    f"{n_samples} samples per case ({number(table.orbits)} orbits, {every}); "
                    "at most "
                    f"{MAX_SAMPLE_POINTS}: use fewer orbits or a longer sample interval",
                )
            )
        elif n_samples < 2:
            issues.append(
                ConfigIssue(
                    "simulation.orbits",
                    f"{number(table.orbits)} orbits, sampled {every}, is shorter than one sample "
                    "interval; simulate longer or sample more often",
                )
            )
    issues.extend(_step_issues(settings, omega, base.magnetic_dampers is not None))
    return SweepSimulation(settings, angles, rates, spacing, n_samples), issues


def _step_issues(
    settings: SimulationSettings, omega: float | None, damped: bool = False
) -> list[ConfigIssue]:
    """Refuse a run each case would need more integrator steps for than the limit.

    With magnetic dampers (``damped``) the estimate is ``simulate``'s for a forced run,
    :data:`~ggstab.simulate.budget.DISTURBED_FACTOR` times the free motion's.
    """
    from ggstab.simulate.budget import DISTURBED_FACTOR, MAX_ESTIMATED_STEPS, step_estimate

    speed = math.hypot(*settings.rates_rad_s) / omega if omega else 0.0
    estimate = float(step_estimate(settings.orbits, settings.rtol, speed))
    if damped:
        estimate *= DISTURBED_FACTOR
    if estimate <= MAX_ESTIMATED_STEPS:
        return []
    return [
        ConfigIssue(
            "simulation.orbits",
            f"each case needs about {estimate:.3g} integrator steps ({settings.orbits:g} "
            f"orbits at about {estimate / settings.orbits:.3g} steps per orbit, rtol "
            f"{settings.rtol:g}); the limit is {MAX_ESTIMATED_STEPS:,} steps per case: "
            "use fewer orbits or a looser rtol",
        )
    ]


def _given(value: bool | float) -> str:
    """Return a requirement's value as written in TOML (``true``, ``15``)."""
    return ("true" if value else "false") if isinstance(value, bool) else number(value)


def _triple(values: list[float]) -> tuple[float, float, float]:
    a, b, c = values
    return (float(a), float(b), float(c))


def _listed(values: list[float]) -> str:
    return "[" + ", ".join(f"{number(v)}" for v in values) + "]"


def spec_base(source: str, key: str, text: str | None, inline: dict[str, Any] | None) -> Case:
    """Return a spec's base spacecraft: the config file it names, or its inline ``[base]``.

    Parameters
    ----------
    source : str
        The spec, whose messages these are.
    key : str
        The key naming the base file (``sweep.base``, ``problem.base``).
    text : str or None
        That key's value: a config relative to the spec.
    inline : dict or None
        The spec's ``[base]`` tables instead (their keys reported under ``base.``).

    Raises
    ------
    ConfigError
        Neither or both given, a file that is not a config (a directory, a spec), or
        the base's own problems (under its file, or under ``base.`` inline).
    """
    if (text is None) == (inline is None):
        raise ConfigError(
            source,
            [
                ConfigIssue(
                    key,
                    f'give the base spacecraft either as {key} = "config.toml" or as an '
                    "inline [base] table (not both)",
                )
            ],
        )
    if text is None:
        assert inline is not None
        tables = inline
        return _prefixed(lambda: case_from_dict(tables, source, default_name="base"), "base.")
    base_path = base_file(source, text, key)
    base_data = read_toml(str(base_path))
    if "sweep" in base_data or "problem" in base_data:
        kind = "a sweep spec" if "sweep" in base_data else "a design spec"
        raise ConfigError(
            source, [ConfigIssue(key, f"{quoted(text, None)} is {kind}, not a spacecraft config")]
        )
    return case_from_dict(base_data, str(base_path), base_path.stem)


def _prefixed(build: Any, prefix: str) -> Case:
    try:
        return build()  # type: ignore[no-any-return]
    except ConfigError as exc:
        raise ConfigError(
            exc.source,
            [ConfigIssue(prefix + i.key if i.key else prefix[:-1], i.message) for i in exc.issues],
            omitted=exc.omitted,
        ) from None


def base_file(source: str, text: str, key: str = "sweep.base") -> Path:
    """Return the base config file a spec names, or explain why it cannot be one.

    ``key`` names the spec's key in the messages (a design spec's ``problem.base``).
    """
    base_path = Path(source).parent / text

    def issue(why: str) -> ConfigError:
        return ConfigError(source, [ConfigIssue(key, f"{quoted(text, None)} {why}")])

    try:
        mode = base_path.stat().st_mode
        itself = os.path.samefile(base_path, source)
    except (OSError, ValueError):  # missing, unreadable, or a NUL in the name
        raise issue(
            f"is not a file (looked for {base_path}); the path is relative to the spec"
        ) from None
    if stat.S_ISDIR(mode):
        raise issue(f"is a directory (looked for {base_path}); give the base config file")
    if not stat.S_ISREG(mode):
        raise issue(f"is not a regular file (looked for {base_path}); give the base config file")
    if itself:
        raise issue("is this spec itself; give the spacecraft config it varies")
    return base_path


def _parameter(
    p: ParameterModel, numeric: NumericPath, mode: str, key: str
) -> tuple[Parameter | None, list[ConfigIssue]]:
    grid_keys = [k for k in ("values", "range") if getattr(p, k) is not None]
    mc_keys = [k for k in _MC_KEYS if getattr(p, k) is not None]
    if mode == "monte-carlo":
        if grid_keys:
            return None, [
                ConfigIssue(
                    f"{key}.{grid_keys[0]}",
                    ("monte-carlo parameters take a distribution, not values or a range"),
                )
            ]
        if numeric.integer:
            return None, [
                ConfigIssue(
                    f"{key}.path",
                    f"{numeric.text} takes whole numbers only, which a distribution does "
                    'not draw: sweep it in mode = "grid" or "zip" with its values, or run one '
                    "Monte Carlo per value",
                )
            ]
        return _distribution(p, numeric, key)
    if mc_keys:
        return None, [
            ConfigIssue(
                f"{key}.{k}",
                (
                    f"{mode} parameters take values or a range; distributions need "
                    'mode = "monte-carlo"'
                ),
            )
            for k in mc_keys
        ]
    if len(grid_keys) != 1:
        return None, [ConfigIssue(key, "give exactly one of values or range")]
    values: Values
    if p.values is not None:
        if not p.values:
            return None, [ConfigIssue(f"{key}.values", "empty: give at least one value")]
        values = ValueList(np.array(p.values, dtype=np.float64))
    else:
        r = p.range
        assert r is not None
        if r.num < 1:
            return None, [ConfigIssue(f"{key}.range.num", f"expected at least 1, got {r.num}")]
        if r.stop < r.start or (r.stop == r.start and r.num > 1):
            return None, [
                ConfigIssue(
                    f"{key}.range",
                    (
                        f"empty or reversed: start = {number(r.start)}, "
                        f"stop = {number(r.stop)}; expected "
                        "start < stop"
                    ),
                )
            ]
        if r.scale == "log" and r.start <= 0.0:
            return None, [
                ConfigIssue(
                    f"{key}.range.start", f"a log range needs start > 0, got {number(r.start)}"
                )
            ]
        if not math.isfinite(r.stop - r.start):
            return None, [
                ConfigIssue(
                    f"{key}.range",
                    (
                        f"start = {number(r.start)} to stop = {number(r.stop)} spans more "
                        "than the largest "
                        "float; narrow the range"
                    ),
                )
            ]
        # Kept lazy: the values of a chunk are computed when it is evaluated, so the
        # case count is known (and limited) before any array exists.
        values = ValueRange(r.start, r.stop, r.num, r.scale)
    if numeric.integer and not _whole(values):
        return None, [
            ConfigIssue(
                f"{key}.{grid_keys[0]}",
                f"{numeric.text} takes whole numbers only; "
                + (
                    "a log range does not give them: list the values"
                    if isinstance(values, ValueRange) and values.scale == "log"
                    else "give whole values (a range from a whole start in whole steps)"
                ),
            )
        ]
    if numeric.positive and values.min() <= 0.0:
        return None, [
            ConfigIssue(
                key, (f"{numeric.text} must be > 0, but the values reach {number(values.min())}")
            )
        ]
    if numeric.nonnegative and values.min() < 0.0:
        return None, [
            ConfigIssue(
                key, (f"{numeric.text} must be >= 0, but the values reach {number(values.min())}")
            )
        ]
    if numeric.bounds is not None:
        low, high = numeric.bounds
        if values.min() < low or values.max() > high:
            return None, [
                ConfigIssue(
                    key,
                    f"{numeric.text} must be from {number(low)} to {number(high)}, but the "
                    f"values reach {number(values.min() if values.min() < low else values.max())}",
                )
            ]
    return Parameter(numeric, values=values), []


def _distribution(
    p: ParameterModel, numeric: NumericPath, key: str
) -> tuple[Parameter | None, list[ConfigIssue]]:
    base = numeric.base_value
    kind = p.distribution
    if kind is None:
        return None, [
            ConfigIssue(
                f"{key}.distribution", ("required for monte-carlo: normal, uniform or truncnormal")
            )
        ]
    issues = []
    for k in _MC_KEYS[1:]:
        if getattr(p, k) is not None and k not in DISTRIBUTION_KEYS[kind]:
            bounds = kind == "normal" and k in ("low", "high")
            hint = '; for bounds use distribution = "truncnormal"' if bounds else ""
            issues.append(
                ConfigIssue(
                    f"{key}.{k}", f"{kind} does not take {k}; it takes {_TAKES[kind]}{hint}"
                )
            )
    if issues:
        return None, issues
    if kind == "uniform":
        if p.rel_half_width is not None:
            if p.low is not None or p.high is not None:
                return None, [ConfigIssue(key, "give low and high, or rel_half_width, not both")]
            rel = p.rel_half_width
            if not rel > 0:
                return None, [
                    ConfigIssue(f"{key}.rel_half_width", f"expected > 0, got {number(rel)}")
                ]
            half = abs(base) * rel
            low, high = base - half, base + half
            if not half > 0 or not math.isfinite(high - low):
                return None, [
                    ConfigIssue(
                        f"{key}.rel_half_width",
                        (
                            f"rel_half_width = {number(rel)} of the base value "
                            f"{number(base)} gives "
                            f"{'no' if not half > 0 else 'too wide a'} window; give low and high"
                        ),
                    )
                ]
        elif p.low is not None and p.high is not None:
            low, high = p.low, p.high
        else:
            return None, [ConfigIssue(key, "uniform needs low and high, or rel_half_width")]
        if not low < high:
            issues.append(
                ConfigIssue(key, f"uniform needs low < high, got {number(low)} and {number(high)}")
            )
        elif not math.isfinite(high - low):
            issues.append(
                ConfigIssue(
                    key,
                    (
                        f"uniform from {number(low)} to {number(high)} spans more than the "
                        "largest float; "
                        "narrow it"
                    ),
                )
            )
        dist = Distribution("uniform", low=low, high=high)
    else:
        mean = p.mean if p.mean is not None else base
        if (p.std is None) == (p.rel_std is None):
            return None, [ConfigIssue(key, f"{kind} needs exactly one of std or rel_std")]
        if p.std is not None:
            std = p.std
            if not std > 0:
                issues.append(
                    ConfigIssue(f"{key}.std", f"expected a spread > 0, got {number(std)}")
                )
        else:
            # Report what the user wrote (rel_std), not the spread derived from it.
            rel_std = p.rel_std
            assert rel_std is not None
            std = abs(mean) * rel_std
            if not rel_std > 0:
                issues.append(
                    ConfigIssue(f"{key}.rel_std", f"expected a spread > 0, got {number(rel_std)}")
                )
            elif not (std > 0 and math.isfinite(std)):
                issues.append(
                    ConfigIssue(
                        f"{key}.rel_std",
                        (
                            f"rel_std = {number(rel_std)} of the mean {number(mean)} gives a "
                            "spread of "
                            f"{number(std)}; give std"
                        ),
                    )
                )
        low = p.low if p.low is not None else -math.inf
        high = p.high if p.high is not None else math.inf
        if kind == "truncnormal":
            if p.low is None and p.high is None:
                issues.append(
                    ConfigIssue(
                        key,
                        (
                            "truncnormal needs low, high or both (without bounds it is "
                            'distribution = "normal")'
                        ),
                    )
                )
            elif not low < high:
                issues.append(
                    ConfigIssue(
                        key, f"truncnormal needs low < high, got {number(low)} and {number(high)}"
                    )
                )
        dist = Distribution(kind, mean=mean, std=std, low=low, high=high)
        if kind == "truncnormal" and not issues:
            from ggstab.sweep.sampling import window_probability

            p_window = window_probability(dist)
            if not p_window > 1e-12:
                issues.append(
                    ConfigIssue(
                        key,
                        (
                            f"truncnormal window [{number(low)}, {number(high)}] has probability "
                            f"{p_window:.3g} under normal(mean = {number(mean)}, "
                            f"std = {number(std)}); "
                            "check the bounds"
                        ),
                    )
                )
    if issues:
        return None, issues
    return Parameter(numeric, distribution=dist), []


def _whole(values: Values) -> bool:
    """Whether every value is a whole number (a range: whole start and whole steps)."""
    if isinstance(values, ValueList):
        return bool(np.all(np.floor(values.array) == values.array))
    if values.scale == "log" and values.num > 1:
        return False
    steps = max(values.num - 1, 1)
    step = (values.stop - values.start) / steps
    return float(values.start).is_integer() and float(step).is_integer()


def _rod_size_issues(parameters: list[Parameter]) -> list[ConfigIssue]:
    """Refuse a rod's volume swept together with its length or diameter (which set it)."""
    issues = []
    for p in parameters:
        kind, *where = p.path.target
        if kind != "rod" or where[1] != "volume":
            continue
        sizes = [
            q.path.text
            for q in parameters
            if q.path.target[:2] == ("rod", where[0])
            and q.path.target[2] in ("length", "diameter")
        ]
        if sizes:
            issues.append(
                ConfigIssue(
                    "sweep.parameters",
                    f"{p.path.text} and {' and '.join(sizes)} both set the rod's volume "
                    "(π d² L / 4): sweep the volume, or its length and diameter",
                )
            )
    return issues


def _mode_issues(table: SweepTable, parameters: list[Parameter]) -> list[ConfigIssue]:
    issues = []
    if table.mode == "monte-carlo":
        if table.samples is None or table.samples < 1:
            issues.append(
                ConfigIssue(
                    "sweep.samples", (f"monte-carlo needs samples >= 1, got {table.samples}")
                )
            )
        if table.seed is not None and table.seed < 0:
            issues.append(ConfigIssue("sweep.seed", f"expected >= 0, got {table.seed}"))
    else:
        for k in ("samples", "seed"):
            if getattr(table, k) is not None:
                issues.append(
                    ConfigIssue(f"sweep.{k}", f"applies to monte-carlo only, not {table.mode}")
                )
        if table.mode == "zip":
            sizes = {p.path.text: p.values.size for p in parameters if p.values is not None}
            if len(set(sizes.values())) > 1:
                issues.append(
                    ConfigIssue(
                        "sweep.parameters",
                        (
                            "zip needs parameters of equal length, got "
                            + ", ".join(f"{k}: {v}" for k, v in sizes.items())
                        ),
                    )
                )
    return issues
