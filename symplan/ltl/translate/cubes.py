"""Cubes: conjunctions of literals over indexed propositions, as a pair of bit masks.

A cube ``(pos, neg)`` stands for the letters where every proposition of ``pos`` is true and
every proposition of ``neg`` is false. The alternating and generalized automata label their
transitions with cubes, as LTL2BA does: conjunction is a bitwise or, implication a subset test.
"""

from __future__ import annotations

__all__ = ["Cube", "TOP", "conjoin", "implies", "literal"]

Cube = tuple[int, int]
TOP: Cube = (0, 0)


def literal(index: int, positive: bool) -> Cube:
    """Return the cube of one literal on proposition ``index``."""
    bit = 1 << index
    return (bit, 0) if positive else (0, bit)


def conjoin(a: Cube, b: Cube) -> Cube | None:
    """Return the cube ``a ∧ b``, or None when it is contradictory."""
    pos, neg = a[0] | b[0], a[1] | b[1]
    return None if pos & neg else (pos, neg)


def implies(a: Cube, b: Cube) -> bool:
    """Tell whether every letter of ``a`` is a letter of ``b`` (b's literals are among a's)."""
    return b[0] & ~a[0] == 0 and b[1] & ~a[1] == 0
