"""Case values of a sweep, generated chunk by chunk.

Grid cases are the full factorial of the parameters' values (the last parameter
varies fastest); zip cases take the i-th value of every parameter. Monte Carlo
draws come in fixed blocks of :data:`RNG_BLOCK` cases, block ``b`` drawn from
``SeedSequence(seed, spawn_key=(b,))``: any case's values depend only on the seed
and its index, never on the chunk size or on which worker evaluates it.
"""

from __future__ import annotations

import numpy as np

from ggstab.sweep.derived import with_derived
from ggstab.sweep.spec import Distribution, SweepSpec

#: Monte Carlo cases drawn per random stream.
RNG_BLOCK = 1 << 16


def case_values(spec: SweepSpec, start: int, stop: int) -> dict[str, np.ndarray]:
    """Return every number the cases ``start`` to ``stop - 1`` set: swept and derived.

    :func:`parameter_values` with what the base's design variables derive from them
    (:func:`~ggstab.sweep.derived.with_derived`).
    """
    return with_derived(spec, parameter_values(spec, start, stop))


def parameter_values(spec: SweepSpec, start: int, stop: int) -> dict[str, np.ndarray]:
    """Return each parameter's values for cases ``start`` to ``stop - 1``.

    Parameters
    ----------
    spec : SweepSpec
    start, stop : int
        Case indices.

    Returns
    -------
    dict
        Parameter path -> array of ``stop - start`` values.
    """
    if spec.mode == "monte-carlo":
        return _draws(spec, start, stop)
    idx = np.arange(start, stop, dtype=np.int64)
    grids = [p.values for p in spec.parameters]
    assert all(g is not None for g in grids)
    if spec.mode == "zip":
        return {p.path.text: p.values.at(idx) for p in spec.parameters}  # type: ignore[union-attr]
    # Mixed radix by hand (last parameter fastest): numpy's unravel_index refuses
    # shapes whose product exceeds its index type, and the whole grid never exists.
    coords = []
    rest = idx
    for g in reversed(grids):
        size = g.size  # type: ignore[union-attr]
        rest, c = np.divmod(rest, size)
        coords.append(c)
    coords.reverse()
    return {
        p.path.text: p.values.at(c)  # type: ignore[union-attr]
        for p, c in zip(spec.parameters, coords, strict=True)
    }


def _draws(spec: SweepSpec, start: int, stop: int) -> dict[str, np.ndarray]:
    out: dict[str, list[np.ndarray]] = {p.path.text: [] for p in spec.parameters}
    for block in range(start // RNG_BLOCK, (stop - 1) // RNG_BLOCK + 1):
        rng = np.random.Generator(
            np.random.PCG64(np.random.SeedSequence(spec.seed, spawn_key=(block,)))
        )
        first = block * RNG_BLOCK
        lo, hi = max(start, first) - first, min(stop, first + RNG_BLOCK) - first
        # Always a full block per parameter, in spec order, whatever `samples` is:
        # a case's values depend on the seed and its index only.
        for p in spec.parameters:
            assert p.distribution is not None
            out[p.path.text].append(draw(p.distribution, rng, RNG_BLOCK)[lo:hi])
    return {k: np.concatenate(v) for k, v in out.items()}


def draw(dist: Distribution, rng: np.random.Generator, size: int) -> np.ndarray:
    """Draw from a distribution.

    ``truncnormal`` uses the inverse CDF, ``mean + std * ndtri(u)`` with ``u``
    uniform between the normal CDF of the two bounds; a window above the mean is
    sampled as the mirror image of one below it, where the CDF keeps its precision
    (``ndtr(8)`` rounds to 1, ``ndtr(-8)`` does not).

    Parameters
    ----------
    dist : Distribution
    rng : numpy.random.Generator
    size : int

    Returns
    -------
    ndarray
    """
    if dist.kind == "uniform":
        return rng.uniform(dist.low, dist.high, size)
    if dist.kind == "normal":
        return rng.normal(dist.mean, dist.std, size)
    # Imported for truncnormal only: scipy.special takes longer to load than most sweeps
    # take to run.
    from scipy.special import ndtr, ndtri

    za, zb = (dist.low - dist.mean) / dist.std, (dist.high - dist.mean) / dist.std
    # ndtri(0) is -inf: with an infinite bound (ndtr = 0) a draw of exactly 0 would be an
    # infinite value; the smallest normal float keeps it at about 37.5 sigma instead.
    tiny = np.finfo(np.float64).tiny
    if za > 0.0:  # upper tail: mirror it into the lower one
        z = -ndtri(rng.uniform(max(ndtr(-zb), tiny), ndtr(-za), size))
    else:
        z = ndtri(rng.uniform(max(ndtr(za), tiny), ndtr(zb), size))
    return np.asarray(np.clip(dist.mean + dist.std * z, dist.low, dist.high))


def window_probability(dist: Distribution) -> float:
    """Return the normal probability of a truncnormal window (computed in the thin tail)."""
    from scipy.special import ndtr

    za, zb = (dist.low - dist.mean) / dist.std, (dist.high - dist.mean) / dist.std
    if za > 0.0:
        return float(ndtr(-za) - ndtr(-zb))
    return float(ndtr(zb) - ndtr(za))
