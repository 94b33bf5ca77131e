"""The LTL abstract syntax: immutable formula values (paper, Def. 2.2, with the usual derived operators).

A formula is a tree of frozen nodes. Nodes compare and hash structurally; the hash is cached
because the translator keys dictionaries by formulas. Constructors build exactly what they are
given (the parser's output round-trips through the printers); the smart constructors
``conj``, ``disj`` and ``neg`` flatten, deduplicate and fold constants, and are what the
rewrites and the translator use.
"""

from __future__ import annotations

import inspect
import re
from dataclasses import FrozenInstanceError
from typing import Any, TypeVar, dataclass_transform
from collections.abc import Iterable, Iterator

from .names import spot_name

__all__ = [
    "Formula", "Const", "Prop", "Not", "And", "Or", "Xor", "Implies", "Equiv",
    "Next", "Finally", "Globally", "Until", "Release", "WeakUntil", "StrongRelease",
    "TRUE", "FALSE", "conj", "disj", "neg", "props", "is_propositional", "evaluate",
    "subformulas", "UNARY", "BINARY", "BOOLEAN", "to_spot",
]


class Formula:
    """Base of every formula node."""

    __slots__ = ("_hash",)
    _hash: int

    def children(self) -> tuple[Formula, ...]:
        """Return the direct subformulas, left to right."""
        raise NotImplementedError

    def __str__(self) -> str:
        return to_spot(self)

    # Structural hash, computed once; equality checks the hash before walking the tree.
    def _cached_hash(self) -> int:
        try:
            return self._hash
        except AttributeError:
            h = hash((type(self).__name__, *self._key()))
            object.__setattr__(self, "_hash", h)
            return h

    def _eq(self, other: object) -> bool:
        if self is other:
            return True
        if type(self) is not type(other):
            return NotImplemented if not isinstance(other, Formula) else False
        return hash(self) == hash(other) and self._key() == other._key()

    def _key(self) -> tuple[Any, ...]:
        raise NotImplementedError

    def __and__(self, other: Formula) -> Formula:
        return conj(self, other)

    def __or__(self, other: Formula) -> Formula:
        return disj(self, other)

    def __invert__(self) -> Formula:
        return neg(self)


_F = TypeVar("_F", bound="Formula")


@dataclass_transform(frozen_default=True, eq_default=False)
def _node(cls: type[_F]) -> type[_F]:
    """Make ``cls`` an immutable node with the cached structural hash, its fields its annotations.

    What ``dataclass(frozen=True, slots=True)`` would make — ``__init__`` (then the class's
    ``__post_init__`` check), ``__repr__``, slots, no assignment, pickling — written out once
    here: making fifteen dataclasses took ~10 ms, a twentieth of a whole ``symplan translate``
    process (benchmarks/startup.md).
    """
    fields = tuple(inspect.get_annotations(cls))  # its own, in order (not its bases')
    check = cls.__dict__.get("__post_init__")
    name = cls.__qualname__

    def __init__(self: Any, *values: Any) -> None:
        if len(values) != len(fields):
            raise TypeError(f"{name}() takes {len(fields)} argument(s) ({', '.join(fields)}), not {len(values)}")
        for field, value in zip(fields, values):
            object.__setattr__(self, field, value)
        if check is not None:
            check(self)
        # Hash eagerly, children first: a deep formula never hashes by deep recursion.
        self._cached_hash()

    def __repr__(self: Any) -> str:
        return f"{name}({', '.join(f'{field}={getattr(self, field)!r}' for field in fields)})"

    namespace = {k: v for k, v in cls.__dict__.items() if k not in ("__dict__", "__weakref__")}
    namespace.update(
        __slots__=fields, __match_args__=fields, __init__=__init__, __repr__=__repr__,
        __hash__=Formula._cached_hash, __eq__=Formula._eq, __setattr__=_frozen, __delattr__=_frozen,
        __reduce__=lambda self: (type(self), self._key()),
        _key=lambda self: tuple([getattr(self, field) for field in fields]),
    )
    return type(cls.__name__, cls.__bases__, namespace)  # a new class: slots cannot be added to one


def _frozen(self: Any, name: str, *value: Any) -> None:
    raise FrozenInstanceError(f"cannot assign to field {name!r}" if value else f"cannot delete field {name!r}")


