"""Turn a transition-based generalized Büchi automaton into a state-based Büchi automaton.

The level-counter construction (Gastin & Oddoux, section 4; Courcoubetis et al.): a state
(s, i) remembers that marks 0..i-1 have been seen since the last accepting visit; an edge
skips over every mark it carries at once, and the states at level n are accepting. Levels
only matter inside accepting strongly connected components: an edge that enters another
component lands at the level where its target was first built (reusing states instead of
making new ones), and in components with no accepting cycle everything stays at level 0.

The order of the marks changes the result a lot (a formula like GF a ∧ GF b ∧ G(a → X(¬a U b))
wants its levels in the order its runs meet the marks). So ``degeneralize_best`` first drops
the marks that others imply, then sizes the plain degeneralization for many orders (cheap),
and fully reduces only the few most promising ones.
"""

from __future__ import annotations

from dataclasses import replace
from itertools import permutations
from typing import Callable, Sequence

from ...automata.reduce import Graph, sccs, scc_info
from .alternating import too_many_states

_SEARCH_BUDGET = 4000  # edges × marks beyond which the mark order is not searched

__all__ = ["degeneralize", "degeneralize_best", "drop_implied_marks", "reorder_marks"]


def degeneralize(g: Graph, max_states: int, enter_accepting: bool = False) -> Graph:
    """Return a state-based Büchi automaton with the language of the generalized ``g``.

    Any level is a correct start inside a component (only what repeats counts), so the
    entry level is free: the one the target was first built at, else 0 — or, with
    ``enter_accepting``, the accepting level n (what ``F a`` wants: one accepting sink).
    Raises ResourceLimit when it would have more than ``max_states`` states.
    """
    n = g.num_marks
    if g.accepting is not None:
        return g
    if n == 0:
        return replace(g, accepting=frozenset(range(g.num_states)))
    comp, good = scc_info(g)
    out: list[list] = [[] for _ in range(g.num_states)]
    for s, label, m, d in g.edges:
        out[s].append((label, m, d))
    index: dict[tuple[int, int], int] = {}
    first_level: dict[int, int] = {}
    order: list[tuple[int, int]] = []

    def visit(s: int, level: int) -> int:
        key = (s, level)
        i = index.get(key)
        if i is None:
            i = index[key] = len(order)
            if i >= max_states:
                raise too_many_states(max_states)
            order.append(key)
            first_level.setdefault(s, level)
        return i

    entry = n if enter_accepting else 0
    initial = tuple(visit(s, entry if good[comp[s]] else 0) for s in g.initial)
    edges = []
    k = 0
    while k < len(order):
        s, level = order[k]
        for label, m, d in out[s]:
            if not good[comp[d]]:
                j = 0
            elif comp[d] != comp[s]:
                j = first_level.get(d, entry)
            else:
                j = 0 if level == n else level
                while j < n and m >> j & 1:
                    j += 1
            edges.append((k, label, 0, visit(d, j)))
        k += 1
    accepting = frozenset(i for i, (_, level) in enumerate(order) if level == n)
    return Graph(g.bdd, g.ap, len(order), initial, tuple(edges), 0, accepting)


def _cycle_edges(g: Graph) -> list[int]:
    """Return the indices of the edges inside a strongly connected component (on some cycle)."""
    comp, _ = scc_info(g)
    return [k for k, (s, _, _, d) in enumerate(g.edges) if comp[s] == comp[d]]


def reorder_marks(g: Graph, order: Sequence[int]) -> Graph:
    """Return ``g`` with mark ``order[i]`` renamed ``i``; marks left out of ``order`` vanish."""
    def rename(m: int) -> int:
        return sum(1 << i for i, k in enumerate(order) if m >> k & 1)

    edges = tuple((s, lb, rename(m), d) for s, lb, m, d in g.edges)
    return replace(g, edges=edges, num_marks=len(order))


def drop_implied_marks(g: Graph) -> Graph:
    """Remove each mark whose edges (on cycles) include another mark's edges.

    A cycle through the other then passes it too, so no cycle changes its verdict (of two
    marks on the same edges the first is kept). Edges on no cycle do not count.
    """
    inner = _cycle_edges(g)
    carriers = [frozenset(k for k in inner if g.edges[k][2] >> j & 1) for j in range(g.num_marks)]
    keep = [
        j for j in range(g.num_marks)
        if not any(
            i != j and (carriers[i] < carriers[j] or (carriers[i] == carriers[j] and i < j))
            for i in range(g.num_marks)
        )
    ]
    return g if len(keep) == g.num_marks else reorder_marks(g, keep)


