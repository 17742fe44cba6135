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
        ("1j", "a complex number 1j at column 1"),
        ("x if y else 1", "a conditional"),
        ("x < y", "a comparison"),
        ("x and y", "and/or"),
        ("not x", "the operator not"),
        ("~x", "the operator ~"),
        ("x // 2", "the operator // at column 3"),
        ("(x) //  (2)", "the operator // at column 5"),
        ("x" + "//x" * 40, "the operator // at column 2"),  # its own name, not its depth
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
        ("1e999", "too large for a float"),  # Python reads it as inf: not what was written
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
        "sqrt(" * 33 + "1" + ")" * 33,
        "-(" * MAX_DEPTH + "1" + ")" * MAX_DEPTH,
        "2**-" * 249 + "2",  # a sign in each exponent: a level each
        "x*(" * MAX_DEPTH + "x" + ")" * MAX_DEPTH,  # each bracketed sum a level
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


# A chain of one operation, as a reader sees it: one level however long.

#: The operators of each level of the grammar that chains (``**`` chains to the right).
LEVELS = (("+", "-"), ("*", "/"), ("**",))


@st.composite
def flat_chains(draw: st.DrawFn) -> str:
    """A chain of one level of more than MAX_DEPTH operands, up to the text limit."""
    ops = draw(st.sampled_from(LEVELS))
    # Bases of ** near 1, so that a long tower stays finite and Python does not overflow.
    number = st.floats(min_value=0.5, max_value=1.5) if ops == ("**",) else finite
    operand = st.one_of(number.map(repr), st.sampled_from(VARIABLES))
    rest = draw(
        st.lists(
            st.tuples(st.sampled_from(ops), operand), min_size=MAX_DEPTH, max_size=MAX_TEXT // 6
        )
    )
    text = draw(operand)
    for op, a in rest:
        if len(text) + len(op) + len(a) + 2 > MAX_TEXT:
            break
        text += f" {op} {a}"
    return text


@settings(max_examples=150, deadline=None)
@given(flat_chains(), finite, st.floats(min_value=0.5, max_value=1.5))
def test_a_flat_chain_of_any_length_is_one_level_valued_as_python(
    text: str, x: float, y: float
) -> None:
    ours = float(parse(text).evaluate({"x": x, "y": y}))
    expected = _python(text, {"x": x, "y": y})
    if expected is None:
        return
    if math.isnan(expected):
        assert math.isnan(ours), text
    else:
        assert ours == expected, (text, ours, expected)


def test_the_flat_sums_and_products_a_designer_writes() -> None:
    sum_of_lengths = "+".join(["length"] * 40)
    assert len(sum_of_lengths) == 279
    assert float(parse(sum_of_lengths).evaluate({"length": 0.25})) == 10.0
    assert float(parse("*".join(["2"] * 40)).evaluate({})) == 2.0**40
    ones = "1" + "+1" * 499  # the longest such sum the text limit allows
    assert float(parse(ones).evaluate({})) == 500.0
    assert float(parse("2**" * 300 + "2").evaluate({})) == math.inf  # a tower: 2**(2**...)
    # A sum of products of powers: three levels, however many terms.
    terms = " + ".join(["x*y**2*x - y/x"] * 50)
    assert float(parse(terms).evaluate({"x": 2.0, "y": 3.0})) == 50 * (36.0 - 1.5)


def test_a_chain_keeps_pythons_order_of_evaluation() -> None:
    # Left to right for + - * /, right to left for **: regrouping would change these.
    assert float(parse("1e308 + 1e308 - 1e308").evaluate({})) == math.inf
    assert float(parse("1e308 - 1e308 + 1e308").evaluate({})) == 1e308
    assert float(parse("1e308 * 10 / 10").evaluate({})) == math.inf
    assert float(parse("1 - 2 + 3 - 4").evaluate({})) == -2.0
    assert float(parse("(2**3)**2").evaluate({})) == 64.0
    assert float(parse("2**3**2").evaluate({})) == 512.0
    assert float(parse("2**-1**2").evaluate({})) == 0.5  # 2**(-(1**2))


def test_nesting_is_counted_by_levels_at_the_limit() -> None:
    # Each sign, call and change of operation is a level; the leaf is one too.
    chain = "x + x * y - x"  # a sum of a product: two levels, and the leaves
    at_limit = "-" * (MAX_DEPTH - 3) + f"({chain})"
    assert float(parse(at_limit).evaluate({"x": 1.0, "y": 2.0})) == (-1.0) ** (MAX_DEPTH - 3) * 2
    with pytest.raises(ExpressionError, match=f"nested more than {MAX_DEPTH} levels deep"):
        parse("-" + at_limit)
    # A bracketed operand of the same operation off the chain is a level of its own ...
    inner = "-" * (MAX_DEPTH - 3) + "(x - (x + x))"
    assert float(parse(inner).evaluate({"x": 1.0})) == (-1.0) ** (MAX_DEPTH - 3) * -1
    with pytest.raises(ExpressionError, match="levels deep"):
        parse("-" + inner)
    # ... but brackets around the chain's own start change nothing (Python's tree is one).
    assert parse("-" * (MAX_DEPTH - 2) + "((x + x) + x)").names == {"x"}
    calls = "sqrt(" * (MAX_DEPTH - 1) + "x" + ")" * (MAX_DEPTH - 1)
    assert float(parse(calls).evaluate({"x": 1.0})) == 1.0
    with pytest.raises(ExpressionError, match="levels deep"):
        parse("-" + calls)


