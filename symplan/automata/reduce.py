"""Shrink Büchi automata without changing their language.

The reductions work on ``Graph``, an immutable working form whose edge labels are BDDs
(``dd.cudd`` when it imports, else ``dd.autoref``) and whose edges may carry generalized
acceptance marks, so the same code serves the translator's generalized automaton and the final
state-based one:

- ``trim``: drop states that are unreachable or cannot reach an accepting cycle;
- ``merge_parallel``: one label per (source, marks, target);
- ``clear_transient_marks``: no marks on edges between components (they cannot repeat);
- ``set_transient_acceptance``: the same freedom for states on no cycle, either way;
- ``simulation_reduce``: quotient by direct-simulation equivalence, prune edges into states
  simulated by a sibling ("little brothers"), drop initial states simulated by another, then
  quotient by reverse-simulation equivalence; repeated while it helps, and on state-based
  automata with the transient states non-accepting and then accepting. (Delayed simulation
  was tried and merged nothing more on our benchmarks, so it is not here.)

``reduce(buchi)`` applies them to a ``Buchi``; ``to_buchi`` writes guards back as small
sums of products (Minato–Morreale irredundant covers of the label BDDs).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any, Sequence

try:
    from dd import cudd as _dd
except ImportError:  # pragma: no cover - depends on how dd was built
    from dd import autoref as _dd

from ..ltl.syntax import (
    And, Const, Formula, Not, Or, Prop, Xor, Implies, Equiv, TRUE, FALSE, conj, disj, neg,
)
from .buchi import Buchi
from .simulation import simulation_classes

__all__ = [
    "Graph", "new_manager", "from_buchi", "to_buchi", "trim", "merge_parallel", "sccs", "scc_info",
    "simulation_reduce", "reduce", "clear_transient_marks", "set_transient_acceptance",
]

Bdd = Any


@dataclass(frozen=True)
class Graph:
    """An automaton with BDD labels: edges ``(src, label, marks, dst)``, states ``0..n-1``.

    With ``accepting`` None, acceptance is generalized Büchi on edges: a run accepts when it
    takes, for each of the ``num_marks`` marks, edges carrying it infinitely often (no marks:
    every infinite run accepts). Otherwise it is state-based Büchi on ``accepting`` and the
    marks are unused (``num_marks`` is 0).
    """

    bdd: Any
    ap: tuple[str, ...]
    num_states: int
    initial: tuple[int, ...]
    edges: tuple[tuple[int, Bdd, int, int], ...]
    num_marks: int = 0
    accepting: frozenset[int] | None = None


def new_manager(ap: Sequence[str]):
    """Return a BDD manager with one variable per proposition, in the order given."""
    # Our BDDs are tiny: a small initial cache makes CUDD start in microseconds, not 30 ms.
    try:
        bdd = _dd.BDD(memory_estimate=2**26, initial_cache_size=2**10)
    except TypeError:  # dd.autoref takes no such arguments
        bdd = _dd.BDD()
    # A fixed variable order keeps guards and numbering the same from run to run.
    bdd.configure(reordering=False)
    if ap:
        bdd.declare(*ap)
    return bdd


# ---------------------------------------------------------------- guards <-> BDDs

def guard_bdd(bdd, f: Formula) -> Bdd:
    """Return the BDD of the propositional formula ``f``."""
    if isinstance(f, Const):
        return bdd.true if f.value else bdd.false
    if isinstance(f, Prop):
        return bdd.var(f.name)
    if isinstance(f, Not):
        return ~guard_bdd(bdd, f.arg)
    if isinstance(f, And):
        u = bdd.true
        for a in f.args:
            u &= guard_bdd(bdd, a)
        return u
    if isinstance(f, Or):
        u = bdd.false
        for a in f.args:
            u |= guard_bdd(bdd, a)
        return u
    left, right = guard_bdd(bdd, f.left), guard_bdd(bdd, f.right)
    if isinstance(f, Xor):
        return left ^ right
    if isinstance(f, Implies):
        return ~left | right
    if isinstance(f, Equiv):
        return ~(left ^ right)
    raise ValueError(f"not a propositional formula: {type(f).__name__}")


def isop(bdd, lower: Bdd, upper: Bdd, memo: dict) -> tuple[list[tuple[tuple[str, bool], ...]], Bdd]:
    """Return an irredundant cover (cubes of (variable, sign)) of some f, lower ≤ f ≤ upper."""
    if lower == bdd.false:
        return [], bdd.false
    if upper == bdd.true:
        return [()], bdd.true
    key = (lower, upper)
    hit = memo.get(key)
    if hit is not None:
        return hit
    tops = [u.var for u in (lower, upper) if u.var is not None]
    x = min(tops, key=bdd.level_of_var)
    l0, l1 = bdd.let({x: False}, lower), bdd.let({x: True}, lower)
    u0, u1 = bdd.let({x: False}, upper), bdd.let({x: True}, upper)
    c0, f0 = isop(bdd, l0 & ~u1, u0, memo)
    c1, f1 = isop(bdd, l1 & ~u0, u1, memo)
    cs, fs = isop(bdd, (l0 & ~f0) | (l1 & ~f1), u0 & u1, memo)
    v = bdd.var(x)
    cover = [((x, False), *c) for c in c0] + [((x, True), *c) for c in c1] + cs
    result = (cover, (~v & f0) | (v & f1) | fs)
    memo[key] = result
    return result


def bdd_guard(bdd, u: Bdd, memo: dict | None = None) -> Formula:
    """Return ``u`` as a small sum of products."""
    cover, _ = isop(bdd, u, u, {} if memo is None else memo)
    terms = []
    for cube in cover:
        lits = sorted(cube)
        terms.append(conj(*(Prop(v) if s else neg(Prop(v)) for v, s in lits)) if lits else TRUE)
    return disj(*terms) if terms else FALSE


# ---------------------------------------------------------------- conversions

def from_buchi(b: Buchi, bdd=None) -> Graph:
    """Return the working form of ``b`` (state-based acceptance)."""
    ap = tuple(sorted(b.ap))
    bdd = bdd or new_manager(ap)
    edges = tuple((s, guard_bdd(bdd, g), 0, d) for s, g, d in b.edges)
    return merge_parallel(Graph(bdd, ap, b.num_states, tuple(sorted(b.initial)), edges, 0, b.accepting))


def to_buchi(g: Graph) -> Buchi:
    """Return ``g`` (state-based) as a Buchi: states renumbered q0, q1, … breadth first."""
    if g.accepting is None:
        raise ValueError("to_buchi needs state-based acceptance; degeneralize first")
    out: list[list[tuple[int, Bdd]]] = [[] for _ in range(g.num_states)]
    for s, label, _, d in g.edges:
        out[s].append((d, label))
    order: dict[int, int] = {}
    queue = list(g.initial)
    for s in queue:
        order.setdefault(s, len(order))
    k = 0
    while k < len(queue):
        for d, _ in sorted(out[queue[k]], key=lambda e: e[0]):
            if d not in order:
                order[d] = len(order)
                queue.append(d)
        k += 1
    memo: dict = {}
    edges = []
    for s in queue:
        for d, label in sorted(out[s], key=lambda e: order[e[0]]):
            edges.append((order[s], bdd_guard(g.bdd, label, memo), order[d]))
    return Buchi(
        names=tuple(f"q{i}" for i in range(len(order))),
        initial=frozenset(order[s] for s in g.initial),
        accepting=frozenset(order[s] for s in g.accepting if s in order),
        edges=tuple(edges),
        ap=frozenset(g.ap),
    )


# ---------------------------------------------------------------- structural reductions

def merge_parallel(g: Graph) -> Graph:
    """Join edges with the same source, marks and target into one; drop false labels."""
    joined: dict[tuple[int, int, int], Bdd] = {}
    for s, label, m, d in g.edges:
        key = (s, m, d)
        joined[key] = joined[key] | label if key in joined else label
    edges = tuple(
        (s, label, m, d) for (s, m, d), label in sorted(joined.items(), key=lambda kv: kv[0])
        if label != g.bdd.false
    )
    return replace(g, edges=edges)


def sccs(n: int, succ: list[list[int]]) -> list[int]:
    """Return the SCC index of each state (Tarjan, iterative)."""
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


def scc_info(g: Graph) -> tuple[list[int], list[bool]]:
    """Return each state's SCC and, per SCC, whether it holds an accepting cycle."""
    succ: list[list[int]] = [[] for _ in range(g.num_states)]
    for s, _, _, d in g.edges:
        succ[s].append(d)
    comp = sccs(g.num_states, succ)
    ncomp = max(comp, default=-1) + 1
    cyclic = [False] * ncomp
    marks = [0] * ncomp
    for s, _, m, d in g.edges:
        if comp[s] == comp[d]:
            cyclic[comp[s]] = True
            marks[comp[s]] |= m
    full = (1 << g.num_marks) - 1
    if g.accepting is None:
        good = [cyclic[c] and marks[c] == full for c in range(ncomp)]
    else:
        has_acc = [False] * ncomp
        for s in g.accepting:
            has_acc[comp[s]] = True
        good = [cyclic[c] and has_acc[c] for c in range(ncomp)]
    return comp, good


