"""A small, safe arithmetic language: how a config's derived numbers follow its variables.

The grammar (what :func:`parse` accepts; anything else is refused with a message
naming what was found and where)::

    expression := term (("+" | "-") term)*
    term       := factor (("*" | "/") factor)*
    factor     := ("+" | "-") factor | power
    power      := atom ("**" factor)?             # right-associative, above unary minus
    atom       := number | name | "pi" | function "(" expression ("," expression)* ")"
                | "(" expression ")"
    number     := an int or float literal (1, 0.5, 2e-3; not true/false, not 1j)
    name       := an identifier: a design variable
    function   := sqrt exp log log10 sin cos tan asin acos atan atan2 hypot abs min max
                  radians degrees

Precedence and associativity are Python's (``-2**2`` is -4, ``2**-1`` is 0.5, ``2**3**2``
is 512). Angles are in radians (``radians(30)`` converts). ``log`` is the natural
logarithm; ``atan2(y, x)`` and ``hypot(x, y)`` take two arguments, ``min`` and ``max``
two or more.

The text is parsed by Python's own parser (:func:`ast.parse`, which builds a tree and
runs nothing) after its length and bracket depth are checked, then compiled to a
frozen tree of this module's nodes; nothing of the text is ever executed
(no ``eval``, no ``compile``). Evaluation is numpy arithmetic on float64 arrays,
broadcasting, with every floating-point warning silenced: a result can be inf or NaN
(``9**9**9`` is inf at once, never a long integer computation), and the caller decides
what that means.
"""

from __future__ import annotations

import ast
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

#: Longest expression text accepted (a relation is a line, not a program).
MAX_TEXT = 1000
#: Deepest nesting accepted: of brackets (checked on the text, before it is parsed) and
#: of the compiled tree (operators and calls). Evaluation recurses this deep at most.
MAX_DEPTH = 32

#: The constants an expression may name.
CONSTANTS = {"pi": math.pi}

#: The functions an expression may call: (fewest, most) arguments (None: no most) and
#: the numpy function.
FUNCTIONS: dict[str, tuple[int, int | None, Callable[..., np.ndarray]]] = {
    "sqrt": (1, 1, np.sqrt),
    "exp": (1, 1, np.exp),
    "log": (1, 1, np.log),
    "log10": (1, 1, np.log10),
    "sin": (1, 1, np.sin),
    "cos": (1, 1, np.cos),
    "tan": (1, 1, np.tan),
    "asin": (1, 1, np.arcsin),
    "acos": (1, 1, np.arccos),
    "atan": (1, 1, np.arctan),
    "atan2": (2, 2, np.arctan2),
    "hypot": (2, 2, np.hypot),
    "abs": (1, 1, np.abs),
    "min": (2, None, lambda *a: np.minimum.reduce(np.broadcast_arrays(*a))),
    "max": (2, None, lambda *a: np.maximum.reduce(np.broadcast_arrays(*a))),
    "radians": (1, 1, np.radians),
    "degrees": (1, 1, np.degrees),
}

#: Names an expression's variables may not take: the functions and the constants.
RESERVED = frozenset(FUNCTIONS) | frozenset(CONSTANTS)

_BINARY: dict[type[ast.operator], tuple[str, Callable[[np.ndarray, np.ndarray], np.ndarray]]] = {
    ast.Add: ("+", np.add),
    ast.Sub: ("-", np.subtract),
    ast.Mult: ("*", np.multiply),
    ast.Div: ("/", np.true_divide),
    ast.Pow: ("**", np.power),
}
_UNARY: dict[type[ast.unaryop], str] = {ast.UAdd: "+", ast.USub: "-"}
_OPERATOR = {op: fn for op, fn in _BINARY.values()}

