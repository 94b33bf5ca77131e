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
from typing import Any, Callable, Sequence

from ...errors import ResourceLimit

from ...automata.limits import Work, too_many_states
from ...automata.reduce import Graph, scc_info, trim

_SEARCH_BUDGET = 4000  # edges × marks beyond which the mark order is not searched
_SEARCH_SHARE = 0.25  # of the work budget, beyond which ranking candidate orders stops
_TRIES_SHARE = 0.5  # of the work budget, beyond which no further candidate is finished
_TRIES_EDGES = 4000  # edges finished in all, beyond which no further candidate is started

__all__ = ["degeneralize", "degeneralize_best", "drop_implied_marks", "reorder_marks"]



def _next_level(level: int, marks: int, n: int) -> int:
    """Return the level counter after an edge carrying ``marks`` inside a component.

    Level ``n`` is the accepting one; leaving it starts over at 0, and every mark the edge
    carries in the awaited order moves the counter one level up.
    """
    j = 0 if level == n else level
    while j < n and marks >> j & 1:
        j += 1
    return j

def degeneralize(g: Graph, max_states: int, enter_accepting: bool = False, work: Work | None = None) -> Graph:
    """Return a state-based Büchi automaton with the language of the generalized ``g``.

    Any level is a correct start inside a component (only what repeats counts), so the
    entry level is free: the one the target was first built at, else 0 — or, with
    ``enter_accepting``, the accepting level n (what ``F a`` wants: one accepting sink).
    Raises ResourceLimit when it would have more than ``max_states`` states, or when building
    it spends the rest of ``work`` (one step per edge made).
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
    edges: list[tuple[int, Any, int, int]] = []
    k = 0
    while k < len(order):
        s, level = order[k]
        if work is not None:
            work.spend(len(out[s]))
        # One edge per target right away: a state of GF p1 & … & GF pn has 2^n edges, which
        # the levels would otherwise copy n + 1 times.
        joined: dict[int, object] = {}
        for label, m, d in out[s]:
            if not good[comp[d]]:
                j = 0
            elif comp[d] != comp[s]:
                j = first_level.get(d, entry)
            else:
                j = _next_level(level, m, n)
            t = visit(d, j)
            joined[t] = joined[t] | label if t in joined else label
        edges.extend((k, label, 0, t) for t, label in joined.items())
        k += 1
    accepting = frozenset(i for i, (_, level) in enumerate(order) if level == n)
    return Graph(g.bdd, g.ap, len(order), initial, tuple(edges), 0, accepting)


def _cycle_edges(g: Graph) -> list[int]:
    """Return the indices of the edges inside a strongly connected component (on some cycle)."""
    comp, _ = scc_info(g)
    return [k for k, (s, _, _, d) in enumerate(g.edges) if comp[s] == comp[d]]


def reorder_marks(g: Graph, order: Sequence[int]) -> Graph:
    """Return ``g`` with mark ``order[i]`` renamed ``i``; marks left out of ``order`` vanish."""
    table: dict[int, int] = {}  # per mark set on an edge, not per possible mark set

    def rename(m: int) -> int:
        if m not in table:
            table[m] = sum(1 << i for i, k in enumerate(order) if m >> k & 1)
        return table[m]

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


class _PlainSizes:
    """Size the plain degeneralization of one trimmed ``g`` for many mark orders, cheaply.

    The same construction as ``degeneralize`` on integers only (no labels): the cheap score
    the search ranks candidates by. Every state it builds is useful, because ``g`` is trimmed:
    a state in an accepting component can collect the marks in any order and come back to
    the accepting level, and a state elsewhere reaches such a component; so the score is the
    number of states built, with no search for accepting cycles. What does not depend on the
    order (each edge's kind, the entry targets) is worked out once here.
    """

    def __init__(self, g: Graph, max_states: int, work: Work):
        comp, good = scc_info(g)
        self.g, self.max_states, self.work = g, max_states, work
        self.n = g.num_marks
        self.good_initial = [(s, good[comp[s]]) for s in g.initial]
        # Per state, its edges as (marks, target, kind): 0 into a component with no accepting
        # cycle (level 0), 1 into another accepting component (its first level), 2 inside
        # the component (the level counter moves).
        self.out: list[list[tuple[int, int, int]]] = [[] for _ in range(g.num_states)]
        for s, _, m, d in g.edges:
            kind = 0 if not good[comp[d]] else 1 if comp[d] != comp[s] else 2
            self.out[s].append((m, d, kind))
        self.mark_sets = {m for _, _, m, _ in g.edges}
        self._moves: dict[tuple[int, ...], list[dict[int, int]]] = {}

    def moves(self, order: Sequence[int]) -> list[dict[int, int]]:
        """Return ``moves[level][m]``: the level after an edge inside a component carrying ``m``.

        Worked out once per order (both entry policies size it) from the mark sets on edges
        (there may be 2^n others).
        """
        key = tuple(order)
        moves = self._moves.get(key)
        if moves is None:
            n = self.n
            renamed = {m: sum(1 << i for i, k in enumerate(key) if m >> k & 1) for m in self.mark_sets}
            moves = self._moves[key] = [
                {m: _next_level(level, r, n) for m, r in renamed.items()} for level in range(n + 1)]
        return moves

    def size(self, order: Sequence[int], enter: bool) -> int:
        """Return the number of states ``degeneralize`` would build for this order and policy.

        Spends one step of ``work`` per edge of ``g`` and per edge visited.
        """
        n, max_states, out = self.n, self.max_states, self.out
        moves = self.moves(order)
        self.work.spend(len(self.g.edges))
        entry = n if enter else 0
        levels = n + 1
        seen = bytearray(self.g.num_states * levels)  # s * levels + level
        first_level: dict[int, int] = {}
        queue: list[tuple[int, int]] = []
        for s, good in self.good_initial:
            level = entry if good else 0
            if not seen[s * levels + level]:
                seen[s * levels + level] = 1
                queue.append((s, level))
                first_level.setdefault(s, level)
        if len(queue) > max_states:
            raise too_many_states(max_states)
        k = 0
        while k < len(queue):
            s, level = queue[k]
            edges = out[s]
            move = moves[level]
            self.work.spend(len(edges))
            for m, d, kind in edges:
                if kind == 2:
                    j = move[m]
                elif kind == 1:
                    j = first_level.get(d, entry)
                else:
                    j = 0
                key = d * levels + j
                if not seen[key]:
                    if len(queue) >= max_states:
                        raise too_many_states(max_states)
                    seen[key] = 1
                    queue.append((d, j))
                    if d not in first_level:
                        first_level[d] = j
            k += 1
        return len(queue)


def _candidates(
    g: Graph, max_states: int, work: Work, finished: int, limit: int = 120
) -> list[tuple[tuple[int, ...], bool]]:
    """Return (mark order, entry policy) pairs, best first by the plain degeneralization's size
    when there are more than ``finished`` of them (the number the caller finishes).

    The search is optional effort: it stops (keeping what it ranked) once a quarter of
    ``work`` is used, so many marks never make it exponential.
    """
    n = g.num_marks
    sizer = _PlainSizes(g, max_states, work)
    natural = tuple(range(n))

    def size(order: Sequence[int], enter: bool = False) -> int:
        return sizer.size(order, enter)

    def affordable() -> bool:
        return work.share(_SEARCH_SHARE)

    orders: list[tuple[int, ...]]
    if len(g.edges) * n > _SEARCH_BUDGET:
        orders = [natural]  # too large to search: the natural order, both policies
    elif n <= 5:
        orders = list(permutations(range(n)))
    else:
        # Too many orders: insert the marks one by one where the partial order is smallest.
        order: list[int] = []
        for j in range(n):
            if not affordable():
                order = []
                break
            tries = [tuple(order[:i] + [j] + order[i:]) for i in range(len(order) + 1)]
            order = list(min(tries, key=lambda o: size(o + tuple(k for k in range(n) if k not in o))))
        orders = [natural, tuple(order)] if order else [natural]
    pairs = [(o, e) for o in orders[:limit] for e in (False, True)]
    if len(pairs) <= finished:
        return pairs  # all of them get finished: no need to rank
    sizes: dict[tuple[tuple[int, ...], bool], float] = {}
    for p in pairs:  # unranked pairs (the search ran out) go last, in their order
        sizes[p] = size(*p) if p[0] == natural or affordable() else float("inf")
    return sorted(pairs, key=lambda p: sizes[p])


def degeneralize_best(
    g: Graph, max_states: int, finish: Callable[[Graph], Graph], tries: int = 10,
    work: Work | None = None,
) -> Graph:
    """Degeneralize ``g`` in a few promising ways; return the smallest after ``finish``.

    The first way is always finished (its ResourceLimit, from ``max_states`` or ``work``,
    propagates); the others only while less than half of ``work`` is used and the ways
    finished so far have fewer than ``_TRIES_EDGES`` edges in all (each finish simulates
    the whole automaton: on large ones a second try costs more than it can save), and one
    that runs out of work is dropped.
    """
    if work is None:
        work = Work(max_states)
    if g.accepting is not None:
        return finish(g)
    g = trim(drop_implied_marks(g))  # as built (trim keeps a trimmed g as it is): _PlainSizes needs it
    best = None
    seen = set()
    finished_edges = 0
    for order, enter in _candidates(g, max_states, work, tries)[:tries]:
        if best is not None and (not work.share(_TRIES_SHARE) or finished_edges > _TRIES_EDGES):
            break
        try:
            h = degeneralize(reorder_marks(g, order), max_states, enter, work)
            key = (h.initial, h.edges, h.accepting)
            if key in seen:  # orders that differ only on marks no edge tells apart
                continue
            seen.add(key)
            finished_edges += len(h.edges)
            h = finish(h)
        except ResourceLimit:
            if best is None:
                raise
            break
        if best is None or (h.num_states, len(h.edges)) < (best.num_states, len(best.edges)):
            best = h
    assert best is not None  # the first candidate is always tried to the end
    return best