@_node
class Const(Formula):
    value: bool

    def children(self) -> tuple[Formula, ...]:
        return ()


@_node
class Prop(Formula):
    name: str

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ValueError("a proposition needs a non-empty name")

    def children(self) -> tuple[Formula, ...]:
        return ()


@_node
class Not(Formula):
    arg: Formula

    def children(self) -> tuple[Formula, ...]:
        return (self.arg,)


@_node
class And(Formula):
    args: tuple[Formula, ...]

    def __post_init__(self) -> None:
        if len(self.args) < 2:
            raise ValueError("And needs at least two operands (use conj() to build from any number)")

    def children(self) -> tuple[Formula, ...]:
        return self.args


@_node
class Or(Formula):
    args: tuple[Formula, ...]

    def __post_init__(self) -> None:
        if len(self.args) < 2:
            raise ValueError("Or needs at least two operands (use disj() to build from any number)")

    def children(self) -> tuple[Formula, ...]:
        return self.args


class _Binary(Formula):
    __slots__ = ()
    left: Formula
    right: Formula

    def children(self) -> tuple[Formula, ...]:
        return (self.left, self.right)


class _Unary(Formula):
    __slots__ = ()
    arg: Formula

    def children(self) -> tuple[Formula, ...]:
        return (self.arg,)


@_node
class Xor(_Binary):
    left: Formula
    right: Formula


@_node
class Implies(_Binary):
    left: Formula
    right: Formula


@_node
class Equiv(_Binary):
    left: Formula
    right: Formula


@_node
class Next(_Unary):
    arg: Formula


@_node
class Finally(_Unary):
    arg: Formula


@_node
class Globally(_Unary):
    arg: Formula


@_node
class Until(_Binary):
    """``left U right``: right eventually holds, left holds at every position before."""

    left: Formula
    right: Formula


@_node
class Release(_Binary):
    """``left R right``: right holds up to and including the first position where left holds."""

    left: Formula
    right: Formula


@_node
class WeakUntil(_Binary):
    """``left W right`` = ``(left U right) | G left``."""

    left: Formula
    right: Formula


@_node
class StrongRelease(_Binary):
    """``left M right`` = ``(left R right) & F left``."""

    left: Formula
    right: Formula


TRUE = Const(True)
FALSE = Const(False)
UNARY = (Not, Next, Finally, Globally)
BINARY = (Xor, Implies, Equiv, Until, Release, WeakUntil, StrongRelease)


def _flatten(kind: type[And] | type[Or], args: Iterable[Formula]) -> Iterator[Formula]:
    for a in args:
        if isinstance(a, kind):
            yield from a.args
        else:
            yield a


def conj(*args: Formula) -> Formula:
    """Return the conjunction of ``args``, flattened, deduplicated (order kept), constants folded."""
    out: dict[Formula, None] = {}
    for a in _flatten(And, args):
        if a == FALSE:
            return FALSE
        if a != TRUE:
            out[a] = None
    for a in out:
        if neg(a) in out:
            return FALSE
    if not out:
        return TRUE
    if len(out) == 1:
        return next(iter(out))
    return And(tuple(out))


def disj(*args: Formula) -> Formula:
    """Return the disjunction of ``args``, flattened, deduplicated (order kept), constants folded."""
    out: dict[Formula, None] = {}
    for a in _flatten(Or, args):
        if a == TRUE:
            return TRUE
        if a != FALSE:
            out[a] = None
    for a in out:
        if neg(a) in out:
            return TRUE
    if not out:
        return FALSE
    if len(out) == 1:
        return next(iter(out))
    return Or(tuple(out))


def neg(f: Formula) -> Formula:
    """Return the negation of ``f``, folding constants and double negation."""
    if isinstance(f, Const):
        return FALSE if f.value else TRUE
    if isinstance(f, Not):
        return f.arg
    return Not(f)


def subformulas(f: Formula) -> Iterator[Formula]:
    """Yield every subformula of ``f`` (with repetitions), parents before children."""
    stack = [f]
    while stack:
        g = stack.pop()
        yield g
        stack.extend(reversed(g.children()))


