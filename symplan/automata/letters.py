"""Labels as sets of letters: a BDD over few variables as a Python int, one bit per assignment.

A simulation compares what two states read letter by letter. Over a small alphabet the letters
a label reads fit in one integer (bit i is the i-th assignment of the labels' variables), so
unions, intersections and inclusions are single integer operations instead of BDD calls, and
a union of many labels never grows the way a BDD of labels and class variables can.
"""

from __future__ import annotations

from typing import Any, Iterable

__all__ = ["MAX_LETTER_VARS", "LetterSets"]

#: Up to this many variables (2^12 letters) labels become integers; above, the BDDs are kept.
MAX_LETTER_VARS = 12


class LetterSets:
    """Turn the BDD labels over ``variables`` (at most ``MAX_LETTER_VARS``) into letter sets.

    The first variable in the BDD's order is the most significant bit of a letter's index, so
    the two cofactors of a node are the two halves of its set. Each BDD node is converted
    once (a memo per node and depth).
    """

    def __init__(self, bdd: Any, variables: Iterable[str]):
        self.bdd = bdd
        self.order = sorted(set(variables), key=bdd.level_of_var)
        if len(self.order) > MAX_LETTER_VARS:
            raise ValueError(f"{len(self.order)} variables are too many letters")
        self.memo: dict[tuple[Any, int], int] = {}

    @classmethod
    def of(cls, bdd: Any, labels: Iterable[Any]) -> LetterSets | None:
        """Return the converter for ``labels``, or None when they use too many variables."""
        support: set[str] = set()
        for u in set(labels):
            support |= bdd.support(u)
            if len(support) > MAX_LETTER_VARS:
                return None
        return cls(bdd, support)

    def bits(self, u: Any) -> int:
        """Return the set of letters of ``u`` (a BDD over the converter's variables)."""
        return self._bits(u, 0)

    def _bits(self, u: Any, depth: int) -> int:
        bdd = self.bdd
        width = len(self.order) - depth  # variables left below this depth
        if u == bdd.false:
            return 0
        if u == bdd.true:
            return (1 << (1 << width)) - 1
        key = (u, depth)
        known = self.memo.get(key)
        if known is not None:
            return known
        x = self.order[depth]
        if u.var == x:  # the node's children; a complemented node complements both
            lo, hi = u.low, u.high
            if u.negated:
                lo, hi = ~lo, ~hi
        else:  # u does not depend on x: both halves are the same
            lo = hi = u
        half = 1 << (width - 1)
        b = self._bits(lo, depth + 1) | (self._bits(hi, depth + 1) << half)
        self.memo[key] = b
        return b
