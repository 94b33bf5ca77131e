"""Strongly connected components of a small graph given as successor lists (an automaton's states).

The translator's reductions and the symbolic engine's staged searches both need them; the graphs
are automata (tens to thousands of states), so plain Python is the right tool.
"""

from __future__ import annotations

__all__ = ["sccs"]


def sccs(n: int, succ: list[list[int]]) -> list[int]:
    """Return the strongly connected component index of each state (Tarjan, iterative).

    Components are numbered in the order Tarjan's search completes them, which is a reverse
    topological order: an edge between two components goes from a larger index to a smaller one
    (a sink's component is completed first). ``succ[v]`` lists the successors of state ``v``.
    """
    index = [-1] * n
    low = [0] * n
    comp = [-1] * n
    on_stack = [False] * n
    stack: list[int] = []
    counter = 0
    ncomp = 0
    for root in range(n):
        if index[root] >= 0:
            continue
        work = [(root, 0)]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack[root] = True
        while work:
            v, i = work[-1]
            if i < len(succ[v]):
                work[-1] = (v, i + 1)
                w = succ[v][i]
                if index[w] < 0:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on_stack[w] = True
                    work.append((w, 0))
                elif on_stack[w]:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    u = work[-1][0]
                    low[u] = min(low[u], low[v])
                if low[v] == index[v]:
                    while True:
                        w = stack.pop()
                        on_stack[w] = False
                        comp[w] = ncomp
                        if w == v:
                            break
                    ncomp += 1
    return comp