#: Pieces of text the language's structure is made of, to build any nesting from.
PIECES = [
    "x",
    "1",
    "2.5",
    " ",
    "+",
    "-",
    "*",
    "/",
    "**",
    "(",
    ")",
    ",",
    "sqrt(",
    "max(",
    "-(",
    "2**-",
    "x**",
    "x*(",
    "x+(",
    "min(x,",
    "x+x+x",
    "2*2*2",
]


@settings(max_examples=200, deadline=None)
@given(st.lists(st.sampled_from(PIECES), min_size=1, max_size=MAX_TEXT))
def test_any_text_within_the_limits_is_compiled_or_refused_and_evaluates(
    pieces: list[str],
) -> None:
    # Compiling and evaluating recurse at most MAX_DEPTH deep whatever the text: no
    # RecursionError, no exception but the refusal.
    text = "".join(pieces)[:MAX_TEXT]
    try:
        expression = parse(text)
    except ExpressionError:
        return
    np.asarray(expression.evaluate(dict.fromkeys(expression.names, 1.5)))


# Numbers: decimal only, as the grammar writes them.

#: The grammar's number, bounded so that it stays a finite float.
DECIMAL = (
    r"\A(?:(?:[0-9]{1,12}\.[0-9]{0,12}|\.[0-9]{1,12})(?:[eE][+-]?[0-9]{1,2})?"
    r"|[0-9]{1,12}[eE][+-]?[0-9]{1,2}|[1-9][0-9]{0,12}|0)\Z"
)


@settings(max_examples=300, deadline=None)
@given(st.from_regex(DECIMAL))
def test_every_decimal_form_of_the_grammar_is_its_value(token: str) -> None:
    assert float(parse(token).evaluate({})) == float(token)
    assert float(parse(f"x*{token}").evaluate({"x": 1.0})) == float(token)


@pytest.mark.parametrize("token", ["1e5", ".5", "5.", "1E+6", "2e-3", "0", "0.0", "1.e5", "007.5"])
def test_the_documented_decimal_forms_are_accepted(token: str) -> None:
    assert float(parse(token).evaluate({})) == float(token)


@settings(max_examples=100, deadline=None)
@given(st.integers(min_value=0, max_value=2**64), st.sampled_from([hex, oct, bin]))
def test_a_prefixed_integer_is_refused_with_its_decimal_value(n: int, spell: object) -> None:
    token = spell(n)  # type: ignore[operator]
    with pytest.raises(ExpressionError) as info:
        parse(f"x + {token}")
    assert str(info.value).endswith(f"number {token} at column 5: write it in decimal, {n}")


@settings(max_examples=100, deadline=None)
@given(st.from_regex(r"\A[1-9](?:_?[0-9]){0,6}_[0-9](?:_?[0-9]){0,6}\Z"))
def test_underscores_in_a_number_are_refused(token: str) -> None:
    with pytest.raises(ExpressionError) as info:
        parse(token)
    plain = token.replace("_", "")
    assert str(info.value) == (
        f"a number with underscores {token} at column 1: write it without them, {plain}"
    )


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("0x10", "a hexadecimal number 0x10 at column 1: write it in decimal, 16"),
        ("2 * 0O17", "an octal number 0O17 at column 5: write it in decimal, 15"),
        ("0b101", "a binary number 0b101 at column 1: write it in decimal, 5"),
        ("0x", "a hexadecimal number 0x at column 1: write numbers in decimal"),
        ("1_000", "a number with underscores 1_000 at column 1: write it without them, 1000"),
        ("1.5_0", "a number with underscores 1.5_0 at column 1: write it without them, 1.50"),
        ("2.5J", "a complex number 2.5J at column 1: only real numbers are allowed"),
        ("007", "a whole number with a leading zero 007 at column 1: write 7"),
        ("00", "a whole number with a leading zero 00 at column 1: write 0"),
        ("x + 1  # note", "a comment (#) at column 8: an expression has none"),
        ("1 + \\\n 2", "a backslash at column 5 is not allowed"),
        ("(1\n+ 2)", "a line break at column 3: write the expression on one line"),
        ("max(1, 2,)", "a comma before ) at column 9: give an argument after every comma"),
        ("max(1, 2, \t)", "a comma before ) at column 9"),
        ("\uff4cength", "the character '\uff4c' (U+FF4C) at column 1 is not allowed"),
        ("x\u00a0+ 1", "(U+00A0) at column 2 is not allowed"),
        ("x \u00d7 2", "the character '\u00d7' (U+00D7) at column 3"),
        ("x\f+ 1", "a control character (U+000C) at column 2 is not allowed"),
        # Columns are the text's as written, leading spaces included.
        ("  x.real", "attribute access (a.b) at column 3"),
        ("  0x10", "a hexadecimal number 0x10 at column 3"),
        ("\t x // 2", "the operator // at column 5"),
    ],
)
def test_syntax_python_reads_but_the_grammar_has_not_is_refused_where_it_is(
    text: str, message: str
) -> None:
    with pytest.raises(ExpressionError) as info:
        parse(text)
    assert message in str(info.value), str(info.value)


def test_python_warns_of_nothing_on_the_way(recwarn: pytest.WarningsRecorder) -> None:
    # Python's parser warns of an invalid escape in a string (stderr, for a user).
    with pytest.raises(ExpressionError, match="a string"):
        parse(r"'\d'")
    with pytest.raises(ExpressionError, match="a conditional"):
        parse("1if x else 2")
    assert not recwarn.list
