"""Translate an LTL formula in negation normal form to a very weak alternating automaton.

Gastin & Oddoux (CAV 2001), section 2. The states are the subformulas that are neither a
conjunction, a disjunction nor a constant; a transition is a pair (cube, set of successor
states) read as "on a letter of the cube, all these states must accept the rest of the word".
Sets of states are bit masks over state indices. The final (co-Büchi) states are the
until-like subformulas (``U``, ``F``, ``M``): a run is accepting when no branch stays in one
forever. Each transition list is kept free of dominated pairs (Gastin & Oddoux's first
simplification): (a, e) is dropped when some (a', e') has a ⇒ a' and e' ⊆ e.
"""

from __future__ import annotations

from dataclasses import dataclass

from ...errors import ResourceLimit
from ..syntax import (
    Const, Finally, Formula, Globally, Next, Not, Prop, Release, StrongRelease, Until,
    WeakUntil, And, Or,
)
from .cubes import TOP, Cube, conjoin, implies, literal

__all__ = ["Alternating", "Transition", "build_alternating", "too_many_states"]

Transition = tuple[Cube, int]  # (label, mask of successor states)


def too_many_states(limit: int) -> ResourceLimit:
    """Return the error for an automaton that outgrows ``limit`` states."""
    return ResourceLimit(f"the automaton of this formula exceeds {limit} states (--max-states)")


@dataclass(frozen=True)
class Alternating:
    """A very weak alternating automaton over the letters of ``ap``.

    ``delta[q]`` are the transitions of state ``q`` (formula ``states[q]``); ``initial`` is the
    formula in disjunctive normal form over states (one mask per disjunct); ``final`` is the
    mask of the co-Büchi states.
    """

    ap: tuple[str, ...]
    states: tuple[Formula, ...]
    delta: tuple[tuple[Transition, ...], ...]
    initial: tuple[Transition, ...]
    final: int


def prune(ts: list[Transition]) -> list[Transition]:
    """Drop the dominated transitions and merge pairs whose labels join into one cube."""
    changed = True
    while changed:
        changed = False
        out: list[Transition] = []
        for t in ts:
            if any(implies(t[0], u[0]) and u[1] & ~t[1] == 0 for u in out):
                continue
            out = [u for u in out if not (implies(u[0], t[0]) and t[1] & ~u[1] == 0)]
            out.append(t)
        # Two labels differing in the sign of exactly one literal, same successors: one cube.
        merged: list[Transition] = []
        for t in out:
            for k, u in enumerate(merged):
                if u[1] == t[1] and _joinable(u[0], t[0]):
                    merged[k] = (_join(u[0], t[0]), t[1])
                    changed = True
                    break
            else:
                merged.append(t)
        ts = merged
    return ts


def _joinable(a: Cube, b: Cube) -> bool:
    diff = (a[0] ^ b[0]) | (a[1] ^ b[1])
    return (a[0] ^ b[0]) == (a[1] ^ b[1]) and diff != 0 and diff & (diff - 1) == 0


def _join(a: Cube, b: Cube) -> Cube:
    keep = ~(a[0] ^ b[0])
    return (a[0] & keep, a[1] & keep)


def product(xs: list[Transition], ys: list[Transition]) -> list[Transition]:
    """Return the pruned pairwise conjunctions of two transition lists."""
    out = []
    for a, e in xs:
        for b, f in ys:
            c = conjoin(a, b)
            if c is not None:
                out.append((c, e | f))
    return prune(out)


def build_alternating(f: Formula, ap: tuple[str, ...], max_states: int) -> Alternating:
    """Return the very weak alternating automaton of the NNF formula ``f``.

    Raises ResourceLimit when it would have more than ``max_states`` states.
    """
    ap_index = {p: i for i, p in enumerate(ap)}
    index: dict[Formula, int] = {}
    states: list[Formula] = []
    delta: list[list[Transition]] = []
    final = 0

    def state(g: Formula) -> int:
        nonlocal final
        q = index.get(g)
        if q is not None:
            return q
        q = index[g] = len(states)
        if q >= max_states:
            raise too_many_states(max_states)
        states.append(g)
        delta.append([])
        if isinstance(g, (Until, Finally, StrongRelease)):
            final |= 1 << q
        delta[q] = body(g, 1 << q)
        return q

    def bar(g: Formula) -> list[Transition]:
        # The formula as a DNF over states: what X g asks of the next position.
        if isinstance(g, Const):
            return [(TOP, 0)] if g.value else []
        if isinstance(g, And):
            acc = [(TOP, 0)]
            for a in g.args:
                acc = product(acc, bar(a))
            return acc
        if isinstance(g, Or):
            return prune([t for a in g.args for t in bar(a)])
        return [(TOP, 1 << state(g))]

    def trans(g: Formula) -> list[Transition]:
        if isinstance(g, Const):
            return [(TOP, 0)] if g.value else []
        if isinstance(g, Prop):
            return [(literal(ap_index[g.name], True), 0)]
        if isinstance(g, Not):
            if not isinstance(g.arg, Prop):
                raise ValueError(f"not in negation normal form: {g!r}")
            return [(literal(ap_index[g.arg.name], False), 0)]
        if isinstance(g, And):
            acc = [(TOP, 0)]
            for a in g.args:
                acc = product(acc, trans(a))
            return acc
        if isinstance(g, Or):
            return prune([t for a in g.args for t in trans(a)])
        return delta[state(g)]

    def body(g: Formula, bit: int) -> list[Transition]:
        loop = [(TOP, bit)]
        if isinstance(g, (Prop, Not)):
            return trans(g)
        if isinstance(g, Next):
            return bar(g.arg)
        if isinstance(g, Until):
            return prune(trans(g.right) + product(trans(g.left), loop))
        if isinstance(g, WeakUntil):
            return prune(trans(g.right) + product(trans(g.left), loop))
        if isinstance(g, Release):
            return product(trans(g.right), prune(trans(g.left) + loop))
        if isinstance(g, StrongRelease):
            return prune(product(trans(g.left), trans(g.right)) + product(trans(g.right), loop))
        if isinstance(g, Finally):
            return prune(trans(g.arg) + loop)
        if isinstance(g, Globally):
            return product(trans(g.arg), loop)
        raise ValueError(f"not in negation normal form: {type(g).__name__}")

    initial = bar(f)
    return Alternating(
        ap=ap,
        states=tuple(states),
        delta=tuple(tuple(d) for d in delta),
        initial=tuple(initial),
        final=final,
    )