def restrict(g: Graph, keep: Sequence[int]) -> Graph:
    """Return ``g`` on the states ``keep`` (in that order, renumbered from 0)."""
    new = {s: i for i, s in enumerate(keep)}
    edges = tuple((new[s], lb, m, new[d]) for s, lb, m, d in g.edges if s in new and d in new)
    acc = None if g.accepting is None else frozenset(new[s] for s in g.accepting if s in new)
    return replace(
        g, num_states=len(keep), initial=tuple(new[s] for s in g.initial if s in new),
        edges=edges, accepting=acc,
    )


def trim(g: Graph) -> Graph:
    """Drop the states that no initial state reaches or that reach no accepting cycle."""
    comp, good = scc_info(g)
    pred: list[list[int]] = [[] for _ in range(g.num_states)]
    succ: list[list[int]] = [[] for _ in range(g.num_states)]
    for s, _, _, d in g.edges:
        pred[d].append(s)
        succ[s].append(d)
    alive = {s for s in range(g.num_states) if good[comp[s]]}
    stack = list(alive)
    while stack:
        for p in pred[stack.pop()]:
            if p not in alive:
                alive.add(p)
                stack.append(p)
    reach = [s for s in dict.fromkeys(g.initial) if s in alive]
    seen = set(reach)
    k = 0
    while k < len(reach):
        for d in succ[reach[k]]:
            if d in alive and d not in seen:
                seen.add(d)
                reach.append(d)
        k += 1
    return restrict(g, sorted(seen))


