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
from typing import Any, Iterable, Sequence

from ..ddimport import load as _load_dd

try:
    _dd = _load_dd("cudd")
except ImportError:  # pragma: no cover - depends on how dd was built
    _dd = _load_dd("autoref")

from ..ltl.syntax import (
    And, Const, Formula, Not, Or, Prop, Xor, Implies, Equiv, TRUE, FALSE,
)
from .bddvars import aux, prop_index, prop_of_var
from .buchi import Buchi
from .components import sccs
from .limits import Work
from .simulation import SimulationMemo, TooCostly, simulation_classes

__all__ = [
    "Graph", "new_manager", "from_buchi", "to_buchi", "trim", "merge_parallel", "sccs", "scc_info",
    "can_reach",
    "simulation_reduce", "reduce", "clear_transient_marks", "clear_rejecting_marks",
    "set_transient_acceptance",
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


def new_manager(ap: Sequence[str]) -> Any:
    """Return a BDD manager with one variable per proposition, in the order given.

    The variables are ``bddvars.prop_var(i)``, never the propositions' own names.
    """
    # Our BDDs are tiny: a small initial cache makes CUDD start in microseconds, not 30 ms.
    try:
        bdd = _dd.BDD(memory_estimate=2**26, initial_cache_size=2**10)
    except TypeError:  # dd.autoref takes no such arguments
        bdd = _dd.BDD()
    # A fixed variable order keeps guards and numbering the same from run to run.
    bdd.configure(reordering=False)
    if ap:
        bdd.declare(*prop_index(ap).values())
    return bdd


# ---------------------------------------------------------------- guards <-> BDDs

def guard_bdd(bdd: Any, f: Formula, ap: Sequence[str]) -> Bdd:
    """Return the BDD of the propositional formula ``f`` over the propositions ``ap``.

    Iterative (children before parents on an explicit stack), so a guard nested deeper than
    Python's recursion limit still converts.
    """
    var = prop_index(ap)
    done: dict[int, Bdd] = {}  # id(node) -> BDD, for the nodes of this walk (all kept alive by f)
    stack = [(f, False)]
    while stack:
        g, expanded = stack.pop()
        if id(g) in done:
            continue
        if isinstance(g, Const):
            done[id(g)] = bdd.true if g.value else bdd.false
            continue
        if isinstance(g, Prop):
            done[id(g)] = bdd.var(var[g.name])
            continue
        kids = g.children()
        if not expanded:
            stack.append((g, True))
            stack.extend((k, False) for k in kids if id(k) not in done)
            continue
        vals = [done[id(k)] for k in kids]
        if isinstance(g, Not):
            u = ~vals[0]
        elif isinstance(g, And):
            u = bdd.true
            for v in vals:
                u &= v
        elif isinstance(g, Or):
            u = bdd.false
            for v in vals:
                u |= v
        elif isinstance(g, Xor):
            u = vals[0] ^ vals[1]
        elif isinstance(g, Implies):
            u = ~vals[0] | vals[1]
        elif isinstance(g, Equiv):
            u = ~(vals[0] ^ vals[1])
        else:
            raise ValueError(f"not a propositional formula: {type(g).__name__}")
        done[id(g)] = u
    return done[id(f)]


Cube = tuple[tuple[str, bool], ...]  # (BDD variable, sign) pairs


def _cofactors(bdd: Any, u: Bdd, x: str) -> tuple[Bdd, Bdd]:
    """Return ``(u[x := false], u[x := true])`` for a variable ``x`` at or above ``u``'s top.

    Read off the node's children (a complemented node complements both), not by ``let``,
    which walks the whole BDD: a guard over n variables would cost n^2.
    """
    if u.var != x:
        return u, u  # x is above u's top variable: u does not depend on it
    lo, hi = u.low, u.high
    return (~lo, ~hi) if u.negated else (lo, hi)


def isop(bdd: Any, lower: Bdd, upper: Bdd, memo: dict[Any, Any]) -> tuple[list[Cube], Bdd]:
    """Return an irredundant cover (cubes of (variable, sign)) of some f, lower ≤ f ≤ upper.

    Minato–Morreale's recursion, run on an explicit stack: it goes one level per variable,
    and a guard may have more variables than Python has stack frames. Cubes are built as
    linked pairs ((variable, sign), rest) and flattened once at the end, so a cube of n
    literals costs n, not n^2.
    """
    cover, f = _isop_linked(bdd, lower, upper, memo)
    cubes: list[Cube] = []
    for c in cover:
        lits: list[tuple[str, bool]] = []
        while c is not None:
            lit, c = c
            lits.append(lit)
        cubes.append(tuple(lits))
    return cubes, f


def _isop_linked(bdd: Any, lower: Bdd, upper: Bdd, memo: dict[Any, Any]) -> tuple[list[Any], Bdd]:
    results: list[tuple[list, Bdd]] = []
    stack: list[tuple] = [("call", lower, upper)]
    while stack:
        item = stack.pop()
        if item[0] == "call":
            _, lo, up = item
            if lo == bdd.false:
                results.append(([], bdd.false))
                continue
            if up == bdd.true:
                results.append(([None], bdd.true))
                continue
            hit = memo.get(("isop", lo, up))
            if hit is not None:
                results.append(hit)
                continue
            tops = [u.var for u in (lo, up) if u.var is not None]
            x = min(tops, key=bdd.level_of_var)
            l0, l1 = _cofactors(bdd, lo, x)
            u0, u1 = _cofactors(bdd, up, x)
            frame = (lo, up, x, l0, l1, u0, u1)
            stack.append(("halves", frame))
            stack.append(("call", l1 & ~u0, u1))
            stack.append(("call", l0 & ~u1, u0))  # runs first
        elif item[0] == "halves":
            frame = item[1]
            _, _, _, l0, l1, u0, u1 = frame
            c1, f1 = results.pop()
            c0, f0 = results.pop()
            stack.append(("join", frame, c0, f0, c1, f1))
            stack.append(("call", (l0 & ~f0) | (l1 & ~f1), u0 & u1))
        else:
            _, (lo, up, x, *_), c0, f0, c1, f1 = item
            cs, fs = results.pop()
            v = bdd.var(x)
            neg_lit, pos_lit = (x, False), (x, True)
            cover = [(neg_lit, c) for c in c0] + [(pos_lit, c) for c in c1] + cs
            result = (cover, (~v & f0) | (v & f1) | fs)
            memo[("isop", lo, up)] = result
            results.append(result)
    return results.pop()


def bdd_guard(bdd: Any, u: Bdd, ap: Sequence[str], memo: dict[Any, Any] | None = None) -> Formula:
    """Return ``u``, a BDD over the propositions ``ap``, as a small sum of products.

    ``memo`` (one per automaton) is shared by the covers and caches whole guards and
    literals: an automaton with thousands of edges has few distinct labels.
    """
    memo = {} if memo is None else memo
    key = ("guard", u)
    hit = memo.get(key)
    if hit is not None:
        return hit
    cover, _ = isop(bdd, u, u, memo)
    terms: list[Formula] = []
    for cube in cover:
        lits = sorted((prop_of_var(ap, v), s) for v, s in cube)
        factors = []
        for p, s in lits:
            lit = memo.get(("lit", p, s))
            if lit is None:
                lit = memo[("lit", p, s)] = Prop(p) if s else Not(Prop(p))
            factors.append(lit)
        # A cube names each variable once, and an irredundant cover has no repeated cube:
        # nothing for conj and disj to fold.
        terms.append(And(tuple(factors)) if len(factors) > 1 else factors[0] if factors else TRUE)
    guard = (Or(tuple(terms)) if len(terms) > 1 else terms[0]) if terms else FALSE
    memo[key] = guard
    return guard


# ---------------------------------------------------------------- conversions

def from_buchi(b: Buchi, bdd: Any = None) -> Graph:
    """Return the working form of ``b`` (state-based acceptance)."""
    ap = tuple(sorted(b.ap))
    bdd = bdd or new_manager(ap)
    edges = tuple((s, guard_bdd(bdd, g, ap), 0, d) for s, g, d in b.edges)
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
            edges.append((order[s], bdd_guard(g.bdd, label, g.ap, memo), order[d]))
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


def can_reach(succ: Sequence[Sequence[int]], targets: Iterable[int]) -> set[int]:
    """Return the states (of the graph ``succ``) from which some state of ``targets`` is reachable."""
    pred: list[list[int]] = [[] for _ in succ]
    for s, ds in enumerate(succ):
        for d in ds:
            pred[d].append(s)
    alive = set(targets)
    stack = list(alive)
    while stack:
        for p in pred[stack.pop()]:
            if p not in alive:
                alive.add(p)
                stack.append(p)
    return alive


def trim(g: Graph) -> Graph:
    """Drop the states that no initial state reaches or that reach no accepting cycle."""
    comp, good = scc_info(g)
    succ: list[list[int]] = [[] for _ in range(g.num_states)]
    for s, _, _, d in g.edges:
        succ[s].append(d)
    alive = can_reach(succ, (s for s in range(g.num_states) if good[comp[s]]))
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

def _acceptance_sig(g: Graph, var: str) -> list[Bdd]:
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


def direct_reduce(
    g: Graph, work: Work | None = None, given_up: set[str] | None = None, memo: SimulationMemo | None = None,
) -> Graph:
    """Quotient by direct-simulation equivalence, then prune edges and initial states it dominates.

    An edge loses the letters that an edge to a state simulating its target reads with at
    least its marks. Only edges whose label meets a rival's are compared pairwise (a state
    of GF p1 & … & GF pn has 2^n disjoint edges); each comparison is a step of ``work``.
    When the simulation is too costly (``simulation.TooCostly``) ``g`` is returned as it is
    and "direct" is added to ``given_up``; a "direct" already there skips the attempt.
    ``memo`` is passed to ``simulation.simulation_classes``.
    """
    if given_up is not None and "direct" in given_up:
        return g
    bdd = g.bdd
    sig = _acceptance_sig(g, aux("acc"))
    try:
        cls, above = simulation_classes(bdd, g.num_states, g.edges, g.num_marks, sig, work, memo)
    except TooCostly:
        if given_up is not None:
            given_up.add("direct")
        return g  # optional: the automaton stays as it is
    q = quotient(g, cls)
    # Classes are now states; above[c] lists the states simulating c.
    out: list[list[tuple[Bdd, int, int]]] = [[] for _ in range(q.num_states)]
    for s, lb, m, d in q.edges:
        out[s].append((lb, m, d))
    edges = []
    for s in range(q.num_states):
        by_dest: dict[int, list[tuple[Bdd, int]]] = {}
        once: dict[int, Bdd] = {}  # letters some edge to d reads
        twice: dict[int, Bdd] = {}  # letters two edges to d read
        for lb, m, d in out[s]:
            by_dest.setdefault(d, []).append((lb, m))
            if d in once:
                twice[d] |= once[d] & lb
                once[d] |= lb
            else:
                once[d], twice[d] = lb, bdd.false
        rivals: dict[int, Bdd] = {}  # letters of the edges that may prune an edge to d
        steps = len(out[s])
        for lb, m, d in out[s]:
            if d not in rivals:
                r = twice[d]
                for d2 in above[d] & by_dest.keys():
                    if d2 != d:
                        r |= once[d2]
                        steps += 1
                rivals[d] = r
            if lb & rivals[d] != bdd.false:
                better = bdd.false
                for d2 in sorted(above[d] & by_dest.keys()):
                    for lb2, m2 in by_dest[d2]:
                        steps += 1
                        if (d2, m2) != (d, m) and m & ~m2 == 0:
                            better |= lb2
                lb = lb & ~better
            if lb != bdd.false:
                edges.append((s, lb, m, d))
        if work is not None:
            work.spend(steps)
    init = list(q.initial)
    init = [i for i in init if not any(j != i and j in above[i] for j in init)]
    return replace(q, edges=tuple(edges), initial=tuple(init))


def reverse_reduce(
    g: Graph, work: Work | None = None, given_up: set[str] | None = None, memo: SimulationMemo | None = None,
) -> Graph:
    """Quotient by reverse-simulation equivalence (same initial status, same acceptance).

    ``given_up`` and ``memo`` as for ``direct_reduce``, with "reverse". The simulation runs on
    letter sets where it can (``simulation_classes``'s ``by_letters``): reversed, a state's
    signature joins all its predecessors, the BDD form that grows the fastest.
    """
    if given_up is not None and "reverse" in given_up:
        return g
    bdd = g.bdd
    init_var = aux("init")  # never a proposition's variable (bddvars)
    if init_var not in bdd.vars:
        bdd.declare(init_var)
    init_flag = bdd.var(init_var)
    # The initial states get an edge from a virtual source, state n, on the letter init_var.
    n = g.num_states
    edges = [(d, lb & ~init_flag, m, s) for s, lb, m, d in g.edges]
    edges += [(i, init_flag, (1 << g.num_marks) - 1, n) for i in g.initial]
    sig = _acceptance_sig(g, aux("acc")) + [bdd.false]
    try:
        cls, _ = simulation_classes(bdd, n + 1, edges, g.num_marks, sig, work, memo, by_letters=True)
    except TooCostly:
        if given_up is not None:
            given_up.add("reverse")
        return g  # optional: the automaton stays as it is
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


def simulation_reduce(
    g: Graph, rounds: int = 4, reverse: bool = True, work: Work | None = None,
    given_up: set[str] | None = None, memo: SimulationMemo | None = None,
) -> Graph:
    """Alternate direct (and, if ``reverse``, reverse) simulation reductions and trimming until
    nothing changes. Each round simulates with the transient states (or edges) non-accepting;
    on a state-based ``g`` that has transient states it then runs once more with them
    accepting (the result keeps them non-accepting).

    A generalized ``g`` only gets the non-accepting view: with marks on transient edges, edges
    into a state would be pruned in favour of a state that reaches it by a transient edge,
    and those shortcuts are what the degeneralization needs to stay small
    (``!((G(p1 | GF p0) & G(p2 | GF !p0)) | G p1 | G p2)``: 8 states instead of 6).

    The simulations and edge pruning spend ``work`` (limits.Work), when given, and raise
    ResourceLimit when it runs out. A simulation whose signatures outgrow their node budget
    (``simulation.TooCostly``) is given up, and not tried again in later rounds (nor in later
    calls sharing the set ``given_up``: the translator's candidate degeneralizations are alike).
    Calls sharing a ``memo`` (``simulation.simulation_classes``) compute a simulation of the
    same automaton once.
    """
    given_up = set() if given_up is None else given_up
    g = trim(merge_parallel(g))
    for _ in range(rounds):
        before = (g.num_states, len(g.edges))
        h = set_transient_acceptance(g, False)
        g = _retrim(direct_reduce(h, work, given_up, memo), h)
        if reverse:
            g = _retrim(reverse_reduce(g, work, given_up, memo), g)
        if g.accepting is not None:
            lifted = set_transient_acceptance(g, True)
            if lifted is not g:  # there are transient states
                g = _retrim(direct_reduce(lifted, work, given_up, memo), lifted)
                if reverse:
                    g = _retrim(reverse_reduce(g, work, given_up, memo), g)
                g = set_transient_acceptance(g, False)
        if (g.num_states, len(g.edges)) == before:
            break
    return g


def _retrim(h: Graph, before: Graph) -> Graph:
    """Return ``trim(h)`` for ``h`` a reduction of the trimmed ``before``, skipping the trim
    when the reduction merged no state, removed no edge and kept the initial states: then
    ``h`` has the edges (between the same states) of ``before``, and is trimmed as it is."""
    if (h.num_states, len(h.edges), h.initial) == (before.num_states, len(before.edges), before.initial):
        return h
    return trim(h)


def reduce(b: Buchi) -> Buchi:
    """Return an automaton with the language of ``b`` and usually fewer states and edges."""
    return to_buchi(simulation_reduce(from_buchi(b)))



def clear_transient_marks(g: Graph) -> Graph:
    """Remove the marks of edges between components: no run takes them infinitely often."""
    if g.accepting is not None:
        return g
    return set_transient_acceptance(g, False)


def clear_rejecting_marks(g: Graph) -> Graph:
    """Remove the marks of edges inside components with no accepting cycle.

    No accepting run stays in such a component, so its marks decide nothing; cleared, they
    stop looking different from each other (p1 U (p2 U … U pn): n marks, each missing from one
    state's loop, become the one mark of the last state's loop, see ``drop_implied_marks``).
    """
    if g.accepting is not None:
        return g
    comp, good = scc_info(g)
    edges = tuple(
        (s, lb, m if good[comp[s]] or comp[s] != comp[d] else 0, d) for s, lb, m, d in g.edges
    )
    return merge_parallel(replace(g, edges=edges))
