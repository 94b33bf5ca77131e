"""Turn a very weak alternating automaton into a transition-based generalized Büchi automaton.

Gastin & Oddoux (CAV 2001), section 3. A state is a set of alternating states (a mask), read
as their conjunction; its transitions are the products of one transition per member. There is
one acceptance mark per final (until-like) alternating state f: a transition carries it when
its target does not contain f, or when f's own component chose a transition leaving f.
Products are built one member at a time and pruned as they grow (Gastin & Oddoux's
simplification of the generalized automaton): (a, e, M) is dropped when some (a', e', M') has
a ⇒ a', e' ⊆ e and M ⊆ M' — anything the dropped one accepts the other accepts too.
"""

from __future__ import annotations

from dataclasses import dataclass

from .alternating import Alternating, too_many_states
from .cubes import TOP, Cube, conjoin, implies

__all__ = ["Generalized", "build_generalized"]

MarkedTransition = tuple[Cube, int, int]  # (label, target mask, mark mask over final states)


@dataclass(frozen=True)
class Generalized:
    """A generalized Büchi automaton whose edges ``(src, cube, marks, dst)`` carry marks.

    ``states[i]`` is the mask of alternating states that state ``i`` conjoins; mark ``k``
    stands for the ``k``-th final alternating state; ``num_marks`` of them in all.
    """

    states: tuple[int, ...]
    initial: tuple[int, ...]
    edges: tuple[tuple[int, Cube, int, int], ...]
    num_marks: int


def _prune(ts: list[MarkedTransition]) -> list[MarkedTransition]:
    out: list[MarkedTransition] = []
    for t in ts:
        if any(implies(t[0], u[0]) and u[1] & ~t[1] == 0 and t[2] & ~u[2] == 0 for u in out):
            continue
        out = [
            u for u in out
            if not (implies(u[0], t[0]) and t[1] & ~u[1] == 0 and u[2] & ~t[2] == 0)
        ]
        out.append(t)
    return out


def _members(mask: int):
    while mask:
        low = mask & -mask
        yield low.bit_length() - 1
        mask ^= low


def transitions(vwaa: Alternating, mask: int) -> list[MarkedTransition]:
    """Return the pruned transitions of the conjunction ``mask`` of alternating states."""
    partial: list[MarkedTransition] = [(TOP, 0, 0)]
    for q in _members(mask):
        bit = 1 << q
        is_final = vwaa.final & bit
        grown = []
        for a, e, m in partial:
            for b, f in vwaa.delta[q]:
                c = conjoin(a, b)
                if c is None:
                    continue
                grown.append((c, e | f, m | bit if is_final and not f & bit else m))
        partial = _prune(grown)
        if not partial:
            break
    # A final state absent from the target is fulfilled as well.
    return [(a, e, m | (vwaa.final & ~e)) for a, e, m in partial]


def build_generalized(vwaa: Alternating, max_states: int) -> Generalized:
    """Return the generalized Büchi automaton of ``vwaa``, reachable part only.

    Raises ResourceLimit when it would have more than ``max_states`` states.
    """
    index: dict[int, int] = {}
    order: list[int] = []

    def visit(mask: int) -> int:
        i = index.get(mask)
        if i is None:
            i = index[mask] = len(order)
            if i >= max_states:
                raise too_many_states(max_states)
            order.append(mask)
        return i

    initial = tuple(dict.fromkeys(visit(e) for _, e in _initial(vwaa)))
    raw_edges = []
    k = 0
    while k < len(order):
        for a, e, m in transitions(vwaa, order[k]):
            raw_edges.append((k, a, m, visit(e)))
        k += 1
    # Number the final states that some state mentions; the others mark every edge.
    used = 0
    for mask in order:
        used |= mask & vwaa.final
    finals = list(_members(used))
    edges = []
    for src, a, m, dst in raw_edges:
        marks = 0
        for j, f in enumerate(finals):
            if m >> f & 1:
                marks |= 1 << j
        edges.append((src, a, marks, dst))
    return Generalized(tuple(order), initial, tuple(edges), len(finals))


def _initial(vwaa: Alternating) -> list[tuple[Cube, int]]:
    # The initial disjuncts are pure state sets (their labels are always the full cube).
    return [t for t in vwaa.initial if t[0] == TOP]