# ---------------------------------------------------------------- simulation

def _acceptance_sig(g: Graph, var: str):
    bdd = g.bdd
    if g.accepting is None:
        return [bdd.true] * g.num_states
    if var not in bdd.vars:
        bdd.declare(var)
    flag = bdd.var(var)
    return [bdd.true if s in g.accepting else ~flag for s in range(g.num_states)]


def quotient(g: Graph, cls: Sequence[int]) -> Graph:
    """Merge the states of each class (classes numbered 0..k-1)."""
    k = max(cls, default=-1) + 1
    edges = tuple((cls[s], lb, m, cls[d]) for s, lb, m, d in g.edges)
    acc = None if g.accepting is None else frozenset(cls[s] for s in g.accepting)
    return merge_parallel(replace(
        g, num_states=k, initial=tuple(dict.fromkeys(cls[s] for s in g.initial)),
        edges=edges, accepting=acc,
    ))


def direct_reduce(g: Graph) -> Graph:
    """Quotient by direct-simulation equivalence, then prune edges and initial states it dominates."""
    bdd = g.bdd
    cls, above = simulation_classes(bdd, g.num_states, g.edges, g.num_marks, _acceptance_sig(g, "_acc"))
    q = quotient(g, cls)
    # Classes are now states; above[c] lists the states simulating c.
    out: list[list[tuple[Bdd, int, int]]] = [[] for _ in range(q.num_states)]
    for s, lb, m, d in q.edges:
        out[s].append((lb, m, d))
    edges = []
    for s in range(q.num_states):
        for lb, m, d in out[s]:
            better = bdd.false
            for lb2, m2, d2 in out[s]:
                if (d2, m2) != (d, m) and d2 in above[d] and m & ~m2 == 0:
                    better |= lb2
            lb = lb & ~better
            if lb != bdd.false:
                edges.append((s, lb, m, d))
    init = list(q.initial)
    init = [i for i in init if not any(j != i and j in above[i] for j in init)]
    return replace(q, edges=tuple(edges), initial=tuple(init))