def props(f: Formula) -> frozenset[str]:
    """Return the names of the atomic propositions ``f`` mentions."""
    return frozenset(g.name for g in subformulas(f) if isinstance(g, Prop))


#: The node types of propositional formulas.
BOOLEAN = (Const, Prop, Not, And, Or, Xor, Implies, Equiv)


def is_propositional(f: Formula) -> bool:
    """Tell whether ``f`` has no temporal operator."""
    return all(isinstance(g, BOOLEAN) for g in subformulas(f))


def evaluate(f: Formula, true_props: frozenset[str] | set[str]) -> bool:
    """Evaluate the propositional formula ``f`` on the letter ``true_props`` (a set of propositions).

    Raises ``ValueError`` on a temporal operator: a letter says nothing about the future.
    """
    if isinstance(f, Const):
        return f.value
    if isinstance(f, Prop):
        return f.name in true_props
    if isinstance(f, Not):
        return not evaluate(f.arg, true_props)
    if isinstance(f, And):
        return all(evaluate(a, true_props) for a in f.args)
    if isinstance(f, Or):
        return any(evaluate(a, true_props) for a in f.args)
    if isinstance(f, Xor):
        return evaluate(f.left, true_props) != evaluate(f.right, true_props)
    if isinstance(f, Implies):
        return (not evaluate(f.left, true_props)) or evaluate(f.right, true_props)
    if isinstance(f, Equiv):
        return evaluate(f.left, true_props) == evaluate(f.right, true_props)
    raise ValueError(f"not a propositional formula: {type(f).__name__} is temporal")


# -- Spot's text (``str(f)``): here beside the nodes, so that printing needs no other module ------
# Precedence levels of grammar.lark, loosest first; atoms bind tightest.
_IMPL, _OR, _XOR, _AND, _TEMP, _UNARY, _ATOM = range(1, 8)

_SPOT_BINARY: dict[type[Formula], tuple[str, int]] = {
    Implies: ("->", _IMPL), Equiv: ("<->", _IMPL), Xor: ("xor", _XOR),
    Until: ("U", _TEMP), Release: ("R", _TEMP), WeakUntil: ("W", _TEMP),
    StrongRelease: ("M", _TEMP),
}
_SPOT_UNARY: dict[type[Formula], str] = {Not: "!", Next: "X", Finally: "F", Globally: "G"}


def to_spot(f: Formula) -> str:
    """Return ``f`` in Spot's syntax with the fewest parentheses that read back as ``f``."""
    return _spot(f, 0)


def _spot(f: Formula, need: int) -> str:
    """Print ``f`` where the context needs a node of precedence level ``need`` or tighter."""
    if isinstance(f, Const):
        return "true" if f.value else "false"
    if isinstance(f, Prop):
        return spot_name(f.name)
    kind = type(f)
    node: Any = f  # its fields, by its kind below
    if kind in _SPOT_UNARY:
        arg = _spot(node.arg, _UNARY)
        op = _SPOT_UNARY[kind]
        # Spot's habit: unary operators glued to their operand (GFa, X!a, F(a | b)).
        text = op + arg if _gluable(op, node.arg, arg) else f"{op} {arg}"
        level = _UNARY
    elif kind is And or kind is Or:
        level = _AND if kind is And else _OR
        # Operands one level tighter: the parser flattens same-operator chains, so a nested
        # And inside an And was built by hand and must keep its parentheses.
        text = (" & " if kind is And else " | ").join(_spot(a, level + 1) for a in node.args)
    else:
        op, level = _SPOT_BINARY[kind]
        if kind is Xor:  # left-associative
            left, right = _spot(node.left, _XOR), _spot(node.right, _XOR + 1)
        elif level == _IMPL:  # right-associative, both on one level
            left, right = _spot(node.left, _IMPL + 1), _spot(node.right, _IMPL)
        else:  # binary temporal: right-associative, operands unary or tighter on the left
            left, right = _spot(node.left, _UNARY), _spot(node.right, _TEMP)
        text = f"{left} {op} {right}"
    return f"({text})" if level < need else text


def _gluable(op: str, arg: Formula, text: str) -> bool:
    # "F" glued to the name "alse" would read as the constant "False".
    if isinstance(arg, Const):
        return False
    return not (op == "F" and re.match(r"(?i)alse(?![A-Za-z0-9_.])", text))
