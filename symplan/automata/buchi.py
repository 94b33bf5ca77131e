"""The state-based Büchi automaton (paper, Def. 2.3) with propositional guards on its edges.

An edge ``(src, guard, dst)`` stands for every letter σ ⊆ AP with ``evaluate(guard, σ)``:
the alphabet 2^AP is never enumerated. States are indices ``0..n-1``; ``names`` are for
people and file formats.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

from ..errors import ModelError
from ..ltl.syntax import BOOLEAN, FALSE, Formula, Prop, evaluate
from .lasso import accepts_lasso as lasso_accepted

__all__ = ["Buchi", "Edge", "unique_names"]

Edge = tuple[int, Formula, int]


def unique_names(names: list[str]) -> list[str]:
    """Return ``names`` with repeats renamed ``name_2``, ``name_3``… (file formats may repeat names)."""
    seen: set[str] = set()
    out = []
    for name in names:
        base, k = name, 1
        while name in seen:
            k += 1
            name = f"{base}_{k}"
        seen.add(name)
        out.append(name)
    return out


@dataclass(frozen=True)
class Buchi:
    """A Büchi automaton B = (S, S0, 2^AP, δ, F).

    Parameters
    ----------
    names : one name per state; state ``i`` is ``names[i]``.
    initial : the initial states S0.
    accepting : the accepting states F.
    edges : ``(src, guard, dst)`` triples; ``guard`` is a propositional formula over ``ap``.
    ap : the atomic propositions of the alphabet (at least those the guards mention).
    """

    names: tuple[str, ...]
    initial: frozenset[int]
    accepting: frozenset[int]
    edges: tuple[Edge, ...]
    ap: frozenset[str] = frozenset()
    _cache: dict = field(default_factory=dict, init=False, repr=False, compare=False, hash=False)

    def __post_init__(self) -> None:
        n = len(self.names)
        object.__setattr__(self, "names", tuple(self.names))
        object.__setattr__(self, "initial", frozenset(self.initial))
        object.__setattr__(self, "accepting", frozenset(self.accepting))
        object.__setattr__(self, "edges", tuple(self.edges))
        if len(set(self.names)) != n:
            raise ModelError("automaton: two states share a name")
        for s in (*self.initial, *self.accepting):
            if not 0 <= s < n:
                raise ModelError(f"automaton: state index {s} out of range 0..{n - 1}")
        mentioned: set[str] = set()
        # ids of the guards' nodes seen: guards share nodes, and automata share guard objects
        # (the edges keep them all alive), so each node is checked once.
        checked: set[int] = set()
        for src, guard, dst in self.edges:
            if not (0 <= src < n and 0 <= dst < n):
                raise ModelError(f"automaton: edge {src}->{dst} names a state out of range 0..{n - 1}")
            if id(guard) in checked:
                continue
            if not isinstance(guard, Formula):
                raise ModelError(f"automaton: the guard of edge {src}->{dst} is not propositional")
            stack = [guard]
            while stack:
                g = stack.pop()
                if id(g) in checked:
                    continue
                if not isinstance(g, BOOLEAN):
                    raise ModelError(f"automaton: the guard of edge {src}->{dst} is not propositional")
                checked.add(id(g))
                if isinstance(g, Prop):
                    mentioned.add(g.name)
                else:
                    stack.extend(g.children())
        object.__setattr__(self, "ap", frozenset(self.ap) | mentioned)

    @property
    def num_states(self) -> int:
        return len(self.names)

    @property
    def num_transitions(self) -> int:
        """Edges between states, each carrying one guard (parallel edges counted apart)."""
        return len(self.edges)

    @cached_property
    def out_edges(self) -> tuple[tuple[tuple[Formula, int], ...], ...]:
        """``out_edges[s]`` = the ``(guard, dst)`` pairs leaving ``s``, in edge order."""
        out: list[list[tuple[Formula, int]]] = [[] for _ in self.names]
        for src, guard, dst in self.edges:
            if guard != FALSE:
                out[src].append((guard, dst))
        return tuple(tuple(o) for o in out)

    def successors(self, state: int, letter: frozenset[str]) -> frozenset[int]:
        """Return the states reached from ``state`` reading ``letter`` (the set of true propositions)."""
        key = (state, letter)
        hit = self._cache.get(key)
        if hit is None:
            hit = frozenset(d for g, d in self.out_edges[state] if evaluate(g, letter))
            self._cache[key] = hit
        return hit

    def accepts_lasso(self, prefix: list[frozenset[str]], cycle: list[frozenset[str]]) -> bool:
        """Tell whether the automaton accepts the word ``prefix · cycle^ω`` (``lasso.accepts_lasso``).

        The verifiers' and the online monitor's question; the planners never call it.
        """
        return lasso_accepted(sorted(self.initial), self.successors, self.accepting, prefix, cycle)