def reverse_reduce(g: Graph) -> Graph:
    """Quotient by reverse-simulation equivalence (same initial status, same acceptance)."""
    bdd = g.bdd
    if "_init" not in bdd.vars:
        bdd.declare("_init")
    init_flag = bdd.var("_init")
    # The initial states get an edge from a virtual source, state n, on the letter _init.
    n = g.num_states
    edges = [(d, lb & ~init_flag, m, s) for s, lb, m, d in g.edges]
    edges += [(i, init_flag, (1 << g.num_marks) - 1, n) for i in g.initial]
    sig = _acceptance_sig(g, "_acc") + [bdd.false]
    cls, _ = simulation_classes(bdd, n + 1, edges, g.num_marks, sig)
    cls = cls[:n]
    renumber = {c: i for i, c in enumerate(dict.fromkeys(cls))}
    return quotient(g, [renumber[c] for c in cls])


def set_transient_acceptance(g: Graph, accepting: bool) -> Graph:
    """Make every state (state-based) or edge (generalized) on no cycle accepting, or not.

    A run passes such a state or edge at most once, so its acceptance never decides a run:
    both settings have the language of ``g``. Neither is better for simulation. Accepting
    transients simulate more states (``G !a | (!a U …)``: the transient initial state then
    subsumes the other initial one); non-accepting transients are simulated by more, so a copy
    that only the level counter made accepting merges with its twin (``G(a -> G(b -> F c))``).
    ``simulation_reduce`` therefore tries both on state-based automata.
    """
    comp, _ = scc_info(g)
    cyclic = {comp[s] for s, _, _, d in g.edges if comp[s] == comp[d]}
    if g.accepting is not None:
        transient = {s for s in range(g.num_states) if comp[s] not in cyclic}
        acc = (g.accepting - transient) | (transient if accepting else frozenset())
        return g if acc == g.accepting else replace(g, accepting=frozenset(acc))
    full = (1 << g.num_marks) - 1 if accepting else 0
    edges = tuple((s, lb, m if comp[s] == comp[d] else full, d) for s, lb, m, d in g.edges)
    return merge_parallel(replace(g, edges=edges))


def simulation_reduce(g: Graph, rounds: int = 4, reverse: bool = True) -> Graph:
    """Alternate direct (and, if ``reverse``, reverse) simulation reductions and trimming until
    nothing changes. Each round simulates with the transient states (or edges) non-accepting;
    on a state-based ``g`` that has transient states it then runs once more with them
    accepting (the result keeps them non-accepting).

    A generalized ``g`` only gets the non-accepting view: with marks on transient edges, edges
    into a state would be pruned in favour of a state that reaches it by a transient edge,
    and those shortcuts are what the degeneralization needs to stay small
    (``!((G(p1 | GF p0) & G(p2 | GF !p0)) | G p1 | G p2)``: 8 states instead of 6).
    """
    g = trim(merge_parallel(g))
    for _ in range(rounds):
        before = (g.num_states, len(g.edges))
        g = trim(direct_reduce(set_transient_acceptance(g, False)))
        if reverse:
            g = trim(reverse_reduce(g))
        if g.accepting is not None:
            lifted = set_transient_acceptance(g, True)
            if lifted is not g:  # there are transient states
                g = trim(direct_reduce(lifted))
                if reverse:
                    g = trim(reverse_reduce(g))
                g = set_transient_acceptance(g, False)
        if (g.num_states, len(g.edges)) == before:
            break
    return g


def reduce(b: Buchi) -> Buchi:
    """Return an automaton with the language of ``b`` and usually fewer states and edges."""
    return to_buchi(simulation_reduce(from_buchi(b)))



def clear_transient_marks(g: Graph) -> Graph:
    """Remove the marks of edges between components: no run takes them infinitely often."""
    if g.accepting is not None:
        return g
    return set_transient_acceptance(g, False)
