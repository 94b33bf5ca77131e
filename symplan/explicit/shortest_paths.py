"""Compute S-to-S segment costs and paths on the product (Alg. 1 steps 1, 4 and 5's minimum over F).

A *segment* is a path ``s = v0 → v1 → … → vk = t`` (k ≥ 1) between S-states whose interior
``v1 … v(k-1)`` avoids S. Two costs per ordered pair of S-states (``s = t`` allowed):

- ``d0(s, t)``: the minimum weight of a segment from s to t;
- ``d1(s, t)``: the minimum weight of a segment from s to t that *meets F*, i.e. some
  ``vi`` with ``0 ≤ i ≤ k`` is accepting — an interior F-state, or ``s ∈ F``, or ``t ∈ F``.
  (Endpoints count: they lie on the cycle, so their F-visit is the cycle's.)

Both are single-source distances on the *segment graph*: the product with (a) every vertex
doubled into layers ``ℓ ∈ {0, 1}`` = "F not yet / already met", an edge into an F-state landing
in layer 1, and (b) every S-state split into a source copy (its own layer nodes, used only as
the start) and a sink copy per layer (incoming edges only), so a search stops at the first
S-state it meets. ``d0 = min(sink0, sink1)`` and ``d1 = sink1``. The layer-1 distance is the
paper's ``min_f D_S→F(s, f) + D_F→S(f, t)`` without materializing the join over F.

Three ways to compute them, all exact and cross-checked in the tests:

- ``LayeredSearch``: every S-source at once, one Dial search over (source, node) pairs in
  numpy, resumable as the limit grows — the default on large products; ``batched_segments``
  runs it a batch of sources at a time when the pairs outgrow a budget (many sources that each
  reach far: sparse lots), so memory stays bounded without falling back to per-source scipy;
- ``SegmentGraph.segments``: one scipy Dijkstra per S-state (dense rows, in chunks) — the
  default when n_S·|V| is small, and the fallback when the pair search outgrows its budget;
- ``segments_by_join``: the paper's formulation (forward and backward Dijkstra per S- or
  F-state, then a vectorized min-plus join over F) — for the cross-check and the benchmark.

scipy distances are float64 on integer weights: exact while every path weight is below 2**53,
which ``SegmentGraph`` checks once (the total weight of its edges bounds every simple path).
Beyond that (weights of wide range scale to integers of any size) the layered search still is
exact — its costs are Python ints, its weights int64 or Python ints (``exact``) — and the
per-source fallback is ``exact.dijkstra`` in Python ints instead of scipy's. ``segments_by_join``
is float64 only (a cross-check on ordinary weights).
"""

from __future__ import annotations

import heapq
import math
from functools import cached_property
from typing import Any

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import dijkstra

from .arrays import expand_rows, first_of_each, unique_sorted
from .exact import FLOAT_EXACT, cost_array, exact_sum, preference_floats, widen
from .exact import dijkstra as exact_dijkstra
from .product import Product

__all__ = ["SegmentGraph", "Segments", "LayeredSearch", "TooLarge", "batched_segments", "segments_by_join",
           "shortest_path_tree", "path_to"]

class Segments:
    """Finite segment costs as COO triples over S-indices: ``d0 = (a0, b0, c0)``, ``d1 = (a1, b1, c1)``."""

    __slots__ = ("a0", "b0", "c0", "a1", "b1", "c1")

    def __init__(self, a0: np.ndarray, b0: np.ndarray, c0: np.ndarray, a1: np.ndarray, b1: np.ndarray,
                 c1: np.ndarray) -> None:
        self.a0, self.b0, self.c0 = a0, b0, c0
        self.a1, self.b1, self.c1 = a1, b1, c1


