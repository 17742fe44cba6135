"""A requirement at a confidence: the value held on at least ⌈c m⌉ of m draws."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from ggstab.design.candidates import at_confidence

draws = st.lists(st.one_of(st.floats(-10, 10), st.just(math.nan)), min_size=1, max_size=30)


@given(draws, st.floats(0.01, 0.99))
def test_a_minimum_is_the_largest_value_enough_draws_reach(v: list[float], c: float) -> None:
    m = len(v)
    need = math.ceil(c * m - 1e-9)
    got = float(at_confidence(np.array(v), "min", c, m)[0])
    # Counted directly: the largest number that at least `need` draws reach (a draw
    # without a number reaches none; -inf when fewer than `need` have one).
    numbers = [x for x in v if not math.isnan(x)]
    reached = [t for t in numbers if sum(x >= t for x in numbers) >= need]
    assert got == (max(reached) if reached else -math.inf)


@given(draws, st.floats(0.01, 0.99))
def test_a_maximum_is_the_smallest_value_enough_draws_stay_under(v: list[float], c: float) -> None:
    m = len(v)
    need = math.ceil(c * m - 1e-9)
    got = float(at_confidence(np.array(v), "max", c, m)[0])
    numbers = [x for x in v if not math.isnan(x)]
    under = [t for t in numbers if sum(x <= t for x in numbers) >= need]
    assert got == (min(under) if under else math.inf)


def test_rounding_does_not_ask_for_one_draw_more() -> None:
    # 0.95 * 20 is 19.000000000000004 in floats: 19 draws, not 20.
    v = np.arange(20.0)
    assert at_confidence(v, "min", 0.95, 20)[0] == 1.0
    assert at_confidence(v, "max", 0.95, 20)[0] == 18.0
    # One draw: the nominal case itself, whatever the confidence.
    assert at_confidence(np.array([3.0, 4.0]), "min", 0.99, 1).tolist() == [3.0, 4.0]
