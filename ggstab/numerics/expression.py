"""A small, safe arithmetic language: how a config's derived numbers follow its variables.

The grammar (what :func:`parse` accepts; anything else is refused with a message
naming what was found and where)::

    expression := term (("+" | "-") term)*
    term       := factor (("*" | "/") factor)*
    factor     := ("+" | "-") factor | power
    power      := atom ("**" factor)?             # right-associative, above unary minus
    atom       := number | name | "pi" | function "(" expression ("," expression)* ")"
                | "(" expression ")"
    number     := digits ["." [digits]] [exponent] | "." digits [exponent]
    exponent   := ("e" | "E") ["+" | "-"] digits
    digits     := one or more of 0-9
    name       := an ASCII identifier (letters, digits, _; not starting with a digit)
    function   := sqrt exp log log10 sin cos tan asin acos atan atan2 hypot abs min max
                  radians degrees

Numbers are decimal (``2``, ``0.5``, ``.5``, ``5.``, ``2e-3``, ``1E+6``) and finite as
floats (not ``1e999``); a number with neither a point nor an exponent does not begin
with 0 unless it is 0 (``7``, not ``07``). Spaces and tabs may stand between any two
tokens; whitespace before and after the expression is ignored. Not in the language, and
refused where they are found: hexadecimal, octal and binary numbers (``0x10``),
underscores in numbers (``1_000``), complex numbers (``1j``), ``True``/``False``/``None``,
strings, comments (``#``), a backslash, a comma before ``)``, a line break, a control
character, and any character outside ASCII.

Precedence and associativity are Python's (``-2**2`` is -4, ``2**-1`` is 0.5, ``2**3**2``
is 512). Angles are in radians (``radians(30)`` converts). ``log`` is the natural
logarithm; ``atan2(y, x)`` and ``hypot(x, y)`` take two arguments, ``min`` and ``max``
two or more.

Limits: at most :data:`MAX_TEXT` characters, brackets at most :data:`MAX_DEPTH` deep,
and at most :data:`MAX_DEPTH` levels of nesting counted as a reader counts them: a
function call, a sign (``-x``) and an operand of a different operation (the ``a * b``
of ``a * b + c``) each open a level, and a number or name is the last; a chain of one
kind of operation (``+`` and ``-``, ``*`` and ``/``, or ``**``) is one level however
long (``x + x + ... + x``), as are brackets that change no grouping (``(x + x) + x``).

The text is checked for its length, bracket depth and tokens, then parsed by Python's
own parser (:func:`ast.parse`, which builds a tree and runs nothing), then compiled to a
frozen tree of this module's nodes, a chain of one operation becoming one node of many
operands; nothing of the text is ever executed (no ``eval``, no ``compile``). The
compiled tree is at most :data:`MAX_DEPTH` deep, so neither compiling nor evaluating it
recurses further, whatever text the limits let through. Evaluation is numpy arithmetic
on float64 arrays, broadcasting, with every floating-point warning silenced: a result
can be inf or NaN (``9**9**9`` is inf at once, never a long integer computation), and
the caller decides what that means.
"""

from __future__ import annotations

import ast
import math
import re
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

#: Longest expression text accepted (a relation is a line, not a program).
MAX_TEXT = 1000
#: Deepest nesting accepted: of brackets (checked on the text, before it is parsed) and
#: of the compiled tree, a chain of one operation counting once (module docstring).
#: Compiling and evaluation recurse this deep at most.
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

#: Python's binary operators by precedence level, each level left-associative but
#: ``**``. A chain of one level is one level of nesting (a reader sees ``1 + 2 - 3`` as
#: flat, though Python's tree nests it), refused operators included, so that a long
#: chain of ``//`` is refused for the ``//``, not for its depth.
_LEVEL: dict[type[ast.operator], int] = {
    ast.BitOr: 0,
    ast.BitXor: 1,
    ast.BitAnd: 2,
    ast.LShift: 3,
    ast.RShift: 3,
    ast.Add: 4,
    ast.Sub: 4,
    ast.Mult: 5,
    ast.Div: 5,
    ast.FloorDiv: 5,
    ast.Mod: 5,
    ast.MatMult: 5,
    ast.Pow: 6,
}

