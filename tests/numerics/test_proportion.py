"""The Wilson score interval against published values and scipy's independent code."""

from __future__ import annotations

import pytest
from scipy.stats import binomtest

from ggstab.numerics.proportion import wilson_interval

#: R. G. Newcombe, "Two-sided confidence intervals for the single proportion:
#: comparison of seven methods", Statistics in Medicine 17, 857–872 (1998), Table I,
#: method 3 (Wilson score, no continuity correction), 95 %, to 4 decimals.
NEWCOMBE_TABLE_I = [
    (81, 263, 0.2553, 0.3662),
    (15, 148, 0.0624, 0.1605),
    (0, 20, 0.0000, 0.1611),
    (1, 29, 0.0061, 0.1718),
]


@pytest.mark.parametrize(("k", "n", "low", "high"), NEWCOMBE_TABLE_I)
def test_against_newcombe_1998_table_i(k: int, n: int, low: float, high: float) -> None:
    lo, hi = wilson_interval(k, n)
    assert round(lo, 4) == low and round(hi, 4) == high


@pytest.mark.parametrize(("k", "n"), [(0, 1), (1, 1), (3, 7), (114, 200), (199, 200), (5, 10**6)])
def test_against_scipy_binomtest(k: int, n: int) -> None:
    ci = binomtest(k, n).proportion_ci(confidence_level=0.95, method="wilson")
    assert wilson_interval(k, n) == pytest.approx((ci.low, ci.high), abs=1e-12)


def test_edges_are_exact() -> None:
    # 0 of n: the lower end is exactly 0; n of n: the upper end exactly 1; the other end
    # is z²/(n + z²) from it (the closed form at p̂ = 0).
    z2 = 1.959963984540054**2
    for n in (1, 10, 200):
        assert wilson_interval(0, n) == (0.0, pytest.approx(z2 / (n + z2)))
        assert wilson_interval(n, n) == (pytest.approx(n / (n + z2)), 1.0)
    assert wilson_interval(0, 0) == (0.0, 1.0)


def test_interval_is_symmetric_in_successes_and_failures() -> None:
    for k, n in [(3, 17), (50, 200), (1, 2)]:
        lo, hi = wilson_interval(k, n)
        mlo, mhi = wilson_interval(n - k, n)
        assert (lo, hi) == pytest.approx((1 - mhi, 1 - mlo), abs=1e-15)


@pytest.mark.parametrize(("k", "n"), [(-1, 5), (6, 5)])
def test_a_count_outside_zero_to_n_is_refused(k: int, n: int) -> None:
    with pytest.raises(ValueError, match="successes"):
        wilson_interval(k, n)
