"""The expression language against Python's own float arithmetic, and what it refuses.

The oracle is Python evaluating the same text on floats (``eval`` in the test only:
the module never runs user text). Where Python raises (a division by zero, an
overflow, a math domain error) or gives a complex number, the language gives inf or
NaN instead (:func:`test_outside_the_reals_is_not_finite_at_once`).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ggstab.numerics.expression import (
    FUNCTIONS,
    MAX_DEPTH,
    MAX_TEXT,
    ExpressionError,
    parse,
)

VARIABLES = ("x", "y")


def _nan_min(*a: float) -> float:
    return math.nan if any(math.isnan(v) for v in a) else min(a)


def _nan_max(*a: float) -> float:
    return math.nan if any(math.isnan(v) for v in a) else max(a)


#: Functions whose numpy and math results agree to the bit (correctly rounded, or exact);
#: min and max propagate NaN, as numpy's do.
EXACT = {"sqrt": math.sqrt, "abs": abs, "min": _nan_min, "max": _nan_max}

literal = st.one_of(
    st.integers(min_value=0, max_value=12).map(lambda i: (str(i), f"{i}.0")),
    st.floats(min_value=0.0, max_value=1e3, allow_nan=False).map(lambda v: (repr(v), repr(v))),
)
leaf = st.one_of(literal, st.sampled_from(VARIABLES).map(lambda v: (v, v)))


def _extend(children: st.SearchStrategy[tuple[str, str]]) -> st.SearchStrategy[tuple[str, str]]:
    """An operation on subexpressions: text for the language and text for Python (floats)."""
    binary = st.tuples(children, st.sampled_from(["+", "-", "*", "/", "**"]), children).map(
        lambda t: (f"{t[0][0]} {t[1]} {t[2][0]}", f"{t[0][1]} {t[1]} {t[2][1]}")
    )
    unary = st.tuples(st.sampled_from(["-", "+"]), children).map(
        lambda t: (t[0] + t[1][0], t[0] + t[1][1])
    )
    grouped = children.map(lambda c: (f"({c[0]})", f"({c[1]})"))
    one = st.tuples(st.sampled_from(["sqrt", "abs"]), children).map(
        lambda t: (f"{t[0]}({t[1][0]})", f"{t[0]}({t[1][1]})")
    )
    many = st.tuples(st.sampled_from(["min", "max"]), st.lists(children, min_size=2, max_size=3))
    called = many.map(
        lambda t: (
            f"{t[0]}({', '.join(a[0] for a in t[1])})",
            f"{t[0]}({', '.join(a[1] for a in t[1])})",
        )
    )
    return st.one_of(binary, unary, grouped, one, called)


expressions = st.recursive(leaf, _extend, max_leaves=12)
finite = st.floats(min_value=-1e3, max_value=1e3, allow_nan=False)


def _python(text: str, values: dict[str, float]) -> float | None:
    """Python's value of the text on floats; None where Python raises or leaves the reals."""
    try:
        value = eval(text, {"__builtins__": {}}, {**EXACT, **values})  # the oracle
    except (ZeroDivisionError, OverflowError, ValueError):
        return None
    return None if isinstance(value, complex) else float(value)


@settings(max_examples=400, deadline=None)
@given(expressions, finite, finite)
def test_against_python_float_arithmetic(texts: tuple[str, str], x: float, y: float) -> None:
    ours_text, python_text = texts
    ours = float(parse(ours_text).evaluate({"x": x, "y": y}))
    expected = _python(python_text, {"x": x, "y": y})
    if expected is None:
        return  # Python raises where IEEE arithmetic gives inf or NaN (tested below)
    # Without a raise every step was IEEE arithmetic, inf and NaN included (1e300 * 1e300).
    if math.isnan(expected):
        assert math.isnan(ours), (ours_text, x, y, ours)
    else:
        assert ours == expected, (ours_text, x, y, ours, expected)


@settings(max_examples=100, deadline=None)
@given(expressions, st.lists(finite, min_size=1, max_size=5), finite)
def test_arrays_broadcast_as_numbers_one_by_one(
    texts: tuple[str, str], xs: list[float], y: float
) -> None:
    expression = parse(texts[0])
    together = (
        expression.evaluate({"x": np.array(xs), "y": y}) if "x" in expression.names else None
    )
    if together is None:
        return
    one_by_one = [float(expression.evaluate({"x": v, "y": y})) for v in xs]
    np.testing.assert_array_equal(np.broadcast_to(together, (len(xs),)), one_by_one)


@pytest.mark.parametrize(
    ("name", "reference"),
    [
        ("exp", math.exp),
        ("log", math.log),
        ("log10", math.log10),
        ("sin", math.sin),
        ("cos", math.cos),
        ("tan", math.tan),
        ("atan", math.atan),
        ("radians", math.radians),
        ("degrees", math.degrees),
    ],
)
def test_functions_of_one_argument_against_math(name: str, reference: object) -> None:
    values = np.array([0.1, 0.5, 1.0, 2.0, 3.0, 30.0])
    got = parse(f"{name}(x)").evaluate({"x": values})
    want = [reference(v) for v in values]  # type: ignore[operator]
    np.testing.assert_allclose(got, want, rtol=1e-15)


def test_inverse_trigonometry_and_two_argument_functions_against_math() -> None:
    v = np.array([-1.0, -0.3, 0.0, 0.7, 1.0])
    np.testing.assert_allclose(parse("asin(x)").evaluate({"x": v}), [math.asin(a) for a in v])
    np.testing.assert_allclose(parse("acos(x)").evaluate({"x": v}), [math.acos(a) for a in v])
    assert float(parse("atan2(y, x)").evaluate({"x": -1.0, "y": 0.0})) == math.atan2(0.0, -1.0)
    assert float(parse("atan2(-1, -1)").evaluate({})) == math.atan2(-1.0, -1.0)
    assert float(parse("hypot(3, 4)").evaluate({})) == 5.0
    assert float(parse("2 * pi").evaluate({})) == 2 * math.pi


