"""A small Python façade for notebooks and scripts: load, analyze, simulate, sweep.

Each function takes what a notebook has at hand (a path, TOML text, or a loaded
:class:`~ggstab.domain.Case`) and returns the objects the commands report from, so a
notebook sees the same verdict as ``ggstab check``, ``simulate`` and ``sweep``. Bad
input raises the project's exceptions (:class:`~ggstab.errors.ConfigError` with every
issue, :class:`~ggstab.errors.UsageError` for a setting out of range,
:class:`~ggstab.simulate.run.SimulationError`); nothing exits the interpreter.

>>> import ggstab
>>> case = ggstab.load("configs/psiaki.toml")
>>> a = ggstab.analyze(case)
>>> a.region.identifier, a.stable
('lagrange', True)

``ggstab.simulate`` and ``ggstab.sweep`` name the subpackages that hold that work, so
the façade's two runners are ``ggstab.run_simulation`` and ``ggstab.run_sweep`` at the
top (``simulate`` and ``sweep`` here, in :mod:`ggstab.api`).
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ggstab.assess.analysis import Analysis
from ggstab.assess.analysis import analyze as _analyze
from ggstab.domain import Case, SimulationSettings
from ggstab.errors import UsageError
from ggstab.simulate.run import Simulation

__all__ = ["SweepResult", "analyze", "load", "simulate", "sweep"]

#: A config: a path, TOML text, or a loaded case.
CaseLike = Case | str | os.PathLike[str]


def load(source: str | os.PathLike[str]) -> Case:
    r"""Load a spacecraft config from a file, or from TOML text.

    Parameters
    ----------
    source : str or path-like
        A path to a TOML config; or the TOML text itself (a ``str`` holding a line
        break or starting with ``[``), called ``<string>`` in messages.

    Returns
    -------
    Case
        The validated spacecraft and orbit, in SI units.

    Raises
    ------
    ConfigError
        Every problem found at once (file, key, value and what was expected).

    Examples
    --------
    >>> case = load('[spacecraft]\nname = "rod"\ninertia_kg_m2 = [95.0, 110.0, 20.0]\n')
    >>> case.spacecraft.name, case.source
    ('rod', '<string>')
    >>> load("configs/psiaki.toml").spacecraft.name
    'Psiaki example'
    """
    from ggstab.config import case_from_dict, load_case

    if isinstance(source, str) and ("\n" in source or source.lstrip().startswith("[")):
        from ggstab.config.read import parse_toml

        case = case_from_dict(parse_toml(source, "<string>"), "<string>")
    else:
        case = load_case(os.fspath(source))
    if case.design is not None:
        # Its relations must give the numbers as written, as check and sweep require.
        from ggstab.sweep.derived import consistent

        consistent(case)
    return case


def analyze(case: CaseLike, *, aero: bool = False) -> Analysis:
    """Return the linear stability verdict of a spacecraft, as ``ggstab check`` gives it.

    Parameters
    ----------
    case : Case, str or path-like
        A loaded case, or what :func:`load` takes.
    aero : bool, optional
        Include drag's stiffness in the verdict (``check --aero``): ``Analysis.holds``.

    Returns
    -------
    Analysis
        Region, stability (wheel and dampers included), margin, modes, roots, in an
        eccentric orbit the Floquet verdict, and with disturbances the pointing budget
        (``budget``), drag's takeover altitude and stiffness (``takeover``, ``aero``).

    Examples
    --------
    >>> a = analyze("configs/pitch-unstable.toml")
    >>> a.stable, a.region.identifier
    (False, 'unstable-pitch')
    """
    return _analyze(_case(case), aero=aero)


def simulate(
    case: CaseLike,
    *,
    orbits: float = 20.0,
    angles_deg: Sequence[float] = (1.0, 1.0, 1.0),
    rates_deg_s: Sequence[float] = (0.0, 0.0, 0.0),
    samples_per_orbit: int | None = None,
    sample_s: float | None = None,
    rtol: float = 1e-10,
    disturbances: bool = False,
) -> Simulation:
    """Simulate the nonlinear attitude motion of a spacecraft beside its linear verdict.

    The settings are those of ``ggstab simulate`` (same names and defaults).

    Parameters
    ----------
    case : Case, str or path-like
        A loaded case, or what :func:`load` takes.
    orbits : float
        Length of the run in orbital periods.
    angles_deg : sequence of 3 float
        Initial 3-2-1 angles (yaw, pitch, roll) from the equilibrium (deg).
    rates_deg_s : sequence of 3 float
        Initial body rate relative to the orbit frame (deg/s; needs an orbit).
    samples_per_orbit : int or None
        Output samples per orbit; by default (with no ``sample_s`` either) 20 a period
        of the fastest linear mode, at least 100. A value or ``sample_s`` that gives
        fewer is kept, with a :class:`UserWarning`.
    sample_s : float, optional
        Output sample interval (s), instead of ``samples_per_orbit``.
    rtol : float
        Integration tolerance, 1e-14 to 1e-3.
    disturbances : bool
        Under the disturbance torques the config names (``--disturbances``); the
        result's ``steady`` is then the pointing it settled to beside the budget's, and
        a start at rest is allowed.

    Returns
    -------
    Simulation
        ``motion`` (``librating``, ``yaw-free``, ``flipped``, ``tumbling`` or
        ``undecided``), ``equilibrium``, ``upright``, ``pointing`` (the cone),
        ``agrees_with_linear``, the trajectories and the measured frequencies.

    Raises
    ------
    UsageError
        A setting out of range (an angle beyond ±180°, a start at rest, a tolerance
        outside its range).
    SimulationError
        A case that cannot be simulated as asked (too many samples or integrator
        steps, rates without an orbit, disturbances asked of a config that names none).
    ConfigError
        From :func:`load`.

    Examples
    --------
    >>> s = simulate("configs/psiaki.toml", orbits=2, samples_per_orbit=40)
    >>> s.motion, s.agrees_with_linear
    ('librating', True)
    """
    settings = _settings(orbits, angles_deg, rates_deg_s, samples_per_orbit, sample_s, rtol)
    from ggstab.simulate.run import plan
    from ggstab.simulate.run import simulate as run

    p = plan(_case(case), settings, disturbances=disturbances)
    forced = p.eccentricity != 0.0 or p.disturbance is not None
    if not forced and not any(settings.angles_rad) and not any(settings.rates_rad_s):
        raise UsageError(
            "angles_deg and rates_deg_s are all zero: a start at the equilibrium stays "
            "there, so there is nothing to simulate"
        )
    if p.sampling_warning is not None:
        import warnings

        warnings.warn(p.sampling_warning, UserWarning, stacklevel=2)
    (result,) = run([p], settings)
    return result


@dataclass(frozen=True)
class SweepResult:
    """The rows and summary of a sweep.

    Attributes
    ----------
    rows : dict of str to ndarray
        One equal-length array per column, as ``ggstab sweep -o rows.csv`` writes
        them (``case``, the swept parameters, ``valid``, ``region``, ``stable``, ...);
        a boolean column without a value for a case (not simulated) is a masked array.
    summary : dict
        The summary record of ``ggstab sweep -f json`` (``cases``, ``stable_fraction``,
        ``crossings``, ``worst_case``, ``requirement``, ...).
    """

    rows: dict[str, np.ndarray]
    summary: dict[str, Any]

    def __len__(self) -> int:
        """Return the number of cases."""
        return len(self.rows["case"]) if self.rows else 0


def sweep(spec: str | os.PathLike[str], *, chunk_size: int | None = None) -> SweepResult:
    """Run a sweep spec (the base config it names, every case) as ``ggstab sweep`` does.

    Parameters
    ----------
    spec : str or path-like
        The sweep spec (TOML).
    chunk_size : int, optional
        Cases evaluated together (the results do not depend on it).

    Returns
    -------
    SweepResult

    Raises
    ------
    ConfigError
        Every problem of the spec or its base at once.
    UsageError
        A chunk size out of range.

    Examples
    --------
    >>> result = sweep("configs/sweeps/boom-length.toml")
    >>> len(result) == result.summary["cases"] == len(result.rows["stable"])
    True
    """
    from ggstab.output.sweep.sweep_json import summary_record
    from ggstab.sweep.load import load_spec
    from ggstab.sweep.run import run_sweep

    rows = _Rows()
    summary = run_sweep(load_spec(os.fspath(spec)), chunk_size, rows)
    return SweepResult(rows.table(), summary_record(summary))


class _Rows:
    """Collects a sweep's chunks of rows (a :class:`~ggstab.sweep.run.RowSink`)."""

    def __init__(self) -> None:
        self.chunks: list[dict[str, np.ndarray]] = []

    def write(
        self, start: int, values: dict[str, np.ndarray], cols: dict[str, np.ndarray]
    ) -> None:
        from ggstab.output.io.rows import row_table

        self.chunks.append(row_table(start, values, cols))

    def table(self) -> dict[str, np.ndarray]:
        if not self.chunks:
            return {}
        return {
            name: np.ma.concatenate(parts)  # type: ignore[no-untyped-call]
            if any(isinstance(p, np.ma.MaskedArray) for p in parts)
            else np.concatenate(parts)
            for name in self.chunks[0]
            for parts in [[c[name] for c in self.chunks]]
        }


def _case(case: CaseLike) -> Case:
    return case if isinstance(case, Case) else load(case)


def _settings(
    orbits: float,
    angles_deg: Sequence[float],
    rates_deg_s: Sequence[float],
    samples_per_orbit: int | None,
    sample_s: float | None,
    rtol: float,
) -> SimulationSettings:
    """Check the settings as ``ggstab simulate`` does; return them in SI."""
    issues = []
    angles, rates = tuple(angles_deg), tuple(rates_deg_s)
    if len(angles) != 3 or not all(math.isfinite(a) and abs(a) <= 180.0 for a in angles):
        issues.append(f"angles_deg: got {angles!r}, expected 3 finite angles within ±180°")
    if len(rates) != 3 or not all(math.isfinite(r) for r in rates):
        issues.append(f"rates_deg_s: got {rates!r}, expected 3 finite rates")
    if not (math.isfinite(orbits) and orbits > 0.0):
        issues.append(f"orbits: got {orbits!r}, expected a finite number > 0")
    if not (math.isfinite(rtol) and 1e-14 <= rtol <= 1e-3):
        issues.append(f"rtol: got {rtol!r}, expected a number from 1e-14 to 1e-3")
    if samples_per_orbit is not None and sample_s is not None:
        issues.append("give samples_per_orbit or sample_s, not both")
    elif samples_per_orbit is not None and not (
        isinstance(samples_per_orbit, int) and samples_per_orbit >= 1
    ):
        issues.append(f"samples_per_orbit: got {samples_per_orbit!r}, expected an integer >= 1")
    elif sample_s is not None and not (math.isfinite(sample_s) and sample_s > 0.0):
        issues.append(f"sample_s: got {sample_s!r}, expected a finite number > 0")
    if issues:
        raise UsageError("; ".join(issues))
    settings = SimulationSettings(
        orbits=float(orbits),
        angles_rad=(math.radians(angles[0]), math.radians(angles[1]), math.radians(angles[2])),
        rates_rad_s=(math.radians(rates[0]), math.radians(rates[1]), math.radians(rates[2])),
        samples_per_orbit=samples_per_orbit,
        sample_s=sample_s,
        rtol=float(rtol),
    )
    return settings