#: A decimal number of the language (module docstring), and the longer run of
#: characters Python might read as one number, so that what the language does not
#: accept is named whole (``0x1f``, ``1_000``, ``2.5j``).
_DECIMAL = re.compile(r"(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_NUMBER_LIKE = re.compile(
    r"0[xXoObB][0-9a-zA-Z_]*"
    r"|(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9][0-9_]*)(?:[eE][+-]?[0-9_]+)?[jJ]?"
)
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_PREFIXED = {"x": "a hexadecimal", "o": "an octal", "b": "a binary"}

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
class Chain:
    """``a op b op c ...``, evaluated left to right, each op ``+ -`` or each ``* /``.

    One node however long the chain, so that neither its depth nor the recursion of
    compiling or evaluating it grows with its length.
    """

    first: Node
    rest: tuple[tuple[str, Node], ...]


@dataclass(frozen=True)
class Power:
    """``a ** b ** c ...``, evaluated right to left (``2**3**2`` is ``2**(3**2)``)."""

    operands: tuple[Node, ...]


@dataclass(frozen=True)
class Call:
    """A call of a function of :data:`FUNCTIONS`."""

    function: str
    args: tuple[Node, ...]


#: A node of a compiled expression.
Node = Number | Name | Unary | Chain | Power | Call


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
    if isinstance(node, Chain):
        value = _evaluate(node.first, values)
        for op, term in node.rest:
            value = _OPERATOR[op](value, _evaluate(term, values))
        return np.asarray(value)
    if isinstance(node, Power):
        value = _evaluate(node.operands[-1], values)
        for base in reversed(node.operands[:-1]):
            value = np.power(_evaluate(base, values), value)
        return np.asarray(value)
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
        For text too long, too deeply bracketed or with a token outside the language
        (all checked before it is parsed), a syntax error, an expression nested too
        deep, or anything else outside the language, naming what was found and, where
        it is one place, its column in ``text``.
    """
    if len(text) > MAX_TEXT:
        raise ExpressionError(f"{len(text)} characters; an expression may have at most {MAX_TEXT}")
    body = text.strip()
    if not body:
        raise ExpressionError("empty: give an expression, e.g. 0.2 * (1 + shortfall)")
    # Python refuses a leading space; columns are the text's as written.
    lead = len(text) - len(text.lstrip())
    depth = 0
    for ch in text:
        depth += (ch in "([{") - (ch in ")]}")
        if depth > MAX_DEPTH:
            raise ExpressionError(f"brackets nested more than {MAX_DEPTH} deep")
    _check_tokens(body, lead)
    try:
        with warnings.catch_warnings():
            # Python's parser warns of some text (an invalid escape in a string) on
            # stderr; the text is refused or accepted here, never warned of.
            warnings.simplefilter("ignore")
            tree = ast.parse(body, mode="eval")
    except SyntaxError as exc:
        where = f" at column {exc.offset + lead}" if exc.offset else ""
        raise ExpressionError(f"not an expression{where}: {exc.msg}") from None
    except (RecursionError, MemoryError, ValueError) as exc:  # defence: the limits above
        raise ExpressionError(f"cannot be parsed: {type(exc).__name__}") from None
    _check_depth(tree.body)
    compiler = _Compiler(body, lead)
    root = compiler.compile(tree.body)
    return Expression(text, root, frozenset(compiler.names))


def _check_tokens(body: str, lead: int) -> None:
    """Refuse what Python reads but the grammar does not have, which its tree loses.

    Python's tree keeps a number's value, not its spelling (``0x10`` and ``16`` are one
    tree), and drops a comment, a backslash continuation and a comma before ``)``;
    it reads a non-ASCII letter as its ASCII look-alike (NFKC: ``ｌ`` is ``l``). These
    are found on the text. Anything else is left to the parser and the compiler,
    which name it better (``x.y`` is attribute access). The scan stops at a quote:
    what follows may be a string's content, and a string is refused anyway, so every
    accepted expression has been scanned whole.

    Parameters
    ----------
    body : str
        The text, stripped.
    lead : int
        How many characters were stripped from its start (for the columns).
    """
    i = 0
    while i < len(body):
        ch = body[i]
        at = f" at column {lead + i + 1}"
        if ch in "'\"":
            return
        if ch in " \t":
            i += 1
        elif ch in "\n\r":
            raise ExpressionError(f"a line break{at}: write the expression on one line")
        elif ch == "#":
            raise ExpressionError(
                f"a comment (#){at}: an expression has none; a TOML comment may follow the string"
            )
        elif ch == "\\":
            raise ExpressionError(
                f"a backslash{at} is not allowed: write the expression on one line"
            )
        elif ch == ",":
            if body[i + 1 :].lstrip(" \t").startswith(")"):
                raise ExpressionError(f"a comma before ){at}: give an argument after every comma")
            i += 1
        elif not ch.isascii() or not ch.isprintable():
            if ch.isascii():
                raise ExpressionError(
                    f"a control character (U+{ord(ch):04X}){at} is not allowed: separate "
                    "tokens with spaces"
                )
            raise ExpressionError(
                f"the character {ch!r} (U+{ord(ch):04X}){at} is not allowed: write names "
                "and numbers in ASCII"
            )
        elif (match := _NAME.match(body, i)) is not None:
            i = match.end()
        elif (match := _NUMBER_LIKE.match(body, i)) is not None:
            _check_number(match.group(), at)
            i = match.end()
        else:  # an operator or a bracket, or syntax the parser refuses
            i += 1


def _check_number(token: str, at: str) -> None:
    """Refuse a number not written in the grammar's decimal form (module docstring)."""
    decimal = _DECIMAL.fullmatch(token) is not None
    leading_zero = decimal and len(token) > 1 and token[0] == "0" and token.isdigit()
    if decimal and not leading_zero:
        return
    prefix = token[1:2].lower() if token[:1] == "0" else ""
    if prefix in _PREFIXED:
        try:
            hint = f"write it in decimal, {int(token, 0)}"
        except ValueError:
            hint = "write numbers in decimal (16, 0.5, 2e-3)"
        found = f"{_PREFIXED[prefix]} number"
    elif token[-1] in "jJ":
        found, hint = "a complex number", "only real numbers are allowed"
    elif "_" in token:
        plain = token.replace("_", "")
        found = "a number with underscores"
        hint = (
            f"write it without them, {plain}"
            if _DECIMAL.fullmatch(plain)
            else "write digits without underscores"
        )
    else:
        found, hint = "a whole number with a leading zero", f"write {int(token)}"
    raise ExpressionError(f"{found} {token}{at}: {hint}")


