"""DOP853's coefficient table is the published method: its order conditions, checked numerically.

The table in :mod:`ggstab.numerics.dop853_tableau` is trusted for what it does, not
for where it was copied from. A fixed-step Runge–Kutta stepper written here from the
table alone must show the orders Hairer, Nørsett and Wanner (*Solving Ordinary
Differential Equations I*, 2nd ed., 1993, sec. II.5 and II.10) give the method: 8 for
the solution, 5 and 3 for the embedded solutions behind the error estimators, 7 for
the continuous extension. SciPy's transcription of Hairer's ``dop853.f`` is an
independent second authority for the digits.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable

import numpy as np
import pytest

from ggstab.numerics import dop853_tableau as T

Rhs = Callable[[float, np.ndarray], np.ndarray]


def _full(pairs: tuple[tuple[int, float], ...], n: int) -> np.ndarray:
    v = np.zeros(n)
    for j, a in pairs:
        v[j] = a
    return v


A = np.array([_full(T.A.get(i, ()), T.N_STAGES_EXTENDED) for i in range(T.N_STAGES_EXTENDED)])
C = np.array(T.C)
B = A[T.N_STAGES, : T.N_STAGES]
BH = _full(T.BH, T.N_STAGES)
ER = _full(T.ER, T.N_STAGES)
D = np.array([_full(row, T.N_STAGES_EXTENDED) for row in T.D])


def stages(f: Rhs, t: float, y: np.ndarray, h: float, n: int) -> list[np.ndarray]:
    """The first ``n`` stage derivatives of one step, from the table alone."""
    k: list[np.ndarray] = []
    for i in range(n):
        y_i = y + h * sum((A[i, j] * k[j] for j in range(i)), np.zeros_like(y))
        k.append(f(t + C[i] * h, y_i))
    return k


def step(f: Rhs, t: float, y: np.ndarray, h: float) -> np.ndarray:
    k = stages(f, t, y, h, T.N_STAGES)
    return y + h * sum(b * kj for b, kj in zip(B, k, strict=True))


def kepler(_t: float, y: np.ndarray) -> np.ndarray:
    """The two-body problem (HNW's test problem for high orders): nonlinear, 4 components."""
    r3 = (y[0] ** 2 + y[1] ** 2) ** 1.5
    return np.array([y[2], y[3], -y[0] / r3, -y[1] / r3])


E = 0.5
Y0 = np.array([1.0 - E, 0.0, 0.0, math.sqrt((1.0 + E) / (1.0 - E))])


def kepler_exact(t: float) -> np.ndarray:
    """Position and velocity of the unit-period-2π orbit at time ``t`` (Kepler's equation)."""
    m = t  # mean anomaly: the mean motion is 1, periapsis at t = 0
    ecc = m
    for _ in range(50):
        ecc -= (ecc - E * math.sin(ecc) - m) / (1.0 - E * math.cos(ecc))
    x, yv = math.cos(ecc) - E, math.sqrt(1.0 - E * E) * math.sin(ecc)
    edot = 1.0 / (1.0 - E * math.cos(ecc))
    return np.array([x, yv, -math.sin(ecc) * edot, math.sqrt(1.0 - E * E) * math.cos(ecc) * edot])


def order(errors: list[float], ratio: float = 2.0) -> list[float]:
    return [math.log(a / b, ratio) for a, b in itertools.pairwise(errors)]


def test_nodes_are_the_row_sums() -> None:
    assert np.allclose(A.sum(axis=1), C, rtol=0.0, atol=1e-15)
    assert C[T.N_STAGES] == 1.0  # stage 12 is f(t + h, y_new): first same as last


@pytest.mark.parametrize(("weights", "p"), [(B, 8), (B - ER, 5), (BH, 3)])
def test_quadrature_conditions_hold_to_the_order_and_fail_above(
    weights: np.ndarray, p: int
) -> None:
    """``sum b_i c_i^(k-1) = 1/k`` for k <= p: the bushy-tree conditions of each solution."""
    c = C[: T.N_STAGES]
    for k in range(1, p + 1):
        assert weights @ c ** (k - 1) == pytest.approx(1.0 / k, abs=1e-14), k
    assert abs(weights @ c**p - 1.0 / (p + 1)) > 1e-8


def test_solution_converges_with_order_8_on_the_kepler_problem() -> None:
    """Global error at t = 2 falls as h^8: all trees of order <= 8, not only bushy ones."""
    errors = []
    for n in (8, 16, 32):
        y, h = Y0.copy(), 2.0 / n
        for i in range(n):
            y = step(kepler, i * h, y, h)
        errors.append(float(np.max(np.abs(y - kepler_exact(2.0)))))
    assert errors[-1] < 1e-10
    assert all(7.5 < p < 9.0 for p in order(errors)), (errors, order(errors))


def local_errors(h: float) -> tuple[float, float, float]:
    """One step from periapsis: the solution's local error and the two estimators."""
    k = stages(kepler, 0.0, Y0, h, T.N_STAGES)
    y8 = Y0 + h * sum(b * kj for b, kj in zip(B, k, strict=True))
    est5 = h * sum(e * kj for e, kj in zip(ER, k, strict=True))
    est3 = h * sum(e * kj for e, kj in zip(B - BH, k, strict=True))
    exact = kepler_exact(h)
    return (
        float(np.max(np.abs(y8 - exact))),
        float(np.max(np.abs(est5))),
        float(np.max(np.abs(est3))),
    )


def test_error_estimators_are_the_local_errors_of_order_5_and_3_solutions() -> None:
    """The local error scales like h^9; the estimators like h^6 and h^4 (orders 5 and 3)."""
    local8 = [local_errors(h)[0] for h in (0.2, 0.1, 0.05)]
    assert all(8.3 < p < 9.7 for p in order(local8)), local8  # order 8: local h^9
    # Smaller steps for the estimators: they are far larger than round-off there.
    _, est5, est3 = (list(col) for col in zip(*map(local_errors, (0.1, 0.05, 0.025)), strict=True))
    assert all(5.4 < p < 6.6 for p in order(est5)), est5
    assert all(3.7 < p < 4.4 for p in order(est3)), est3


def dense(h: float, s: float) -> float:
    """Hairer's CONTD8 at ``t = s h`` after one step from periapsis; its error."""
    k = stages(kepler, 0.0, Y0, h, T.N_STAGES)
    ynew = Y0 + h * sum(b * kj for b, kj in zip(B, k, strict=True))
    k.append(kepler(h, ynew))
    for i in range(T.N_STAGES + 1, T.N_STAGES_EXTENDED):
        yi = Y0 + h * sum((A[i, j] * k[j] for j in range(i)), np.zeros_like(Y0))
        k.append(kepler(C[i] * h, yi))
    f0 = ynew - Y0
    f1 = h * k[0] - f0
    f2 = f0 - h * k[T.N_STAGES] - f1
    f3, f4, f5, f6 = (h * sum(d * kj for d, kj in zip(row, k, strict=True)) for row in D)
    s1 = 1.0 - s
    y = Y0 + s * (f0 + s1 * (f1 + s * (f2 + s1 * (f3 + s * (f4 + s1 * (f5 + s * f6))))))
    return float(np.max(np.abs(y - kepler_exact(s * h))))


@pytest.mark.parametrize("s", [0.3, 0.5, 0.8])
def test_continuous_extension_has_order_7(s: float) -> None:
    """Inside a step the interpolant's error scales like h^8 (order 7)."""
    errors = [dense(h, s) for h in (0.2, 0.1, 0.05)]
    assert all(7.4 < p < 9.3 for p in order(errors)), errors


def test_against_scipy_transcription_of_dop853f() -> None:
    """SciPy transcribed Hairer's dop853.f independently: the same doubles, stage by stage."""
    ref = pytest.importorskip("scipy.integrate._ivp.dop853_coefficients")
    assert np.array_equal(C, ref.C)
    assert np.array_equal(A, ref.A)
    assert np.array_equal(np.append(B - BH, 0.0), ref.E3)
    assert np.array_equal(np.append(ER, 0.0), ref.E5)
    assert np.array_equal(D, ref.D)