#: What a refused piece of syntax is, in words.
_REFUSED: dict[type[ast.AST], str] = {
    ast.Attribute: "attribute access (a.b)",
    ast.Subscript: "indexing (a[...])",
    ast.Lambda: "a lambda",
    ast.ListComp: "a comprehension",
    ast.SetComp: "a comprehension",
    ast.DictComp: "a comprehension",
    ast.GeneratorExp: "a comprehension",
    ast.Compare: "a comparison",
    ast.BoolOp: "and/or",
    ast.IfExp: "a conditional (if/else)",
    ast.List: "a list",
    ast.Tuple: "a tuple",
    ast.Set: "a set",
    ast.Dict: "a dict",
    ast.NamedExpr: "an assignment (:=)",
    ast.JoinedStr: "a string",
    ast.Await: "await",
    ast.Yield: "yield",
    ast.YieldFrom: "yield",
    ast.Starred: "unpacking (*)",
    ast.Slice: "a slice",
}
_REFUSED_OPERATORS: dict[type[ast.AST], str] = {
    ast.FloorDiv: "//",
    ast.Mod: "%",
    ast.MatMult: "@",
    ast.LShift: "<<",
    ast.RShift: ">>",
    ast.BitOr: "|",
    ast.BitXor: "^",
    ast.BitAnd: "&",
    ast.Not: "not",
    ast.Invert: "~",
}


class ExpressionError(ValueError):
    """An expression that is not in the language (the message says what and where)."""


@dataclass(frozen=True)
class Number:
    """A literal."""

    value: float


@dataclass(frozen=True)
class Name:
    """A variable (or the constant ``pi``, kept as :class:`Number`)."""

    name: str


@dataclass(frozen=True)
class Unary:
    """``+a`` or ``-a``."""

    op: str
    operand: Node


@dataclass(frozen=True)
class Binary:
    """``a op b`` with op one of ``+ - * / **``."""

    op: str
    left: Node
    right: Node


@dataclass(frozen=True)
class Call:
    """A call of a function of :data:`FUNCTIONS`."""

    function: str
    args: tuple[Node, ...]


#: A node of a compiled expression.
Node = Number | Name | Unary | Binary | Call


@dataclass(frozen=True)
class Expression:
    """A compiled expression: its text, its tree and the variables it reads.

    Attributes
    ----------
    text : str
        As written.
    root : Node
    names : frozenset of str
        The variables it reads (the constants not included).
    """

    text: str
    root: Node
    names: frozenset[str]

    def evaluate(self, values: Mapping[str, float | np.ndarray]) -> np.ndarray:
        """Return the expression's value for the variables' values (broadcast, float64).

        Parameters
        ----------
        values : mapping
            Each variable of :attr:`names` -> a number or an array.

        Returns
        -------
        ndarray
            Of the broadcast shape of the values read (0-d when all are numbers);
            inf or NaN where the arithmetic gives them.

        Raises
        ------
        KeyError
            For a variable of :attr:`names` not in ``values``.
        """
        missing = sorted(self.names - set(values))
        if missing:
            raise KeyError(f"no value for {', '.join(missing)}")
        arrays = {k: np.asarray(values[k], dtype=np.float64) for k in self.names}
        with np.errstate(all="ignore"):
            return np.asarray(_evaluate(self.root, arrays), dtype=np.float64)


def _evaluate(node: Node, values: Mapping[str, np.ndarray]) -> np.ndarray:
    if isinstance(node, Number):
        return np.asarray(node.value, dtype=np.float64)
    if isinstance(node, Name):
        return values[node.name]
    if isinstance(node, Unary):
        operand = _evaluate(node.operand, values)
        return np.asarray(np.negative(operand) if node.op == "-" else operand)
    if isinstance(node, Binary):
        return _OPERATOR[node.op](_evaluate(node.left, values), _evaluate(node.right, values))
    return np.asarray(FUNCTIONS[node.function][2](*(_evaluate(a, values) for a in node.args)))


def parse(text: str) -> Expression:
    """Compile an expression of the language (module docstring) without running it.

    Parameters
    ----------
    text : str

    Returns
    -------
    Expression

    Raises
    ------
    ExpressionError
        For text too long or too deeply nested (checked before it is parsed), a syntax
        error, or anything outside the language, naming what was found.
    """
    if len(text) > MAX_TEXT:
        raise ExpressionError(f"{len(text)} characters; an expression may have at most {MAX_TEXT}")
    if not text.strip():
        raise ExpressionError("empty: give an expression, e.g. 0.2 * (1 + shortfall)")
    depth = 0
    for ch in text:
        depth += (ch in "([{") - (ch in ")]}")
        if depth > MAX_DEPTH:
            raise ExpressionError(f"brackets nested more than {MAX_DEPTH} deep")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        where = f" at column {exc.offset}" if exc.offset else ""
        raise ExpressionError(f"not an expression{where}: {exc.msg}") from None
    except (RecursionError, MemoryError, ValueError) as exc:  # defence: the limits above
        raise ExpressionError(f"cannot be parsed: {type(exc).__name__}") from None
    _check_depth(tree.body)
    names: set[str] = set()
    root = _compile(tree.body, names)
    return Expression(text, root, frozenset(names))


