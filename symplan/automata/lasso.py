"""Whether a state-based Büchi-type automaton accepts an ultimately periodic word ``prefix · cycle^ω``.

The verifiers' question for every plan (``symplan.verify`` reads the plan's labels as such a
word), and the tests' for the translator's automata and the LDBA. Nodes are the pairs
(automaton state, position in the lasso) reachable from the initial states; the word is accepted
iff a cycle among the nodes at loop positions passes an accepting state, i.e. some strongly
connected component of them holds an accepting node and an edge. Tarjan's algorithm
(``components.sccs``) answers that in one pass, linear in the nodes and edges — a search from each
accepting node instead took 11.3 s against 0.025 s for a 3,000-state chain read against a
2,000-letter cycle.
"""

from __future__ import annotations

from typing import Callable, Collection, Hashable, Iterable, Sequence, TypeVar

from .components import sccs

__all__ = ["accepts_lasso"]

#: an automaton state
S = TypeVar("S", bound=Hashable)


def accepts_lasso(initial: Iterable[S], successors: Callable[[S, frozenset[str]], Iterable[S]],
                  accepting: Collection[S], prefix: Sequence[frozenset[str]],
                  cycle: Sequence[frozenset[str]]) -> bool:
    """Tell whether an automaton accepts ``prefix · cycle^ω``.

    The automaton is given by its ``initial`` states, ``successors(state, letter)`` and its
    ``accepting`` states (the module docstring says how).
    """
    if not cycle:
        raise ValueError("a lasso needs a non-empty cycle")
    word = list(prefix) + list(cycle)
    p, n = len(prefix), len(word)

    def nxt(i: int) -> int:
        return i + 1 if i + 1 < n else p

    out: dict[tuple[S, int], list[tuple[S, int]]] = {}  # the loop nodes' successors, in the order found
    start = [(s, 0) for s in initial]
    seen = set(start)
    stack = list(start)
    while stack:
        s, i = u = stack.pop()
        succ_u = [(t, nxt(i)) for t in successors(s, word[i])]
        if i >= p:
            out[u] = succ_u
        for v in succ_u:
            if v not in seen:
                seen.add(v)
                stack.append(v)
    nodes = list(out)
    number = {v: k for k, v in enumerate(nodes)}
    succ = [[number[v] for v in out[u]] for u in nodes]
    comp = sccs(len(nodes), succ)
    size = [0] * (max(comp, default=-1) + 1)
    for c in comp:
        size[c] += 1
    return any(s in accepting and (size[comp[v]] > 1 or v in succ[v]) for v, (s, _) in enumerate(nodes))
