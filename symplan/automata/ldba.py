"""A limit-deterministic Büchi automaton (LDBA) from a nondeterministic one: what an MDP planner needs.

A policy on an MDP cannot guess the future, so planning against a nondeterministic Büchi automaton
(NBA) over-promises: the product would let the policy pick the automaton's run knowing how the dice
fall. A *limit-deterministic* automaton is deterministic after its accepting states are reachable;
its only guess — when to jump into the deterministic part, and where — can be made from the past.

**Construction** (subset + breakpoint). Let A = (Q, Q0, δ, F) be the NBA (state-based acceptance,
the letter read is the source state's label, as everywhere in symplan).

- *Initial part*: the subset construction. State S ⊆ Q (S ≠ ∅) reads a and goes to δ(S, a).
- *Jumps*: reading a from S the automaton may also go to ({q}, ∅) for any q ∈ δ(S, a) that lies in a
  nontrivial strongly connected component K of A containing an accepting state.
- *Accepting part*: pairs (P, R), R ⊆ P ⊆ K. P is every state of K reachable from the jump; R those
  reached along a path that passed F since the last *breakpoint*. On a: base = ∅ if R = P (a
  breakpoint was just taken) else R; P' = δ(P, a) ∩ K, R' = δ(base ∪ (P ∩ F), a) ∩ K. (P', R') is a
  state if P' ≠ ∅. The accepting states are the breakpoints, R = P. This part is deterministic and
  closed: once in it, there is exactly one successor per letter, or none.

**Why the languages agree.** Soundness: if breakpoints recur, every state of P at a breakpoint is
reached, through F, from a state of P at the previous one; by König's lemma some infinite run of
A inside K passes F infinitely often, and the initial part leading to the jump is a run prefix of
A. Completeness (it suffices for ultimately periodic words u·v^ω, which determine an ω-regular
language): take an accepting run ρ of A that is periodic with the word from some time on, with
period p, and jump to ρ(i) at a time i of that periodic part (ρ(i) ∈ K, the component ρ ends in).
Write D(t) for the states at time t reached from ρ(i). By periodicity D(t) ⊇ D(t − p), so D
stabilises, after which D(t) is also the set reached from ρ(i + k·p) for every k with t − (i + k·p)
large enough: every state of P at time t is reached from a recent position of ρ, and since ρ
passes F once a period, from a recent F-position. So R catches up with P, over and over.

Letters are handled as the sets of true propositions actually met (``letters``), projected onto
the automaton's propositions; the construction explores only the reachable states, under
``max_states`` (``ResourceLimit``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

from ..errors import ResourceLimit
from .buchi import Buchi
from .lasso import accepts_lasso as lasso_accepted

__all__ = ["LDBA", "SubsetState", "BreakpointState", "to_ldba"]

SubsetState = tuple[str, frozenset[int]]  # ("S", S)
BreakpointState = tuple[str, frozenset[int], frozenset[int]]  # ("B", P, R)
State = SubsetState | BreakpointState


@dataclass(frozen=True)
class LDBA:
    """The limit-deterministic automaton: ``states[i]``, ``initial`` index, ``accepting`` indices, and
    ``delta[(i, letter)]`` = the successor indices (letters projected onto ``ap``)."""

    states: tuple[State, ...]
    initial: int
    accepting: frozenset[int]
    delta: dict[tuple[int, frozenset[str]], tuple[int, ...]]
    ap: frozenset[str]

    @property
    def num_states(self) -> int:
        return len(self.states)

    def is_initial_part(self, i: int) -> bool:
        """Tell whether state ``i`` is a subset state (the part before the jump)."""
        return self.states[i][0] == "S"

    def successors(self, i: int, letter: frozenset[str]) -> tuple[int, ...]:
        """Return the states reached from ``i`` reading ``letter`` (a set of true propositions)."""
        return self.delta.get((i, letter & self.ap), ())

    def name(self, i: int) -> str:
        """A readable name: ``{q0,q1}`` for a subset, ``({q1}|{})`` for a breakpoint pair."""
        st = self.states[i]

        def show(s: frozenset[int]) -> str:
            return "{" + ",".join(map(str, sorted(s))) + "}"

        return show(st[1]) if st[0] == "S" else f"({show(st[1])}|{show(st[2])})"  # type: ignore[misc]

    def accepts_lasso(self, prefix: list[frozenset[str]], cycle: list[frozenset[str]]) -> bool:
        """Tell whether the word ``prefix · cycle^ω`` is accepted (``lasso.accepts_lasso``; planners never call it)."""
        return lasso_accepted([self.initial], self.successors, self.accepting, prefix, cycle)


def _accepting_components(nba: Buchi) -> dict[int, frozenset[int]]:
    """Return, for every state in a nontrivial SCC with an accepting state, that SCC."""
    succ: list[set[int]] = [set() for _ in range(nba.num_states)]
    for src, _guard, dst in nba.edges:
        succ[src].add(dst)
    # Tarjan's algorithm, iterative (automata can be deep enough to exhaust Python's recursion).
    index: dict[int, int] = {}
    low: dict[int, int] = {}
    on: set[int] = set()
    stack: list[int] = []
    out: dict[int, frozenset[int]] = {}
    counter = 0
    for root in range(nba.num_states):
        if root in index:
            continue
        work = [(root, iter(sorted(succ[root])))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on.add(root)
        while work:
            v, it = work[-1]
            w = next(it, None)
            if w is not None:
                if w not in index:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(succ[w]))))
                elif w in on:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = set()
                while True:
                    w = stack.pop()
                    on.discard(w)
                    comp.add(w)
                    if w == v:
                        break
                nontrivial = len(comp) > 1 or v in succ[v]
                if nontrivial and comp & nba.accepting:
                    frozen = frozenset(comp)
                    for w in comp:
                        out[w] = frozen
    return out


def to_ldba(nba: Buchi, letters: Iterable[frozenset[str]], *, max_states: int = 100_000) -> LDBA:
    """Return the LDBA of ``nba`` (module docs) over ``letters``, its reachable states only."""
    ap = nba.ap
    alphabet = sorted({frozenset(a) & ap for a in letters}, key=sorted)
    comps = _accepting_components(nba)
    accepting_nba = nba.accepting

    def step(states: frozenset[int], letter: frozenset[str]) -> frozenset[int]:
        out: set[int] = set()
        for q in states:
            out |= nba.successors(q, letter)
        return frozenset(out)

    states: list[State] = []
    ids: dict[State, int] = {}

    def intern(st: State) -> int:
        k = ids.get(st)
        if k is None:
            if len(states) >= max_states:
                raise ResourceLimit(f"the limit-deterministic automaton exceeds {max_states} states")
            k = ids[st] = len(states)
            states.append(st)
        return k

    start = intern(("S", frozenset(nba.initial)))
    delta: dict[tuple[int, frozenset[str]], tuple[int, ...]] = {}
    k = 0
    while k < len(states):
        st = states[k]
        for a in alphabet:
            succ: list[int] = []
            if st[0] == "S":
                t = step(st[1], a)
                if t:
                    succ.append(intern(("S", t)))
                for q in sorted(t):
                    if q in comps:
                        succ.append(intern(("B", frozenset({q}), frozenset())))
            else:
                _tag, p, r = st  # type: ignore[misc]
                comp = comps[next(iter(p))]
                base = frozenset() if r == p else r
                p2 = step(p, a) & comp
                if p2:
                    r2 = step(base | (p & accepting_nba), a) & comp
                    succ.append(intern(("B", p2, r2)))
            if succ:
                delta[k, a] = tuple(succ)
        k += 1
    accepting = frozenset(i for i, st in enumerate(states) if st[0] == "B" and st[1] == st[2])  # type: ignore[misc]
    return LDBA(tuple(states), start, accepting, delta, ap)
