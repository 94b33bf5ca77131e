"""Print formulas in Spot's and in SPIN's syntax; ``parse`` reads both back.

``to_spot`` writes the fewest parentheses Spot's precedence table allows (the table is in
``grammar.lark``), so ``parse(to_spot(f)) == f`` for every formula ``parse`` returns. A node
that the parser never builds (an And directly inside an And, ...) is kept apart by
parentheses, so it too reads back as written.

``to_spin`` writes what SPIN and ltl2ba read: ``&& || ! -> <-> X <> [] U V``. SPIN has no
``xor``, ``W`` or ``M``, so they are rewritten with the laws

    a xor b = !(a <-> b)      a W b = (a U b) || []a      a M b = (a V b) && <>a

and ``parse(to_spin(f))`` equals ``f`` up to these rewrites. SPIN puts all Boolean binary
operators on one level and reads U and V left-associatively, so ``to_spin`` parenthesizes
every binary operand of a binary operator. Names SPIN cannot spell are double-quoted as in
Spot (SPIN itself cannot read those).
"""

from __future__ import annotations

import re

from .syntax import (
    And, Const, Equiv, Finally, Formula, Globally, Implies, Next, Not, Or, Prop, Release,
    StrongRelease, Until, WeakUntil, Xor,
)

__all__ = ["to_spot", "to_spin", "spot_name"]

# Precedence levels of grammar.lark, loosest first; atoms bind tightest.
_IMPL, _OR, _XOR, _AND, _TEMP, _UNARY, _ATOM = range(1, 8)

_SPOT_BINARY = {
    Implies: ("->", _IMPL), Equiv: ("<->", _IMPL), Xor: ("xor", _XOR),
    Until: ("U", _TEMP), Release: ("R", _TEMP), WeakUntil: ("W", _TEMP),
    StrongRelease: ("M", _TEMP),
}
_SPOT_UNARY = {Not: "!", Next: "X", Finally: "F", Globally: "G"}


def spot_name(name: str) -> str:
    """Return ``name`` as the parser reads it: bare if it is a plain name, else double-quoted."""
    from .parse import KEYWORDS, NAME_PATTERN  # parse imports syntax, which imports this module

    if NAME_PATTERN.fullmatch(name) and name.lower() not in KEYWORDS:
        return name
    return '"' + name.replace("\\", "\\\\").replace('"', '\\"') + '"'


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
    if kind in _SPOT_UNARY:
        arg = _spot(f.arg, _UNARY)
        op = _SPOT_UNARY[kind]
        # Spot's habit: unary operators glued to their operand (GFa, X!a, F(a | b)).
        text = op + arg if _gluable(op, f.arg, arg) else f"{op} {arg}"
        level = _UNARY
    elif kind is And or kind is Or:
        level = _AND if kind is And else _OR
        # Operands one level tighter: the parser flattens same-operator chains, so a nested
        # And inside an And was built by hand and must keep its parentheses.
        text = (" & " if kind is And else " | ").join(_spot(a, level + 1) for a in f.args)
    else:
        op, level = _SPOT_BINARY[kind]
        if kind is Xor:  # left-associative
            left, right = _spot(f.left, _XOR), _spot(f.right, _XOR + 1)
        elif level == _IMPL:  # right-associative, both on one level
            left, right = _spot(f.left, _IMPL + 1), _spot(f.right, _IMPL)
        else:  # binary temporal: right-associative, operands unary or tighter on the left
            left, right = _spot(f.left, _UNARY), _spot(f.right, _TEMP)
        text = f"{left} {op} {right}"
    return f"({text})" if level < need else text


def _gluable(op: str, arg: Formula, text: str) -> bool:
    # "F" glued to the name "alse" would read as the constant "False".
    if isinstance(arg, Const):
        return False
    return not (op == "F" and re.match(r"(?i)alse(?![A-Za-z0-9_.])", text))


_SPIN_BINARY = {Implies: "->", Equiv: "<->", Until: "U", Release: "V"}
_SPIN_UNARY = {Not: "!", Next: "X ", Finally: "<>", Globally: "[]"}


def to_spin(f: Formula) -> str:
    """Return ``f`` in SPIN's syntax (xor, W and M rewritten; see the module docstring)."""
    return _spin(f)


def _spin_rewrite(f: Formula) -> Formula:
    if isinstance(f, Xor):
        return Not(Equiv(f.left, f.right))
    if isinstance(f, WeakUntil):
        return Or((Until(f.left, f.right), Globally(f.left)))
    if isinstance(f, StrongRelease):
        return And((Release(f.left, f.right), Finally(f.left)))
    return f


def _spin_operand(f: Formula) -> str:
    """Print an operand of a binary operator: bare only if atomic or unary."""
    text = _spin(f)
    return text if isinstance(_spin_rewrite(f), (Const, Prop, *_SPIN_UNARY)) else f"({text})"


def _spin(f: Formula) -> str:
    f = _spin_rewrite(f)
    if isinstance(f, Const):
        return "true" if f.value else "false"
    if isinstance(f, Prop):
        return spot_name(f.name)
    kind = type(f)
    if kind in _SPIN_UNARY:
        return _SPIN_UNARY[kind] + _spin_operand(f.arg)
    if kind is And or kind is Or:
        return (" && " if kind is And else " || ").join(_spin_operand(a) for a in f.args)
    return f"{_spin_operand(f.left)} {_SPIN_BINARY[kind]} {_spin_operand(f.right)}"