def test_precedence_is_pythons() -> None:
    assert float(parse("-2**2").evaluate({})) == -4.0
    assert float(parse("2**-1").evaluate({})) == 0.5
    assert float(parse("2**3**2").evaluate({})) == 512.0
    assert float(parse("1 - 2 - 3").evaluate({})) == -4.0
    assert float(parse("8 / 4 / 2").evaluate({})) == 1.0


def test_outside_the_reals_is_not_finite_at_once() -> None:
    assert float(parse("9**9**9").evaluate({})) == math.inf  # floats: no long integer
    assert math.isnan(float(parse("sqrt(-1)").evaluate({})))
    assert float(parse("1 / x").evaluate({"x": 0.0})) == math.inf
    assert math.isnan(float(parse("0 / x").evaluate({"x": 0.0})))
    assert math.isnan(float(parse("(-8) ** (1 / 3)").evaluate({})))
    assert float(parse("log(0)").evaluate({})) == -math.inf


def test_names_are_the_variables_read() -> None:
    e = parse("0.2 * (1 + shortfall) + pi * sqrt(length_m)")
    assert e.names == {"shortfall", "length_m"}
    with pytest.raises(KeyError, match="length_m"):
        e.evaluate({"shortfall": 0.0})


@pytest.mark.parametrize(
    ("text", "found"),
    [
        ('__import__("os").system("true")', "attribute access"),
        ("__import__('os')", "unknown function __import__"),
        ("().__class__", "attribute access"),
        ("x.real", "attribute access"),
        ("x[0]", "indexing"),
        ("lambda: 1", "a lambda"),
        ("[x for x in y]", "a comprehension"),
        ("(x for x in y)", "a comprehension"),
        ("'text'", "a string"),
        ("f'{x}'", "a string"),
        ("b'x'", "bytes"),
        ("True", "a boolean"),
        ("1j", "a complex number"),
        ("x if y else 1", "a conditional"),
        ("x < y", "a comparison"),
        ("x and y", "and/or"),
        ("not x", "the operator not"),
        ("~x", "the operator ~"),
        ("x // 2", "the operator //"),
        ("x % 2", "the operator %"),
        ("x @ y", "the operator @"),
        ("x ^ 2", "the operator ^"),
        ("(y := 2)", "an assignment"),
        ("[1, 2]", "a list"),
        ("1, 2", "a tuple"),
        ("{1: 2}", "a dict"),
        ("sqrt", "sqrt at column 1 is a function"),
        ("pi(2)", "a constant, not a function"),
        ("open('x')", "unknown function open"),
        ("math.sqrt(2)", "a call of attribute access"),
        ("sqrt(x=2)", "no keyword arguments"),
        ("sqrt(*x)", "unpacking"),
        ("sqrt(1, 2)", "takes 1 argument, got 2"),
        ("atan2(1)", "takes 2 arguments, got 1"),
        ("max(1)", "takes 2 or more arguments, got 1"),
        ("1 +", "not an expression"),
        ("x = 1", "not an expression"),
        ("import os", "not an expression"),
        ("", "empty"),
        ("1" * 400, "too large for a float"),
        ("...", "Ellipsis"),
    ],
)
def test_refused_with_what_was_found(text: str, found: str) -> None:
    with pytest.raises(ExpressionError, match=None) as info:
        parse(text)
    assert found in str(info.value), str(info.value)


@pytest.mark.parametrize(
    "text",
    [
        "-" * (MAX_TEXT - 1) + "1",  # unary chain: parses, then too deep
        "(" * 40 + "1" + ")" * 40,  # brackets: refused before parsing
        "[" * 10**5,  # a huge text is refused by its length before any parsing
        "1" + "+1" * 499,  # a long left-leaning chain
        "2**" * 300 + "2",  # a long right-leaning chain
        "sqrt(" * 33 + "1" + ")" * 33,
        "-(" * MAX_DEPTH + "1" + ")" * MAX_DEPTH,
    ],
)
def test_deep_or_huge_input_is_refused_without_recursion_error(text: str) -> None:
    with pytest.raises(ExpressionError, match=r"deep|characters"):
        parse(text)


def test_the_limits_themselves_are_accepted() -> None:
    assert len(FUNCTIONS) == 17
    nested = "(" * (MAX_DEPTH - 1) + "x" + ")" * (MAX_DEPTH - 1)
    assert float(parse(nested).evaluate({"x": 2.0})) == 2.0
    long = "x" + " " * (MAX_TEXT - 1)
    assert len(long) == MAX_TEXT
    assert float(parse(long).evaluate({"x": 3.0})) == 3.0
    chain = "-" * (MAX_DEPTH - 1) + "x"
    assert float(parse(chain).evaluate({"x": 1.0})) == (-1.0) ** (MAX_DEPTH - 1)


def test_a_compiled_expression_travels_to_a_worker_unchanged() -> None:
    # A distributed sweep pickles its spec, the base's relations included.
    import pickle

    e = parse("0.17 + length * (1 - shortfall) / max(1, sqrt(length))")
    again = pickle.loads(pickle.dumps(e))
    assert again == e
    values = {"length": np.array([0.5, 2.0, 9.0]), "shortfall": 0.1}
    np.testing.assert_array_equal(again.evaluate(values), e.evaluate(values))