def _operands(node: ast.BinOp) -> list[tuple[ast.operator | None, ast.expr]]:
    """Return the chain of one precedence level that ``node`` heads, in the order written.

    Each operand with the operator before it (None for the first), found without
    recursion: ``a - b + c`` is ``(a - b) + c`` in Python's tree, a left-leaning
    spine; ``a ** b ** c`` is ``a ** (b ** c)``, a right-leaning one. A bracketed
    operand of the same level that does not lie on the spine (``a - (b + c)``) is an
    operand of its own.
    """
    chain: list[tuple[ast.operator | None, ast.expr]] = []
    if isinstance(node.op, ast.Pow):
        op: ast.operator | None = None
        right: ast.expr = node
        while isinstance(right, ast.BinOp) and isinstance(right.op, ast.Pow):
            chain.append((op, right.left))
            op, right = right.op, right.right
        chain.append((op, right))
        return chain
    level = _LEVEL[type(node.op)]
    left: ast.expr = node
    while isinstance(left, ast.BinOp) and _LEVEL[type(left.op)] == level:
        chain.append((left.op, left.right))
        left = left.left
    chain.append((None, left))
    return chain[::-1]


def _check_depth(root: ast.AST) -> None:
    """Refuse a tree deeper than :data:`MAX_DEPTH` (walked without recursion).

    A chain of one precedence level (:func:`_operands`) is one level, as it is one
    node once compiled.
    """
    stack = [(root, 1)]
    while stack:
        node, depth = stack.pop()
        if depth > MAX_DEPTH:
            raise ExpressionError(f"nested more than {MAX_DEPTH} levels deep")
        children: list[ast.AST]
        if isinstance(node, ast.BinOp):
            children = [operand for _, operand in _operands(node)]
        else:
            # Expressions only: an operator or a name's context is no level of its own.
            children = [c for c in ast.iter_child_nodes(node) if isinstance(c, ast.expr)]
        stack.extend((child, depth + 1) for child in children)


