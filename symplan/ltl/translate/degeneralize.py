"""Turn a transition-based generalized Büchi automaton into a state-based Büchi automaton.

The level-counter construction (Gastin & Oddoux, section 4; Courcoubetis et al.): a state
(s, i) remembers that marks 0..i-1 have been seen since the last accepting visit; an edge
skips over every mark it carries at once, and the states at level n are accepting. Levels
only matter inside accepting strongly connected components: an edge that enters another
component lands at the level where its target was first built (reusing states instead of
making new ones), and in components with no accepting cycle everything stays at level 0.
"""

from __future__ import annotations

from dataclasses import replace

from ...automata.reduce import Graph, scc_info
from .alternating import too_many_states

__all__ = ["degeneralize"]


def degeneralize(g: Graph, max_states: int) -> Graph:
    """Return a state-based Büchi automaton with the language of the generalized ``g``.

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

    initial = tuple(visit(s, 0) for s in g.initial)
    edges = []
    k = 0
    while k < len(order):
        s, level = order[k]
        for label, m, d in out[s]:
            if not good[comp[d]]:
                j = 0
            elif comp[d] != comp[s]:
                j = first_level.get(d, 0)
            else:
                j = 0 if level == n else level
                while j < n and m >> j & 1:
                    j += 1
            edges.append((k, label, 0, visit(d, j)))
        k += 1
    accepting = frozenset(i for i, (_, level) in enumerate(order) if level == n)
    return Graph(g.bdd, g.ap, len(order), initial, tuple(edges), 0, accepting)
