"""Negation normal form, kept here only until ``symplan.ltl.normal`` lands (then deleted)."""

from __future__ import annotations

from ..syntax import (
    And, Const, Equiv, Finally, Formula, Globally, Implies, Next, Not, Or, Prop, Release,
    StrongRelease, Until, WeakUntil, Xor, conj, disj, neg,
)


def nnf(f: Formula, negate: bool = False) -> Formula:
    """Return ``f`` (or ``¬f``) with negations on propositions only."""
    if isinstance(f, Const):
        return Const(f.value != negate)
    if isinstance(f, Prop):
        return Not(f) if negate else f
    if isinstance(f, Not):
        return nnf(f.arg, not negate)
    if isinstance(f, (And, Or)):
        args = [nnf(a, negate) for a in f.args]
        return (disj if isinstance(f, And) == negate else conj)(*args)
    if isinstance(f, Implies):
        return nnf(Or((Not(f.left), f.right)), negate)
    if isinstance(f, Equiv):
        a, b = f.left, f.right
        return nnf(Or((And((a, b)), And((Not(a), Not(b))))), negate)
    if isinstance(f, Xor):
        return nnf(Equiv(f.left, f.right), not negate)
    if isinstance(f, Next):
        return Next(nnf(f.arg, negate))
    if isinstance(f, Finally):
        return (Globally if negate else Finally)(nnf(f.arg, negate))
    if isinstance(f, Globally):
        return (Finally if negate else Globally)(nnf(f.arg, negate))
    pairs = {Until: Release, Release: Until, WeakUntil: StrongRelease, StrongRelease: WeakUntil}
    for kind, dual in pairs.items():
        if isinstance(f, kind):
            if negate:
                # ¬(a U b) = ¬a R ¬b, ¬(a W b) = ¬a M ¬b, and the duals.
                return dual(nnf(f.left, True), nnf(f.right, True))
            return kind(nnf(f.left), nnf(f.right))
    raise ValueError(f"unknown formula node {type(f).__name__}")
