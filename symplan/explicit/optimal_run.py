"""Plan an optimal run (paper, Alg. 2) for the three costs of Remark 4.12, and assemble its lasso.

Terms. In the reachable product P (``product``) a run is a walk from an initial state. Its
π-positions are its visits to S = S_π. Cut the run at its π-positions: the part before the first
one is the *lead* (free: the time before the first π-position is not a gap), and every later piece
is a *segment* ``s → … → t`` between consecutive π-positions, interior outside S. Every gap of
the run is exactly one segment's weight, and each segment weighs at least ``d0(s, t)`` (at least
``d1(s, t)`` if it meets F) — ``shortest_paths`` defines both. H_b is the S-graph of segments with
``d0 ≤ b``; a *good cycle* of H_b is a cycle of H_b containing an edge (a, c) with ``d1(a, c) ≤ b``.

**suffix** (C, eq. 2; Alg. 1 + 2). C of a lasso is the largest segment of its cycle. A cycle with
C ≤ τ through F gives a good cycle of H_τ (replace every segment by a minimum one, the one
meeting F by a minimum F-segment); conversely a good cycle of H_τ expands to a product cycle
through F with C ≤ τ. So C* = min{τ : H_τ has a good cycle reachable from the initial states}
(all of the reachable product is reachable). The prefix is then a shortest path (sum of weights)
from the initial states to the nearest state of the cycle, as in Alg. 2 step 4.

**run** (C′, eq. 5; Remark 4.12 (i)). Let Start = the S-states a run can *first* meet (reached from
an initial state by a path whose interior avoids S; an initial state in S is its own first
π-position). C′(r) = the largest segment of r after its lead; with a lasso this includes the
segment straddling the prefix→cycle junction, because segments are cut at π-positions, not at
the junction. Claim: min C′ = b* = min{b : some good cycle of H_b is reachable in H_b from Start}.
(≥) Take any accepting run with C′ = b. Its S-visits s0 s1 s2 … start in Start, consecutive ones
are joined by segments of weight ≤ b, so (s_i, s_{i+1}) ∈ H_b; infinitely many segments meet F
(F recurs, and every F-visit lies in some segment, or on an S-state, i.e. on a segment's end),
so some pair (a, c) with d1(a, c) ≤ b recurs, and after one occurrence c reaches a again in
H_b: a good cycle of H_b reachable from s0. (≤) The lead to s0 (any path avoiding S inside),
minimum segments along the H_b-path to the cycle, and the expanded good cycle make a lasso
whose every gap is ≤ b. This makes the paper's sketch (bottleneck paths Cp(v0, s) from the
initial states) exact: the bottleneck is over *segments*, the first piece up to Start is free,
and the cycle may be entered at any of its states.

**lex** (Remark 4.12 (ii)): minimize C′ among the runs with C = C*. A run has C = C* iff from some
point on all its segments are ≤ C* (weights are integer multiples of one unit, so lim sup ≤ C*
means eventually ≤ C*) and it meets F infinitely often, i.e. it ends in a good cycle of H_C*
(the argument above with b = C* on the tail). Let Good = the S-states on a good cycle of
H_C* (the SCCs of H_C* that contain a d1 ≤ C* edge). Then min C′ = min{b ≥ C* : Good is reachable
in H_b from Start}: the lead-in's segments are ≤ b, the cycle's are ≤ C* ≤ b, and the same two
inclusions as for **run** prove it. Both searches are monotone in b, so ``bottleneck`` binary
searches b over the segment costs.

Pruning. A segment search with ``limit = L`` yields every segment of cost ≤ L exactly (longer
ones may be missing). If the optimum found on those segments is ≤ L it is the true optimum (the
true optimal plan uses only segments ≤ its value, all present); otherwise L grows (×1.25 for the
resumable layered search, ×1.5 for its batches, which start over, ×4 for per-source Dijkstra,
never beyond a value already found, which bounds the optimum) until it covers every simple path.
L starts at twice the largest weight. On road grids the optimum is local, so this avoids exploring
the product from every S-state.

Two decision procedures answer the same three questions. The *pair table* (``procedure="pairs"``)
computes the segments between S-states, as above, and searches their costs (``bottleneck``). The
*fixpoint* procedure (``procedure="fixpoint"``, ``fixpoint``) never tabulates segments: per candidate
threshold it computes the S-states of good cycles of H_τ as a greatest fixpoint whose every step
is one backward search from a whole set of S-states, and bisects τ over the integers; segments are
searched for only from the states of the one cycle it returns. The table costs about n_S searches
(one per source), the fixpoint a few searches of the whole product per probe, so which is faster
depends on n_S against the product's size (``prefer_fixpoint``).

Assembly: expand each S-edge into a concrete minimum segment by predecessors (the F-segment
in layer 1), concatenate into the product cycle, add the prefix, and project to T. C and C′ are
then recomputed from the system's exact weights on the returned run.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from fractions import Fraction
from typing import Any, cast

import numpy as np
import scipy.sparse as sp

from ..automata.buchi import Buchi
from ..errors import Infeasible
from ..ltl.syntax import Formula, evaluate
from ..result import MAX_GAP_MODES, Lasso
from ..systems.ts import WeightedTS
from .exact import dijkstra as exact_dijkstra
from .exact import exact_sum, preference_floats, widen
from . import fixpoint_run
from .bottleneck import SCycle, min_bottleneck_cycle, min_lex_bottleneck, min_run_bottleneck
from .product import Product, build_product
from .shortest_paths import LayeredSearch, SegmentGraph, TooLarge, batched_segments, path_to, shortest_path_tree

__all__ = ["solve", "run_costs"]

# (source, node) pairs the all-sources layered search may hold (320 MB of keys, about twice that
# at a merge) before it goes batch by batch; the one search resumes as the limit grows, batches
# start over, so one search is faster while it fits (dense lots, 256²: 3 s CPU against 28 s
# with a 2M budget)
_MAX_PAIRS = 40_000_000
_OPTIONS = {"initial_limit", "chunk_bytes", "dense_entries", "max_pairs", "procedure"}
PROCEDURES = ("auto", "pairs", "fixpoint")


def run_costs(system: WeightedTS, pi: Formula, prefix: Sequence[int],
              suffix: Sequence[int]) -> tuple[Fraction, Fraction]:
    """Return (C, C′) of the run ``prefix · suffix^ω`` by the definitions (eq. 2 and eq. 5).

    Three copies of the suffix contain every distinct gap: the prefix's, the one across the
    junction, the cycle's own and the one across the wrap-around. Computed on the system's exact
    integer weights, scaled back at the end. Raises ``ValueError`` when the run is not a path
    or π never holds on the suffix.
    """
    nq = system.num_states
    src, dst, w = system.arrays
    _, scale = system.integer_weights
    seq = np.asarray(list(prefix) + list(suffix) * 3, dtype=np.int64)
    keys = src * nq + dst  # sorted: edges are sorted by (src, dst)
    steps = seq[:-1] * nq + seq[1:]
    at = np.minimum(np.searchsorted(keys, steps), max(len(keys) - 1, 0))
    if len(steps) and (not len(keys) or (keys[at] != steps).any()):
        bad = int(np.flatnonzero(keys[at] != steps)[0]) if len(keys) else 0
        raise ValueError(f"no edge {system.names[seq[bad]]!r} -> {system.names[seq[bad + 1]]!r}")
    step_w = w[at] if len(steps) else np.zeros(0, dtype=np.int64)
    step_w = widen(step_w, exact_sum(step_w))  # the times of a long run of big weights pass int64
    times = np.concatenate([np.zeros(1, dtype=step_w.dtype), np.cumsum(step_w)])
    label_pi = {lab: evaluate(pi, lab) for lab in {system.labels[q] for q in set(seq.tolist())}}
    hits = np.flatnonzero([label_pi[system.labels[q]] for q in seq.tolist()])
    gaps, starts = np.diff(times[hits]), hits[:-1]
    p, n = len(prefix), len(suffix)
    cycle = gaps[(starts >= p + n) & (starts < p + 2 * n)]
    if not len(cycle):
        raise ValueError("π never holds on the suffix")
    return int(cycle.max()) * scale, int(gaps[starts < p + 2 * n].max()) * scale


#: ``procedure="auto"``: the pair table below this many n_S × |segment graph| entries (``prefer_fixpoint``)
FIXPOINT_ENTRIES = 1 << 22
#: ... and above it, the fixpoint procedure when at most this share of the product is in S, or when
#: the product has at least ``FIXPOINT_STATES`` states
FIXPOINT_SHARE = 0.1
FIXPOINT_STATES = 1 << 17


def prefer_fixpoint(prod: Product) -> bool:
    """The rule ``procedure="auto"`` follows: the fixpoint procedure where a table of segments costs most.

    Below ``FIXPOINT_ENTRIES`` (n_S × (2|V| + 2n_S), the measure at which the pair table itself
    leaves per-source scipy Dijkstra for its all-sources search: the 26-state testbed, small
    grids) the table wins, 5–20× on the testbed. Above it the fixpoint procedure wins where S is
    sparse — few S-states per product state, long segments whose per-source searches overlap
    most: sparse lots 1.2–6×, teams (8 % of the product in S) about 3× — and loses up to 2× where
    S is dense on small products (dense lots at 64², uniform random graphs of 10⁴ states: 13–19 %
    in S). From ``FIXPOINT_STATES`` product states on it is taken anyway: there it was 1.2–2.1×
    faster (dense lots at 128²–256², uniform graphs of 10⁵ states, mission A) or 0.75–0.86× (mission
    D on the same), and it needs about a third of the table's memory per product state. Measured in
    benchmarks/README.md ("Explicit engine: the bottleneck without a table of segments").
    """
    n = prod.num_vertices
    ns = int(prod.pi.sum())
    if ns * (2 * n + 2 * ns) <= FIXPOINT_ENTRIES:
        return False
    return ns <= FIXPOINT_SHARE * n or n >= FIXPOINT_STATES


def _has_fair_cycle(prod: Product) -> bool:
    """Tell whether some cycle of the product passes both F and S (an SCC with both, not trivial)."""
    if prod.num_vertices == 0:
        return False
    comp, cyclic = prod.strong_components()
    k = len(cyclic)
    has_f = np.bincount(comp, weights=prod.accepting, minlength=k) > 0
    has_s = np.bincount(comp, weights=prod.pi, minlength=k) > 0
    return bool((cyclic & has_f & has_s).any())


def _first_pi(prod: Product, graph: SegmentGraph) -> tuple[np.ndarray, np.ndarray, Callable[[int], list[int]]]:
    """Return the S-indices a run can first meet, the time to get there, and a lead-path maker."""
    init = prod.initial
    if prod.pi[init].all():  # every initial state carries π (they share q0): no lead at all
        starts = graph.s_index[init]
        return starts, np.zeros(len(init)), lambda s: [int(init[int(np.flatnonzero(starts == s)[0])])]
    roots = 2 * init + prod.accepting[init].astype(np.int64)
    dist, pred = shortest_path_tree(graph.matrix, roots)
    both = np.minimum(dist[graph.sink0], dist[graph.sink1])
    starts = np.flatnonzero(np.isfinite(both))

    def lead(s: int) -> list[int]:
        node = graph.sink0[s] if dist[graph.sink0[s]] <= dist[graph.sink1[s]] else graph.sink1[s]
        return [graph.vertex_of(x) for x in path_to(pred, int(node))]

    return starts, both[starts], lead


class _Expander:
    """Expand S-edges into product segments, one Dijkstra per distinct source (cached).

    With the layered search at hand, each Dijkstra runs on the subgraph of the nodes it settled
    for that source (everything within the limit, so every minimum segment ≤ the limit), which
    avoids scipy's O(|V|) setup per source; without it, on the whole segment graph.
    """

    def __init__(self, graph: SegmentGraph, limit: int | float, layered: LayeredSearch | None = None):
        self.graph, self.limit, self.layered = graph, limit, layered
        self.trees: dict[int, Any] = {}

    def _tree(self, a: int) -> tuple[Any, ...]:
        g = self.graph
        source = int(g.source_node[a])
        if not g.float_exact:  # float64 could pick a segment that is not the minimum one
            lim = None if self.limit == np.inf else self.limit
            dist_x, pred_x, _ = exact_dijkstra(g.indptr, g.indices, g.weights, [source], lim)
            return dist_x, pred_x
        if self.layered is None:
            dist, pred = shortest_path_tree(g.matrix, [source], self.limit + 0.5)
            return None, dist, pred
        nodes = self.layered.nodes_of(a)
        sub = g.submatrix(nodes)
        dist, pred = shortest_path_tree(sub, [int(np.searchsorted(nodes, source))], self.limit + 0.5)
        return nodes, dist, pred

    def segment(self, a: int, b: int, through_f: bool) -> list[int]:
        g = self.graph
        if a not in self.trees:
            self.trees[a] = self._tree(a)
        t0, t1 = int(g.sink0[b]), int(g.sink1[b])
        if len(self.trees[a]) == 2:  # the exact search's dicts
            dist_x, pred_x = self.trees[a]
            e0, e1 = dist_x.get(t0), dist_x.get(t1)
            node = t1 if through_f or (e1 is not None and (e0 is None or e1 < e0)) else t0
            chain = [node]
            while chain[-1] in pred_x:
                chain.append(pred_x[chain[-1]])
            chain.reverse()
            return [g.vertex_of(x) for x in chain]
        nodes, dist, pred = self.trees[a]
        if nodes is not None:  # to local indices; a sink not settled is not reachable within the limit
            i0, i1 = np.searchsorted(nodes, [t0, t1])
            d0 = dist[i0] if i0 < len(nodes) and nodes[i0] == t0 else np.inf
            d1 = dist[i1] if i1 < len(nodes) and nodes[i1] == t1 else np.inf
            target = i1 if through_f or d1 < d0 else i0
            path: Any = nodes[path_to(pred, int(target))]
        else:
            target = t1 if through_f or dist[t1] < dist[t0] else t0
            path = np.asarray(path_to(pred, target))
        base = 2 * g.n
        return np.where(path < base, path // 2, g.s_vertices[np.maximum(path - base, 0) // 2]).tolist()

    def walk(self, s_path: Sequence[int], f_segment: int | None = None, closed: bool = False) -> list[int]:
        """Return the product vertices of consecutive segments along ``s_path`` (last one excluded)."""
        out: list[int] = []
        hops = list(zip(s_path, s_path[1:]))
        if closed:
            hops.append((s_path[-1], s_path[0]))
        for i, (a, b) in enumerate(hops):
            out.extend(self.segment(a, b, i == f_segment)[:-1])
        return out


def solve(system: WeightedTS, automaton: Buchi, pi: Formula, cost: str = "suffix", **options: Any) -> Lasso:
    """Return an optimal run of ``system`` accepted by ``automaton`` for the cost mode ``cost``.

    ``cost``: ``"suffix"`` minimizes C, ``"run"`` minimizes C′, ``"lex"`` minimizes C′ among the
    runs of minimum C. The answer never depends on the options, only the time does:
    ``initial_limit`` (first segment-search radius in integer weight units, default 2 × the
    largest weight), ``dense_entries`` (use per-source scipy Dijkstra while n_S × |segment graph|
    is at most this, default 2**22; else the layered pair search), ``max_pairs`` (the pairs one
    layered search may hold, default 4·10⁷; beyond, it runs a batch of sources at a time),
    ``chunk_bytes`` (memory for scipy's dense distance rows per batch, default 256 MiB), ``procedure``
    (``"pairs"``: the table of segments between S-states, ``bottleneck``; ``"fixpoint"``: no
    table, one greatest fixpoint per probed threshold, ``fixpoint``; ``"auto"``, the default:
    ``prefer_fixpoint``'s rule). The pair table's options only matter to ``"pairs"``.

    Weights of any magnitude are planned exactly: scipy's float64 searches where every path
    weighs less than 2**53, exact integer searches (``exact``) where not. Raises ``Infeasible``
    when no reachable accepting cycle passes π, ``ResourceLimit`` when an exact search passes its
    work limit. ``stats`` holds
    ``backend`` ("numpy" for the layered search, "scipy" for per-source scipy Dijkstra, "exact"
    for per-source exact Dijkstra), ``procedure`` (the one that ran), sizes, ``seconds`` per phase
    (product, search, witness); with ``"pairs"`` also ``segments``, ``limit_rounds`` and
    ``batches``, with ``"fixpoint"`` ``probes`` (thresholds tried), ``searches`` and
    ``cost_buckets`` (the work its limit counts).
    """
    if cost not in MAX_GAP_MODES:
        raise ValueError(f"cost must be one of {', '.join(MAX_GAP_MODES)}, not {cost!r}")
    unknown = set(options) - _OPTIONS
    if unknown:
        raise TypeError(f"unknown option(s) for the explicit engine: {', '.join(sorted(unknown))}")
    procedure = options.get("procedure", "auto")
    if procedure not in PROCEDURES:
        raise ValueError(f"procedure must be one of {', '.join(PROCEDURES)}, not {procedure!r}")
    seconds: dict[str, float] = {}
    t = time.perf_counter()
    prod = build_product(system, automaton, pi)
    seconds["product"] = time.perf_counter() - t

    if procedure == "auto":
        procedure = "fixpoint" if prefer_fixpoint(prod) else "pairs"
    if procedure == "fixpoint" and not fixpoint_run.applies(prod):
        procedure = "pairs"  # weights beyond int64: the pair table's exact searches
    if procedure != "fixpoint" and not _has_fair_cycle(prod):
        raise Infeasible()
    if procedure == "fixpoint":
        # the fixpoint procedure is exact without the check (it fails past its upper bound) and
        # asks for it only once its first probes fail: a product whose probes hold never pays for it
        t = time.perf_counter()
        prefix_v, cycle_v, value, stats = fixpoint_run.plan(prod, cost, feasible=lambda: _has_fair_cycle(prod))
        seconds.update(stats.pop("seconds"))
        stats.update(backend="numpy", procedure="fixpoint")
        run = (prefix_v, cycle_v)
    else:
        run, value, stats = _pairs(prod, system, cost, options, seconds)
    prefix_v, suffix_v = _tuck(*run)
    prefix = tuple(int(prod.system[v]) for v in prefix_v)
    suffix = tuple(int(prod.system[v]) for v in suffix_v)
    c, c_run = run_costs(system, pi, prefix, suffix)
    _, scale = system.integer_weights
    if (c_run < c or (cost == "suffix" and c != value * scale)
            or (cost != "suffix" and c_run != value * scale)):
        raise AssertionError(f"explicit engine: witness costs ({c}, {c_run}) disagree with the optimum "
                             f"{value * scale}")
    return Lasso(
        prefix=prefix,
        suffix=suffix,
        cost=c,
        cost_run=c_run,
        product_states=prod.full_size,
        reachable_states=prod.num_vertices,
        buchi_path=tuple(int(prod.buchi[v]) for v in (*prefix_v, *suffix_v)),
        stats={
            **stats,
            "product_edges": prod.num_edges,
            "accepting_states": int(prod.accepting.sum()),
            "seconds": seconds,
        },
    )



def _pairs(prod: Product, system: WeightedTS, cost: str, options: dict[str, Any],
           seconds: dict[str, float]) -> tuple[tuple[list[int], list[int]], int, dict[str, Any]]:
    """Plan with the table of segments between S-states (``shortest_paths``, ``bottleneck``)."""
    t = time.perf_counter()
    graph = SegmentGraph(prod)
    ints, _ = system.integer_weights
    max_w = max(ints)
    starts = start_cost = leads = None
    if cost != "suffix":
        starts, start_cost, leads = _first_pi(prod, graph)
    limit: int | float = max(1, int(options.get("initial_limit", 2 * max_w)))  # costs are integers
    chunk_bytes = options.get("chunk_bytes", 1 << 28)
    # per-source scipy Dijkstra costs O(|V|) each just to set up; when that is small, use it,
    # else the all-sources layered search (falling back to scipy if it outgrows its budget)
    max_pairs = int(options.get("max_pairs", _MAX_PAIRS))
    layered = LayeredSearch(graph, max_pairs) if graph.ns * graph.size > options.get("dense_entries", 1 << 22) else None
    # when the all-sources search outgrows its budget (many sources that each reach far: sparse
    # lots), the same search runs a batch of sources at a time; per-source Dijkstra is the last resort
    batched = False
    rounds = batches = 0
    while True:
        rounds += 1
        lim: int | float = limit if limit < graph.bound else np.inf
        seg = None
        if layered is not None:
            try:
                layered.advance(lim)
                seg = layered.segments()
            except TooLarge:
                layered, batched = None, True
        if seg is None and batched:
            try:
                seg, used = batched_segments(graph, lim, max_pairs)
                batches += used
            except TooLarge:
                batched = False
        if seg is None:
            seg = graph.segments(lim, chunk_bytes)
        if cost == "suffix":
            plan = min_bottleneck_cycle(seg, graph.ns)
        elif cost == "run":
            plan = min_run_bottleneck(seg, graph.ns, cast(np.ndarray, starts), cast(np.ndarray, start_cost))
        else:
            plan = min_lex_bottleneck(seg, graph.ns, cast(np.ndarray, starts), cast(np.ndarray, start_cost))
        if (plan is not None and plan.value <= lim) or lim == np.inf:
            break
        # the search's work grows with the area a limit covers, so overshooting the optimum is
        # what costs (sparse lots, 256²: ×2 stepped 16 → 32 for an optimum of 19, 16.3 s CPU
        # against 4.7 s with ×1.25). The layered search resumes, so small steps cost only a bottleneck
        # search each: ×1.25; batches start over: ×1.5 (≈ 4× the last round's work in all, against
        # ≈ 5× for doubling); a plan found above the limit bounds the optimum, so the next round
        # never needs to look further than its value
        if layered is not None:
            limit = max(limit + 1, (5 * limit) // 4)
        elif batched:
            limit = (3 * limit + 1) // 2
        else:
            limit *= 4
        if plan is not None:
            limit = min(limit, plan.value)
    numpy = layered is not None or batched
    backend = "numpy" if numpy else "scipy" if graph.float_exact else "exact"
    seconds["search"] = time.perf_counter() - t
    if plan is None:
        raise Infeasible()  # a fair cycle exists, so this means π-free leads only; kept for safety

    t = time.perf_counter()
    run = _assemble(prod, graph, layered, plan, min(lim, plan.value), cost, leads)  # no segment is longer
    seconds["witness"] = time.perf_counter() - t
    return run, plan.value, {
        "backend": backend,
        "procedure": "pairs",
        "pi_states": graph.ns,
        "segments": len(seg.c0),
        "limit_rounds": rounds,
        "batches": batches,
    }


def _assemble(prod: Product, graph: SegmentGraph, layered: Any, plan: SCycle, limit: int | float, cost: str,
              leads: Any) -> tuple[list[int], list[int]]:
    """Return (prefix, suffix) as product vertices for the S-graph ``plan``."""
    ex = _Expander(graph, limit, layered)
    cycle = ex.walk(plan.cycle, plan.f_segment, closed=True)
    if cost == "suffix":
        dist, pred = shortest_path_tree(_plain(prod), prod.initial)
        j = int(np.argmin(dist[cycle]))  # nearest cycle state, first on the cycle among equals
        prefix = path_to(pred, cycle[j])[:-1]
        return prefix, cycle[j:] + cycle[:j]
    assert leads is not None  # cost run or lex: solve made them with _first_pi
    return leads(plan.lead[0])[:-1] + ex.walk(plan.lead), cycle


def _tuck(prefix: list[int], cycle: list[int]) -> tuple[list[int], list[int]]:
    """Move the prefix's tail into the cycle while it repeats the cycle's last states (same run)."""
    prefix, cycle = list(prefix), list(cycle)
    while prefix and prefix[-1] == cycle[-1]:
        cycle = [prefix.pop()] + cycle[:-1]
    return prefix, cycle


def _plain(prod: Product) -> sp.csr_matrix:
    n = prod.num_vertices
    # only for the prefix, which is free in every cost mode: a float stand-in ranks it well enough
    return sp.csr_matrix((preference_floats(prod.weights), prod.indices, prod.indptr), shape=(n, n))