def _plain_size(
    g: Graph, comp: list[int], good: list[bool], order: Sequence[int], enter: bool, max_states: int
) -> int:
    """Return the number of useful states ``degeneralize`` would build for this order and policy.

    The same construction as ``degeneralize`` on integers only (no labels), then the count of
    states that reach an accepting cycle: the cheap score the search ranks candidates by.
    """
    n = len(order)
    table = [sum(1 << i for i, k in enumerate(order) if m >> k & 1) for m in range(1 << g.num_marks)]
    out: list[list[tuple[int, int]]] = [[] for _ in range(g.num_states)]
    for s, _, m, d in g.edges:
        out[s].append((table[m], d))
    entry = n if enter else 0
    index: dict[tuple[int, int], int] = {}
    first_level: dict[int, int] = {}
    order_: list[tuple[int, int]] = []
    succ: list[list[int]] = []

    def visit(s: int, level: int) -> int:
        i = index.get((s, level))
        if i is None:
            i = index[(s, level)] = len(order_)
            if i >= max_states:
                raise too_many_states(max_states)
            order_.append((s, level))
            succ.append([])
            first_level.setdefault(s, level)
        return i

    for s in g.initial:
        visit(s, entry if good[comp[s]] else 0)
    k = 0
    while k < len(order_):
        s, level = order_[k]
        for m, d in out[s]:
            if not good[comp[d]]:
                j = 0
            elif comp[d] != comp[s]:
                j = first_level.get(d, entry)
            else:
                j = 0 if level == n else level
                while j < n and m >> j & 1:
                    j += 1
            succ[k].append(visit(d, j))
        k += 1
    ba_comp = sccs(len(order_), succ)
    accepting_comp = {
        ba_comp[i] for i, (_, level) in enumerate(order_)
        if level == n and any(ba_comp[j] == ba_comp[i] for j in succ[i])
    }
    pred: list[list[int]] = [[] for _ in order_]
    for i, ss in enumerate(succ):
        for j in ss:
            pred[j].append(i)
    alive = {i for i in range(len(order_)) if ba_comp[i] in accepting_comp}
    stack = list(alive)
    while stack:
        for p in pred[stack.pop()]:
            if p not in alive:
                alive.add(p)
                stack.append(p)
    return len(alive)


def _candidates(g: Graph, max_states: int, limit: int = 120) -> list[tuple[tuple[int, ...], bool]]:
    """Return (mark order, entry policy) pairs, best first by the plain degeneralization's size."""
    n = g.num_marks
    comp, good = scc_info(g)

    def size(order, enter: bool = False) -> int:
        return _plain_size(g, comp, good, order, enter, max_states)

    orders: list[tuple[int, ...]]
    if len(g.edges) * n > _SEARCH_BUDGET:
        orders = [tuple(range(n))]  # too large to search: the natural order, both policies
    elif n <= 5:
        orders = list(permutations(range(n)))
    else:
        # Too many orders: insert the marks one by one where the partial order is smallest.
        order: list[int] = []
        for j in range(n):
            tries = [tuple(order[:i] + [j] + order[i:]) for i in range(len(order) + 1)]
            order = list(min(tries, key=lambda o: size(o + tuple(k for k in range(n) if k not in o))))
        orders = [tuple(range(n)), tuple(order)]
    pairs = [(o, e) for o in orders[:limit] for e in (False, True)]
    sizes = {p: size(*p) for p in pairs}
    return sorted(pairs, key=lambda p: sizes[p])


def degeneralize_best(
    g: Graph, max_states: int, finish: Callable[[Graph], Graph], tries: int = 10
) -> Graph:
    """Degeneralize ``g`` in a few promising ways; return the smallest after ``finish``."""
    if g.accepting is not None:
        return finish(g)
    g = drop_implied_marks(g)
    best = None
    seen = set()
    for order, enter in _candidates(g, max_states)[:tries]:
        h = degeneralize(reorder_marks(g, order), max_states, enter)
        key = (h.initial, h.edges, h.accepting)
        if key in seen:  # orders that differ only on marks no edge tells apart
            continue
        seen.add(key)
        h = finish(h)
        if best is None or (h.num_states, len(h.edges)) < (best.num_states, len(best.edges)):
            best = h
    return best