class _Compiler:
    """Python's tree to this module's nodes, collecting the names read.

    Recursion follows the nesting, which :func:`_check_depth` bounds.
    """

    def __init__(self, body: str, lead: int) -> None:
        self.encoded = body.encode()
        self.lead = lead
        self.names: set[str] = set()

    def column(self, offset: int) -> int:
        """Return the column in the text as written of a tree's offset (in UTF-8 bytes)."""
        return len(self.encoded[:offset].decode(errors="ignore")) + self.lead + 1

    def at(self, node: ast.AST) -> str:
        offset = getattr(node, "col_offset", None)
        return "" if offset is None else f" at column {self.column(offset)}"

    def between(self, left: ast.AST, right: ast.AST) -> str:
        """Where the operator between two operands is (past any closing bracket)."""
        start = getattr(left, "end_col_offset", None)
        end = getattr(right, "col_offset", None)
        if start is None or end is None:
            return self.at(left)
        gap = self.encoded[start:end]
        skipped = len(gap) - len(gap.lstrip(b" \t)"))
        return f" at column {self.column(start + skipped)}"

    def compile(self, node: ast.AST) -> Node:
        """Return this module's node for ``node``, or refuse what it is."""
        if isinstance(node, ast.Constant):
            return self.number(node)
        if isinstance(node, ast.Name):
            if node.id in CONSTANTS:
                return Number(CONSTANTS[node.id])
            if node.id in FUNCTIONS:
                raise ExpressionError(
                    f"{node.id}{self.at(node)} is a function: call it, e.g. {node.id}(x)"
                )
            self.names.add(node.id)
            return Name(node.id)
        if isinstance(node, ast.UnaryOp):
            if type(node.op) not in _UNARY:
                raise ExpressionError(self.refused(node.op, node))
            return Unary(_UNARY[type(node.op)], self.compile(node.operand))
        if isinstance(node, ast.BinOp):
            return self.chain(node)
        if isinstance(node, ast.Call):
            return self.call(node)
        raise ExpressionError(self.refused(node, node))

    def number(self, node: ast.Constant) -> Number:
        value = node.value
        if isinstance(value, bool) or not isinstance(value, int | float):
            kind = {
                bool: "a boolean",
                str: "a string",
                bytes: "bytes",
                complex: "a complex number",
            }
            found = kind.get(type(value), repr(value))
            raise ExpressionError(f"{found}{self.at(node)}: only numbers are allowed")
        try:
            number = float(value)
        except OverflowError:
            number = math.inf
        if not math.isfinite(number):  # 1e999 is read as inf: not the number written
            raise ExpressionError(f"a number too large for a float{self.at(node)}")
        return Number(number)

    def chain(self, node: ast.BinOp) -> Chain | Power:
        """One node for the chain of one level that ``node`` heads (:func:`_operands`)."""
        chain = _operands(node)
        compiled: list[tuple[str, Node]] = []
        previous = chain[0][1]
        for op, operand in chain:
            if op is not None:
                if type(op) not in _BINARY:
                    raise ExpressionError(self.refused(op, previous, operand))
                previous = operand
            compiled.append(("" if op is None else _BINARY[type(op)][0], self.compile(operand)))
        if isinstance(node.op, ast.Pow):
            return Power(tuple(n for _, n in compiled))
        return Chain(compiled[0][1], tuple(compiled[1:]))

    def call(self, node: ast.Call) -> Call:
        func = node.func
        at = self.at(node)
        if not isinstance(func, ast.Name):
            what = _REFUSED.get(type(func), "an expression")
            raise ExpressionError(
                f"a call of {what}{at}: call a function by its bare name, e.g. sqrt(x)"
            )
        name = func.id
        if name in CONSTANTS:
            raise ExpressionError(f"{name}{at} is a constant, not a function")
        if name not in FUNCTIONS:
            raise ExpressionError(
                f"unknown function {name}{at}; the functions are {', '.join(FUNCTIONS)}"
            )
        if node.keywords:
            raise ExpressionError(f"{name}(){at} takes no keyword arguments")
        fewest, most, _ = FUNCTIONS[name]
        n = len(node.args)
        if n < fewest or (most is not None and n > most):
            wanted = f"{fewest} or more" if most is None else f"{fewest}"
            plural = "" if wanted == "1" else "s"
            raise ExpressionError(f"{name}(){at} takes {wanted} argument{plural}, got {n}")
        return Call(name, tuple(self.compile(a) for a in node.args))

    def refused(self, what: ast.AST, node: ast.AST, right: ast.AST | None = None) -> str:
        """Return the refusal of ``what`` at ``node`` (an operator: between it and ``right``)."""
        if type(what) in _REFUSED_OPERATORS:
            found = f"the operator {_REFUSED_OPERATORS[type(what)]}"
        else:
            found = _REFUSED.get(type(what), f"{type(what).__name__} syntax")
        at = self.at(node) if right is None else self.between(node, right)
        allowed = "use numbers, variables, + - * / **, ( ) and functions"
        return f"{found}{at} is not allowed: {allowed}"
