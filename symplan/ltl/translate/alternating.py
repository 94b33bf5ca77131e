"""Translate an LTL formula in negation normal form to a very weak alternating automaton.

Gastin & Oddoux (CAV 2001), section 2. The states are the subformulas that are neither a
conjunction, a disjunction nor a constant; a transition is a pair (label, set of successor
states) read as "on a letter of the label, all these states must accept the rest of the word".
Labels are BDDs over the propositions; sets of states are bit masks over state indices. The
final states are the until-like subformulas (``U``, ``F``, ``M``): a run accepts when no
branch stays in one forever, i.e. every branch in a final state eventually takes one of its
"good" transitions (those that leave it).

One addition to Gastin & Oddoux, after Babiak et al. (TACAS 2012, LTL3BA): a state ``G F φ`` is
final too, with its good transitions the ones that start an obligation φ; its branch accepts
when it takes them infinitely often. ``G F a`` then needs one state and no companion ``F a``
state, so ``GF p1 ∧ … ∧ GF pn`` has a one-state generalized automaton instead of 2^n states.

Every transition list is kept pruned (Gastin & Oddoux's simplification, done on letters rather
than on cubes): one label per successor set, and a letter is dropped from (a, e) when some
(a', e') with e' ⊊ e reads it too — asking less of the future is never worse.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ...errors import ResourceLimit
from ..syntax import (
    And, Const, Finally, Formula, Globally, Next, Not, Or, Prop, Release, StrongRelease, Until,
    WeakUntil,
)

__all__ = [
    "Alternating", "Transition", "StateTransition", "build_alternating", "too_many_states",
    "prune", "product",
]

Transition = tuple[Any, int]  # (label BDD, mask of successor states)
StateTransition = tuple[Any, int, bool]  # (label, successors, good for the state's acceptance)


def too_many_states(limit: int, why: str = "") -> ResourceLimit:
    """Return the error for an automaton that outgrows ``limit`` states."""
    return ResourceLimit(f"the automaton of this formula exceeds {limit} states (--max-states){why}")


@dataclass(frozen=True)
class Alternating:
    """A very weak alternating automaton over the letters of ``ap`` (BDD manager ``bdd``).

    ``delta[q]`` are the transitions ``(label, successors, good)`` of state ``q`` (formula
    ``states[q]``); ``initial`` is the formula in disjunctive normal form over states (one
    mask per disjunct); ``final`` is the mask of the states whose branches must take good
    transitions infinitely often (``good`` is False for every transition of the others).
    """

    bdd: Any
    ap: tuple[str, ...]
    states: tuple[Formula, ...]
    delta: tuple[tuple[StateTransition, ...], ...]
    initial: tuple[int, ...]
    final: int


def prune(bdd, ts: list[Transition]) -> list[Transition]:
    """Join the labels of equal successor sets; remove letters a smaller successor set reads."""
    groups: dict[int, Any] = {}
    for a, e in ts:
        groups[e] = groups[e] | a if e in groups else a
    items = [(a, e) for e, a in groups.items() if a != bdd.false]
    out = []
    for a, e in items:
        better = bdd.false
        for a2, e2 in items:
            if e2 != e and e2 & ~e == 0:
                better |= a2
        if better != bdd.false:
            a &= ~better
        if a != bdd.false:
            out.append((a, e))
    return out


def prune_state(bdd, ts: list[StateTransition]) -> list[StateTransition]:
    """Prune a state's transitions: a good transition is never worse than a bad one."""
    groups: dict[tuple[int, bool], Any] = {}
    for a, e, good in ts:
        key = (e, good)
        groups[key] = groups[key] | a if key in groups else a
    items = [(a, e, good) for (e, good), a in groups.items() if a != bdd.false]
    out = []
    for a, e, good in items:
        better = bdd.false
        for a2, e2, good2 in items:
            if (e2, good2) != (e, good) and e2 & ~e == 0 and (good2 or not good):
                better |= a2
        if better != bdd.false:
            a &= ~better
        if a != bdd.false:
            out.append((a, e, good))
    return out