class SegmentGraph:
    """The layered, S-split product graph of the module docstring, as CSR arrays with exact weights.

    ``indptr``/``indices``/``weights`` hold the exact integer weights (int64 or Python ints, see
    ``exact``); ``matrix`` is the same graph for scipy, in float64 — exact when ``float_exact``
    (every path weighs less than 2**53), else only good for choosing among correct answers.
    """

    def __init__(self, product: Product):
        n = product.num_vertices
        self.n = n
        self.s_vertices = np.flatnonzero(product.pi).astype(np.int64)
        self.ns = len(self.s_vertices)
        s_index = np.full(n, -1, dtype=np.int64)
        s_index[self.s_vertices] = np.arange(self.ns)
        self.s_index = s_index
        acc = product.accepting
        self.size = size = 2 * n + 2 * self.ns
        # CSR built in place, no sort: row 2u (layer 0, absent for F-states: entering F lands in
        # layer 1) and row 2u + 1 (layer 1) each copy u's product edges; sink rows are empty
        deg = np.diff(product.indptr)
        row_deg = np.zeros(size, dtype=np.int64)
        row_deg[0 : 2 * n : 2] = np.where(acc, 0, deg)
        row_deg[1 : 2 * n : 2] = deg
        self.indptr = np.zeros(size + 1, dtype=np.int64)
        np.cumsum(row_deg, out=self.indptr[1:])
        src = product.edge_sources()
        offset = np.arange(product.num_edges, dtype=np.int64) - product.indptr[src]
        v = product.indices
        into_s = s_index[v] >= 0
        index_dtype = np.int32 if size < 2**31 else np.int64
        self.indices = np.empty(int(self.indptr[-1]), dtype=index_dtype)
        w = np.empty(len(self.indices), dtype=product.weights.dtype)
        for layer in (0, 1):
            keep = ~acc[src] if layer == 0 else slice(None)
            to_layer = acc[v[keep]] | bool(layer)
            at = self.indptr[2 * src[keep] + layer] + offset[keep]
            self.indices[at] = np.where(into_s[keep], 2 * n + 2 * s_index[v[keep]], 2 * v[keep]) + to_layer
            w[at] = product.weights[keep]
        del src, offset, into_s
        self.bound = exact_sum(w)  # bounds every simple path's weight
        self.float_exact = self.bound < FLOAT_EXACT
        self.weights = widen(w, self.bound)
        self.source_node = 2 * self.s_vertices + acc[self.s_vertices].astype(np.int64)
        self.sink0 = 2 * n + 2 * np.arange(self.ns, dtype=np.int64)
        self.sink1 = self.sink0 + 1

    @cached_property
    def matrix(self) -> sp.csr_matrix:
        """The graph for scipy (float64 weights), built when a scipy search first needs it."""
        return sp.csr_matrix((preference_floats(self.weights), self.indices.astype(np.int32), self.indptr),
                             shape=(self.size, self.size))

    def submatrix(self, nodes: np.ndarray) -> sp.csr_matrix:
        """Return the subgraph induced by the sorted ``nodes`` (renumbered 0…), without the whole matrix."""
        rows, edge = expand_rows(self.indptr[nodes], np.diff(self.indptr)[nodes])
        at = np.minimum(np.searchsorted(nodes, self.indices[edge]), max(len(nodes) - 1, 0))
        keep = nodes[at] == self.indices[edge] if len(nodes) else np.zeros(0, dtype=bool)
        n = len(nodes)
        return sp.csr_matrix((preference_floats(self.weights[edge[keep]]), (rows[keep], at[keep])), shape=(n, n))

    def vertex_of(self, node: int) -> int:
        """Return the product vertex a segment-graph node stands for."""
        if node < 2 * self.n:
            return node // 2
        return int(self.s_vertices[(node - 2 * self.n) // 2])

    def segments(self, limit: float = np.inf, chunk_bytes: int = 1 << 28) -> Segments:
        """Return all finite ``d0``/``d1`` costs ≤ ``limit`` (larger ones may be missing).

        One Dijkstra per S-state: scipy's, ``chunk_bytes`` of dense distance rows at a time, when
        float64 is exact; otherwise the exact one of ``exact.dijkstra``.
        """
        if not self.float_exact:
            return self._segments_exact(limit)
        chunk = max(1, int(chunk_bytes // (8 * max(self.size, 1))))
        # costs are integers: half a unit above the last one in range keeps float rounding out
        scipy_limit = np.inf if limit == np.inf else math.floor(limit) + 0.5
        cols = np.concatenate([self.sink0, self.sink1])
        a0: list[np.ndarray] = []
        b0: list[np.ndarray] = []
        c0: list[np.ndarray] = []
        a1: list[np.ndarray] = []
        b1: list[np.ndarray] = []
        c1: list[np.ndarray] = []
        for lo in range(0, self.ns, chunk):
            idx = self.source_node[lo : lo + chunk]
            sub = dijkstra(self.matrix, directed=True, indices=idx, limit=scipy_limit)[:, cols]
            s0, s1 = sub[:, : self.ns], sub[:, self.ns :]
            both = np.minimum(s0, s1)  # to COO at once: no n_S × n_S dense block is kept
            i, j = np.nonzero(np.isfinite(both))
            a0.append(i + lo)
            b0.append(j)
            c0.append(both[i, j])
            i, j = np.nonzero(np.isfinite(s1))
            a1.append(i + lo)
            b1.append(j)
            c1.append(s1[i, j])
        empty = [np.zeros(0)]

        def cat(xs: list[np.ndarray], dtype: type) -> np.ndarray:
            return np.concatenate(xs or empty).astype(dtype)

        return Segments(
            cat(a0, np.int64), cat(b0, np.int64), cat(c0, np.int64),
            cat(a1, np.int64), cat(b1, np.int64), cat(c1, np.int64),
        )

    def _segments_exact(self, limit: float) -> Segments:
        base = 2 * self.n
        lim = None if limit == np.inf else math.floor(limit)
        a0, b0, c0, a1, b1, c1 = ([] for _ in range(6))
        for a in range(self.ns):
            dist, _, _ = exact_dijkstra(self.indptr, self.indices, self.weights, [int(self.source_node[a])], lim)
            best: dict[int, int] = {}
            for node, d in dist.items():
                if node < base:
                    continue
                t, layer = divmod(node - base, 2)
                best[t] = min(d, best.get(t, d))
                if layer == 1:
                    a1.append(a)
                    b1.append(t)
                    c1.append(d)
            for t in sorted(best):
                a0.append(a)
                b0.append(t)
                c0.append(best[t])

        def idx(xs: list[int]) -> np.ndarray:
            return np.asarray(xs, dtype=np.int64)

        return Segments(idx(a0), idx(b0), cost_array(c0, self.bound),
                        idx(a1), idx(b1), cost_array(c1, self.bound))


class _SortedSet:
    """A set of int64 keys as a few sorted runs, merged like a binary counter (amortized O(log))."""

    def __init__(self) -> None:
        self.runs: list[np.ndarray] = []
        self.size = 0

    def contains(self, keys: np.ndarray) -> np.ndarray:
        hit = np.zeros(len(keys), dtype=bool)
        for run in self.runs:
            i = np.searchsorted(run, keys)
            i[i == len(run)] = 0
            hit |= run[i] == keys
        return hit

    def add(self, keys: np.ndarray) -> None:
        """Add sorted, unique keys not yet in the set."""
        self.runs.append(keys)
        self.size += len(keys)
        while len(self.runs) > 1 and len(self.runs[-2]) <= 2 * len(self.runs[-1]):
            b, a = self.runs.pop(), self.runs.pop()
            merged = np.concatenate([a, b])
            merged.sort(kind="stable")  # timsort: two sorted runs merge in linear time
            self.runs.append(merged)


class _DenseSet:
    """A set of keys below a known bound as one flag per key: O(1) membership, for a batch of sources.

    Keys are ``local source · |nodes| + node``, so the flags take |batch| · |nodes| bytes; the
    batches are sized to ``DENSE_BUDGET``. (Sorted runs pay a binary search per run per key.)
    """

    def __init__(self, bound: int):
        self.flags = np.zeros(bound, dtype=bool)
        self.size = 0

    def contains(self, keys: np.ndarray) -> np.ndarray:
        return self.flags[keys]

    def add(self, keys: np.ndarray) -> None:
        """Add unique keys not yet in the set."""
        self.flags[keys] = True
        self.size += len(keys)


#: Bytes of flags a layered search may use for its settled pairs (``_DenseSet``).
DENSE_BUDGET = 1 << 27


class TooLarge(Exception):
    """The pair search outgrew its budget; the caller falls back to per-source Dijkstra."""


class LayeredSearch:
    """All per-S-state segment searches at once, as one Dial search over (source, node) pairs.

    Weights are integers ≥ 1, so the pairs at the smallest pending cost are final when taken
    (Dial's buckets): each cost layer is a few numpy operations over every source together,
    and the work is proportional to the pairs actually within the limit — on road grids with
    dense sites a few dozen per source — instead of scipy's O(|V|) setup per source. The search
    is resumable: ``advance(L)`` settles every pair of cost ≤ L and keeps the rest pending, so
    growing the limit never repeats work. ``sources`` (sorted S-indices, default all) restricts
    it to the searches from those S-states (``batched_segments``).
    """

    def __init__(self, graph: SegmentGraph, max_pairs: int = 40_000_000, max_layers: int = 20_000,
                 sources: np.ndarray | None = None):
        self.graph = graph
        self.sources = np.arange(graph.ns, dtype=np.int64) if sources is None else np.asarray(sources, dtype=np.int64)
        self.indptr = graph.indptr
        self.deg = np.diff(self.indptr)
        self.targets = graph.indices
        self.weights = graph.weights  # exact: int64, or Python ints beyond int64's range
        self.distinct = [int(x) for x in unique_sorted(self.weights)]
        self.size = graph.size
        self.sink_base = 2 * graph.n
        self.max_pairs, self.max_layers = max_pairs, max_layers
        self.layers = 0
        keys = len(self.sources) * self.size
        self.settled: _SortedSet | _DenseSet = _DenseSet(keys) if keys <= DENSE_BUDGET else _SortedSet()
        self.pending: dict[int, list[np.ndarray]] = {
            0: [np.arange(len(self.sources), dtype=np.int64) * self.size + graph.source_node[self.sources]]
        }
        self.heap = [0] if len(self.sources) else []
        self.sink_keys: list[np.ndarray] = []
        self.sink_costs: list[np.ndarray] = []

    def advance(self, limit: float) -> None:
        """Settle every (source, node) pair of cost ≤ ``limit``."""
        size, base = self.size, self.sink_base
        while self.heap and self.heap[0] <= limit:
            cost = heapq.heappop(self.heap)
            keys = unique_sorted(np.concatenate(self.pending.pop(cost)))
            keys = keys[~self.settled.contains(keys)]
            if not len(keys):
                continue
            self.settled.add(keys)
            self.layers += 1
            if self.settled.size > self.max_pairs or self.layers > self.max_layers:
                raise TooLarge()
            node = keys % size
            sink = node >= base
            if sink.any():
                self.sink_keys.append(keys[sink])
                self.sink_costs.append(np.full(int(sink.sum()), cost, dtype=self.weights.dtype))
            keys, node = keys[~sink], node[~sink]
            rows, edge = expand_rows(self.indptr[node], self.deg[node])
            new_keys = (keys - node)[rows] + self.targets[edge]
            w = self.weights[edge]
            if len(self.distinct) <= 16:  # few distinct weights (road grids): one mask each
                parts = [(cost + x, new_keys[w == x]) for x in self.distinct]
            elif not len(w):  # every node of this layer is a dead end (np.split would give one empty part)
                parts = []
            else:
                order = np.argsort(w)
                w, new_keys = w[order], new_keys[order]
                cut = np.flatnonzero(np.diff(w)) + 1
                parts = [(cost + int(x[0]), k) for x, k in zip(np.split(w, cut), np.split(new_keys, cut))]
            for value, part in parts:
                if not len(part):
                    continue
                bucket = self.pending.get(value)
                if bucket is None:
                    self.pending[value] = bucket = []
                    heapq.heappush(self.heap, value)
                bucket.append(part)

    def nodes_of(self, a: int) -> np.ndarray:
        """Return the sorted segment-graph nodes settled for the search from S-index ``a``."""
        local = int(np.searchsorted(self.sources, a))
        lo, hi = local * self.size, (local + 1) * self.size
        if isinstance(self.settled, _DenseSet):
            return np.flatnonzero(self.settled.flags[lo:hi]).astype(np.int64)
        parts = [run[np.searchsorted(run, lo):np.searchsorted(run, hi)] - lo for run in self.settled.runs]
        return np.sort(np.concatenate(parts)) if parts else np.zeros(0, dtype=np.int64)

    def segments(self) -> Segments:
        """Return the segments settled so far (all of cost ≤ the last ``advance`` limit)."""
        g, size, base = self.graph, self.size, self.sink_base
        none = [np.zeros(0, dtype=np.int64)]
        keys = np.concatenate(self.sink_keys or none)
        costs = np.concatenate(self.sink_costs or [cost_array([], g.bound)])  # settled in increasing cost
        local, node = np.divmod(keys, size)
        src = self.sources[local]
        t, layer = np.divmod(node - base, 2)
        first = first_of_each(src * g.ns + t)  # settled by cost: the cheaper layer comes first
        one = layer == 1
        return Segments(src[first], t[first], costs[first], src[one], t[one], costs[one])


def batched_segments(graph: SegmentGraph, limit: float, max_pairs: int = 4_000_000,
                     first_batch: int = 64) -> tuple[Segments, int]:
    """Return every segment of cost ≤ ``limit`` and the number of batches it took.

    Batches are at most ``DENSE_BUDGET`` / |nodes| sources when that is at least 64, so each
    tracks its settled pairs in flags (``_DenseSet``), not sorted runs.

    The same layered search as ``LayeredSearch``, run over the S-states a batch at a time, so at
    most about ``max_pairs`` (source, node) pairs are held at once whatever the number of sources
    times the size of their searches (sparse lots: few S-states, each reaching far). Each batch is
    sized from the pairs per source the previous one settled; a batch that outgrows the budget is
    halved and run again. ``TooLarge`` when even a single source does.
    """
    parts: list[Segments] = []
    # sources whose settled flags fit the budget; when that is too few to amortize the per-layer
    # numpy calls, the batches keep sorted runs instead, sized by pairs alone
    dense = DENSE_BUDGET // max(graph.size, 1)
    cap = dense if dense >= 64 else graph.ns
    batch, lo, batches = max(1, min(first_batch, cap)), 0, 0
    while lo < graph.ns:
        sources = np.arange(lo, min(graph.ns, lo + batch), dtype=np.int64)
        search = LayeredSearch(graph, max_pairs=max_pairs, sources=sources)
        try:
            search.advance(limit)
        except TooLarge:
            if batch == 1:
                raise
            batch = max(1, batch // 2)
            continue
        parts.append(search.segments())
        batches += 1
        lo += len(sources)
        per_source = max(1, search.settled.size // len(sources))
        batch = int(max(1, min(4 * batch, max_pairs // (2 * per_source), cap)))
    if not parts:
        empty = np.zeros(0, dtype=np.int64)
        return Segments(empty, empty, cost_array([], graph.bound), empty, empty, cost_array([], graph.bound)), 0

    def cat(name: str) -> np.ndarray:
        return np.concatenate([getattr(x, name) for x in parts])

    return Segments(*(cat(k) for k in ("a0", "b0", "c0", "a1", "b1", "c1"))), batches








def segments_by_join(product: Product, limit: float = np.inf, max_pairs: int = 50_000_000) -> Segments:
    """Return the same segments as ``SegmentGraph.segments``, computed the paper's way (Alg. 1 steps 1, 4, 5).

    On the S-split graph (no layers): ``d0`` and D_{S→F} from one forward Dijkstra per S-state,
    D_{F→S} from one backward Dijkstra per S-state (or, when 2·n_F < n_S, per F-state: the
    cheaper side), then ``d1(s, t) = min_f D_{S→F}(s, f) + D_{F→S}(f, t)`` as one vectorized
    sparse min-plus join over F (no loop over triples), and ``d1 = d0`` where s or t is in F.
    The join has Σ_f |in(f)|·|out(f)| terms; kept as a cross-check and for the benchmark.
    """
    n = product.num_vertices
    s_vertices = np.flatnonzero(product.pi)
    ns = len(s_vertices)
    s_index = np.full(n, -1, dtype=np.int64)
    s_index[s_vertices] = np.arange(ns)
    src, dst = product.edge_sources(), product.indices
    target = np.where(s_index[dst] >= 0, n + s_index[dst], dst)  # S-states entered become sinks
    w = product.weights.astype(np.float64)
    g = sp.csr_matrix((w, (src, target)), shape=(n + ns, n + ns))
    f_vertices = np.flatnonzero(product.accepting & ~product.pi)  # interior F-states
    lim = limit
    fwd = dijkstra(g, directed=True, indices=s_vertices, limit=lim) if ns else np.zeros((0, n + ns))
    d0 = fwd[:, n:]
    if 2 * len(f_vertices) < ns:  # per-F: forward from f gives f → t, backward from f gives s → f
        f_to_t = dijkstra(g, directed=True, indices=f_vertices, limit=lim)[:, n:]
        s_to_f = dijkstra(g.T.tocsr(), directed=True, indices=f_vertices, limit=lim)[:, s_vertices].T
    else:
        s_to_f = fwd[:, f_vertices]
        f_to_t = dijkstra(g.T.tocsr(), directed=True, indices=n + np.arange(ns), limit=lim)[:, f_vertices].T
    ai, af = np.nonzero(np.isfinite(s_to_f))  # D_{S→F} entries (s, f)
    bf, bt = np.nonzero(np.isfinite(f_to_t))  # D_{F→S} entries (f, t), sorted by f
    b_start = np.searchsorted(bf, np.arange(len(f_vertices)))
    b_count = np.bincount(bf, minlength=len(f_vertices))
    if int(b_count[af].sum()) > max_pairs:
        raise TooLarge()
    rows, bidx = expand_rows(b_start[af], b_count[af])
    key = ai[rows] * ns + bt[bidx]
    val = s_to_f[ai[rows], af[rows]] + f_to_t[bf[bidx], bt[bidx]]
    d1: np.ndarray = np.full(ns * ns, np.inf)
    np.minimum.at(d1, key, val)
    d1 = d1.reshape(ns, ns)
    d1[d1 > lim] = np.inf
    ends_in_f = product.accepting[s_vertices]
    d1 = np.where(ends_in_f[:, None] | ends_in_f[None, :], d0, d1)
    i0, j0 = np.nonzero(np.isfinite(d0))
    i1, j1 = np.nonzero(np.isfinite(d1))
    return Segments(i0, j0, d0[i0, j0].astype(np.int64), i1, j1, d1[i1, j1].astype(np.int64))


def shortest_path_tree(matrix: Any, sources: Any, limit: float = np.inf) -> tuple[np.ndarray, np.ndarray]:
    """Return ``(dist, pred)`` of one multi-source Dijkstra (``pred = -9999`` at roots and unreached)."""
    dist, pred, _ = dijkstra(
        matrix, directed=True, indices=np.asarray(sources, dtype=np.int64),
        limit=limit, min_only=True, return_predecessors=True,
    )
    return dist, pred


def path_to(pred: np.ndarray, target: int) -> list[int]:
    """Return the nodes from the root of ``target``'s shortest-path tree to ``target``."""
    out = [int(target)]
    while pred[out[-1]] >= 0:
        out.append(int(pred[out[-1]]))
    out.reverse()
    return out