def _check_depth(root: ast.AST) -> None:
    """Refuse a tree deeper than :data:`MAX_DEPTH` (walked without recursion)."""
    stack = [(root, 1)]
    while stack:
        node, depth = stack.pop()
        if depth > MAX_DEPTH:
            raise ExpressionError(f"nested more than {MAX_DEPTH} operations deep")
        # Expressions only: an operator or a name's context is no level of its own.
        stack.extend(
            (child, depth + 1)
            for child in ast.iter_child_nodes(node)
            if isinstance(child, ast.expr)
        )


def _at(node: ast.AST) -> str:
    offset = getattr(node, "col_offset", None)
    return "" if offset is None else f" at column {offset + 1}"


def _compile(node: ast.AST, names: set[str]) -> Node:
    if isinstance(node, ast.Constant):
        value = node.value
        if isinstance(value, bool) or not isinstance(value, int | float):
            kind = {
                bool: "a boolean",
                str: "a string",
                bytes: "bytes",
                complex: "a complex number",
            }
            found = kind.get(type(value), repr(value))
            raise ExpressionError(f"{found}{_at(node)}: only numbers are allowed")
        try:
            return Number(float(value))
        except OverflowError:
            raise ExpressionError(f"a number too large for a float{_at(node)}") from None
    if isinstance(node, ast.Name):
        if node.id in CONSTANTS:
            return Number(CONSTANTS[node.id])
        if node.id in FUNCTIONS:
            raise ExpressionError(
                f"{node.id}{_at(node)} is a function: call it, e.g. {node.id}(x)"
            )
        names.add(node.id)
        return Name(node.id)
    if isinstance(node, ast.UnaryOp):
        if type(node.op) not in _UNARY:
            raise ExpressionError(_refused(node.op, node))
        return Unary(_UNARY[type(node.op)], _compile(node.operand, names))
    if isinstance(node, ast.BinOp):
        if type(node.op) not in _BINARY:
            raise ExpressionError(_refused(node.op, node))
        op = _BINARY[type(node.op)][0]
        return Binary(op, _compile(node.left, names), _compile(node.right, names))
    if isinstance(node, ast.Call):
        return _call(node, names)
    raise ExpressionError(_refused(node, node))


def _call(node: ast.Call, names: set[str]) -> Call:
    func = node.func
    if not isinstance(func, ast.Name):
        what = _REFUSED.get(type(func), "an expression")
        raise ExpressionError(
            f"a call of {what}{_at(node)}: call a function by its bare name, e.g. sqrt(x)"
        )
    name = func.id
    if name in CONSTANTS:
        raise ExpressionError(f"{name}{_at(node)} is a constant, not a function")
    if name not in FUNCTIONS:
        raise ExpressionError(
            f"unknown function {name}{_at(node)}; the functions are {', '.join(FUNCTIONS)}"
        )
    if node.keywords:
        raise ExpressionError(f"{name}(){_at(node)} takes no keyword arguments")
    fewest, most, _ = FUNCTIONS[name]
    n = len(node.args)
    if n < fewest or (most is not None and n > most):
        wanted = f"{fewest} or more" if most is None else f"{fewest}"
        plural = "" if wanted == "1" else "s"
        raise ExpressionError(f"{name}(){_at(node)} takes {wanted} argument{plural}, got {n}")
    return Call(name, tuple(_compile(a, names) for a in node.args))


def _refused(what: ast.AST, node: ast.AST) -> str:
    if type(what) in _REFUSED_OPERATORS:
        found = f"the operator {_REFUSED_OPERATORS[type(what)]}"
    else:
        found = _REFUSED.get(type(what), f"{type(what).__name__} syntax")
    allowed = "use numbers, variables, + - * / **, ( ) and functions"
    return f"{found}{_at(node)} is not allowed: {allowed}"
