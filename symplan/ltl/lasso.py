"""Decide LTL on an ultimately periodic word ``prefix · cycle^ω``, by fixpoints over its positions.

This is the semantics every language-correctness test trusts (and ``symplan.verify``), so it
is independent of the rest of ``symplan.ltl``: it handles every node of ``syntax.py``
directly, without the normal forms.

The word has positions ``0 .. n-1`` (``n = len(prefix) + len(cycle)``); the successor of
``i`` is ``i + 1``, and the successor of the last position is ``len(prefix)``, the start of
the cycle. On this one-successor graph a position satisfies a formula exactly when the
corresponding suffix of the infinite word does, so each subformula's truth is a set of
positions, kept as the bits of an ``int``. ``X`` is a shift; ``U`` and ``M`` are least
fixpoints, ``R`` and ``W`` greatest ones, each reached in at most ``n + 1`` rounds.
"""

from __future__ import annotations

from typing import Iterable, Sequence

from .syntax import (
    And, Const, Equiv, Finally, Formula, Globally, Implies, Next, Not, Or, Prop, Release,
    StrongRelease, Until, WeakUntil, Xor,
)

__all__ = ["holds_on_lasso", "LassoWord"]


class LassoWord:
    """An ultimately periodic word; evaluates formulas on it, remembering every subformula."""

    def __init__(self, prefix: Sequence[Iterable[str]], cycle: Sequence[Iterable[str]]):
        if len(cycle) == 0:
            raise ValueError("the cycle of a lasso needs at least one letter")
        self.letters = [frozenset(a) for a in (*prefix, *cycle)]
        self.loop = len(prefix)
        self.n = len(self.letters)
        self.full = (1 << self.n) - 1
        self._memo: dict[Formula, int] = {}

    def holds(self, f: Formula, position: int = 0) -> bool:
        """Tell whether ``f`` holds at ``position`` (a position of the lasso, 0 = the start)."""
        if not 0 <= position < self.n:
            raise ValueError(f"position {position} is not in 0..{self.n - 1}")
        return bool(self.positions(f) >> position & 1)

    def positions(self, f: Formula) -> int:
        """Return the set of positions where ``f`` holds, as the bits of an ``int``."""
        memo = self._memo
        # Iterative post-order, so deep formulas do not hit Python's recursion limit.
        stack = [f]
        while stack:
            g = stack[-1]
            if g in memo:
                stack.pop()
                continue
            pending = [c for c in g.children() if c not in memo]
            if pending:
                stack.extend(pending)
                continue
            stack.pop()
            memo[g] = self._eval(g)
        return memo[f]

    def _next(self, m: int) -> int:
        """Positions whose successor is in ``m``."""
        last = (m >> self.loop & 1) << (self.n - 1)
        return (m >> 1) | last

    def _fixpoint(self, start: int, update) -> int:
        """Iterate ``update`` from ``start`` (0: least, all: greatest) until it is stable."""
        z = start
        while True:
            new = update(z)
            if new == z:
                return z
            z = new

    def _eval(self, g: Formula) -> int:
        m = self._memo
        full = self.full
        if isinstance(g, Const):
            return full if g.value else 0
        if isinstance(g, Prop):
            bits = 0
            for i, letter in enumerate(self.letters):
                if g.name in letter:
                    bits |= 1 << i
            return bits
        if isinstance(g, Not):
            return full & ~m[g.arg]
        if isinstance(g, And):
            bits = full
            for a in g.args:
                bits &= m[a]
            return bits
        if isinstance(g, Or):
            bits = 0
            for a in g.args:
                bits |= m[a]
            return bits
        if isinstance(g, Next):
            return self._next(m[g.arg])
        X, fix = self._next, self._fixpoint
        if isinstance(g, Finally):  # least Z = b | X Z
            b = m[g.arg]
            return fix(0, lambda z: b | X(z))
        if isinstance(g, Globally):  # greatest Z = b & X Z
            b = m[g.arg]
            return fix(full, lambda z: b & X(z))
        a, b = m[g.left], m[g.right]
        if isinstance(g, Xor):
            return a ^ b
        if isinstance(g, Implies):
            return (full & ~a) | b
        if isinstance(g, Equiv):
            return full & ~(a ^ b)
        if isinstance(g, Until):  # least Z = b | (a & X Z)
            return fix(0, lambda z: b | (a & X(z)))
        if isinstance(g, Release):  # greatest Z = b & (a | X Z)
            return fix(full, lambda z: b & (a | X(z)))
        if isinstance(g, WeakUntil):  # greatest Z = b | (a & X Z)
            return fix(full, lambda z: b | (a & X(z)))
        if isinstance(g, StrongRelease):  # least Z = b & (a | X Z)
            return fix(0, lambda z: b & (a | X(z)))
        raise TypeError(f"not a formula node: {type(g).__name__}")


def holds_on_lasso(
    f: Formula, prefix: Sequence[Iterable[str]], cycle: Sequence[Iterable[str]]
) -> bool:
    """Tell whether the word ``prefix · cycle^ω`` satisfies ``f`` (each letter: the true propositions)."""
    return LassoWord(prefix, cycle).holds(f)