def product(bdd, xs: list[Transition], ys: list[Transition]) -> list[Transition]:
    """Return the pruned pairwise conjunctions of two transition lists."""
    out = []
    for a, e in xs:
        for b, f in ys:
            c = a & b
            if c != bdd.false:
                out.append((c, e | f))
    return prune(bdd, out)


def build_alternating(f: Formula, ap: tuple[str, ...], bdd, max_states: int) -> Alternating:
    """Return the very weak alternating automaton of the NNF formula ``f``.

    ``bdd`` is a manager with the variables ``ap``. Raises ResourceLimit when the automaton
    would have more than ``max_states`` states.
    """
    index: dict[Formula, int] = {}
    states: list[Formula] = []
    delta: list[list[StateTransition]] = []
    final = 0
    top = [(bdd.true, 0)]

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
        bit = 1 << q
        if _recurrence(g) is not None:
            final |= bit
            delta[q] = recurrence(g, bit)
        elif isinstance(g, (Until, Finally, StrongRelease)):
            final |= bit
            delta[q] = prune_state(bdd, [(a, e, not e & bit) for a, e in body(g, bit)])
        else:
            delta[q] = [(a, e, False) for a, e in body(g, bit)]
        return q

    def recurrence(g: Formula, bit: int) -> list[StateTransition]:
        # G F φ: start an obligation φ now (good) or postpone (bad); either way stay.
        loop = [(bdd.true, bit)]
        start = product(bdd, trans(_recurrence(g)), loop)
        return prune_state(bdd, [(a, e, True) for a, e in start] + [(bdd.true, bit, False)])

    def bar(g: Formula) -> list[Transition]:
        # The formula as a DNF over states: what X g asks of the next position.
        if isinstance(g, Const):
            return top if g.value else []
        if isinstance(g, And):
            acc = top
            for a in g.args:
                acc = product(bdd, acc, bar(a))
            return acc
        if isinstance(g, Or):
            return prune(bdd, [t for a in g.args for t in bar(a)])
        return [(bdd.true, 1 << state(g))]

    def trans(g: Formula) -> list[Transition]:
        if isinstance(g, Const):
            return top if g.value else []
        if isinstance(g, Prop):
            return [(bdd.var(g.name), 0)]
        if isinstance(g, Not):
            if not isinstance(g.arg, Prop):
                raise ValueError(f"not in negation normal form: {g!r}")
            return [(~bdd.var(g.arg.name), 0)]
        if isinstance(g, And):
            acc = top
            for a in g.args:
                acc = product(bdd, acc, trans(a))
            return acc
        if isinstance(g, Or):
            return prune(bdd, [t for a in g.args for t in trans(a)])
        return prune(bdd, [(a, e) for a, e, _ in delta[state(g)]])

    def body(g: Formula, bit: int) -> list[Transition]:
        loop = [(bdd.true, bit)]
        if isinstance(g, (Prop, Not)):
            return trans(g)
        if isinstance(g, Next):
            return bar(g.arg)
        if isinstance(g, (Until, WeakUntil)):
            return prune(bdd, trans(g.right) + product(bdd, trans(g.left), loop))
        if isinstance(g, Release):
            return product(bdd, trans(g.right), prune(bdd, trans(g.left) + loop))
        if isinstance(g, StrongRelease):
            # a M b = b U (a & b)
            both = product(bdd, trans(g.left), trans(g.right))
            return prune(bdd, both + product(bdd, trans(g.right), loop))
        if isinstance(g, Finally):
            return prune(bdd, trans(g.arg) + loop)
        if isinstance(g, Globally):
            return product(bdd, trans(g.arg), loop)
        raise ValueError(f"not in negation normal form: {type(g).__name__}")

    initial = tuple(e for _, e in bar(f))  # bar's labels are always true
    return Alternating(
        bdd=bdd,
        ap=ap,
        states=tuple(states),
        delta=tuple(tuple(d) for d in delta),
        initial=initial,
        final=final,
    )


def _recurrence(g: Formula) -> Formula | None:
    """Return φ when ``g`` is ``G F φ``, else None."""
    if isinstance(g, Globally) and isinstance(g.arg, Finally):
        return g.arg.arg
    return None
