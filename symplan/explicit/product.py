"""Build the reachable part of the product automaton P = T × B (paper, Def. 4.1) as a compact CSR graph.

Source-label convention: ``(q, s) → (q', s')`` iff ``q → q'`` in T and ``s –L(q)→ s'`` in B;
initial states ``{q0} × S0``; accepting ``Q × F``; ``S_π = {(q, s) : π(L(q))}``. Only the states
reachable from the initial ones are built (Alg. 2 silently assumes the optimal cycle is reachable).

Each automaton guard and π are evaluated once per *distinct label set* of the system, not per
state. The product's edges are never held in a wide form: a pair ``(q, s)`` is its *flat id*
``q · |S| + s``, and the construction runs in two passes over flat ids, each vectorized with
numpy per frontier or per chunk of vertices, with no Python object per state or edge.

1. **Reachability.** A breadth-first search marks the reachable flat ids. Each frontier is
   joined with its system edges and then with the automaton successors of its (label class,
   automaton state) key — one broadcast of (system slot × automaton slot) where both successor
   lists pad to a few slots (``_padded``: road grids, most automata), ``np.repeat`` joins where
   not; the targets are kept only long enough to find the new ones. The marks are a bool per
   flat id when ``|Q|·|S|`` is moderate, else a ``SortedSet`` of the flat ids met (memory per
   reachable pair, not per pair of the whole product). When the
   whole product is small its edges are generated at once and one scipy BFS finds the reachable
   part (no per-level overhead on long, thin systems).
2. **Numbering and edges.** Reachable flat ids are numbered in increasing order (deterministic);
   a vertex's out-degree is ``deg_T(q) · |δ(s, L(q))|``, so the int64 row pointer is a prefix
   sum, and the int32 targets and the weight classes are written into preallocated arrays a
   chunk of vertices at a time. A target's number comes from a dense int32 map over flat ids
   when it is not much larger than the reachable part, else from a binary search in the sorted
   reachable flat ids.

Weights are stored once per *distinct* integer weight (``weight_table``) and per edge as the
narrowest unsigned index into it (``weight_index``, one byte on road grids): most systems have
few distinct weights, and the weights were the widest per-edge array.

The searches read the product through ``Product``'s accessors: ``weights`` (materialized per
access), ``edge_sources``, ``reverse`` (the edges into each vertex, by a counting pass) and
``strong_components`` (with which components hold a cycle), the last two without any int64
array per edge.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import breadth_first_order, connected_components

from ..automata.buchi import Buchi
from ..ltl.syntax import FALSE, Formula, evaluate
from ..systems.ts import WeightedTS
from .arrays import SortedSet, expand_rows, unique_sorted, weight_classes

__all__ = ["Product", "build_product", "DENSE_SLOTS", "CHUNK_EDGES"]

#: Below this many flat ids (|Q|·|S|) the reachability marks are one bool per flat id (128 MB at
#: most); above, a sorted set of the flat ids met, which costs per reachable pair.
DENSE_SLOTS = 1 << 27

#: Product edges generated at once while searching or filling: their temporaries (~30 MB at
#: 256 k edges) were the construction's peak at 2**21.
CHUNK_EDGES = 1 << 18


class Product:
    """The reachable product graph; vertex ``v`` is the pair ``(system[v], buchi[v])``.

    Vertices are numbered by the flat id ``q · |S| + s`` in increasing order (deterministic).
    ``indptr``/``indices`` are the CSR adjacency (targets sorted within a row); edge ``e``
    weighs ``weight_table[weight_index[e]]`` (the system's ``integer_weights``).

    Attributes: ``system`` int32 [n] (int64 beyond 2**31 system states), ``buchi`` int32 [n],
    ``indptr`` int64 [n + 1], ``indices`` int32 [m] (int64 beyond 2**31 vertices),
    ``weight_index`` uint8/uint16/uint32 [m], ``weight_table`` int64 sorted distinct weights
    (Python ints, dtype object, when a weight passes 2**62), ``initial`` int64 (vertices of
    {q0} × S0, sorted), ``accepting`` bool [n] (Q × F), ``pi`` bool [n] (S_π), ``full_size``
    = |Q| · |S|.

    Build one with ``build_product``. The constructor also takes ``weights=`` (one weight per
    edge) instead of ``weight_index``/``weight_table``, for graphs given directly (tests).
    """

    __slots__ = ("system", "buchi", "indptr", "indices", "weight_index", "weight_table", "initial", "accepting",
                 "pi", "full_size")

    def __init__(self, *, system: np.ndarray, buchi: np.ndarray, indptr: np.ndarray, indices: np.ndarray,
                 initial: np.ndarray, accepting: np.ndarray, pi: np.ndarray, full_size: int,
                 weights: np.ndarray | None = None, weight_index: np.ndarray | None = None,
                 weight_table: np.ndarray | None = None) -> None:
        if weights is not None:
            if weight_index is not None or weight_table is not None:
                raise TypeError("give either weights or weight_index and weight_table, not both")
            weight_table, weight_index = weight_classes(np.asarray(weights))
        elif weight_index is None or weight_table is None:
            raise TypeError("give weights, or weight_index and weight_table")
        self.system, self.buchi, self.indptr, self.indices = system, buchi, indptr, indices
        self.weight_index, self.weight_table = weight_index, weight_table
        self.initial, self.accepting, self.pi, self.full_size = initial, accepting, pi, full_size

    @property
    def num_vertices(self) -> int:
        return len(self.system)

    @property
    def num_edges(self) -> int:
        return len(self.indices)

    @property
    def weights(self) -> np.ndarray:
        """Every edge's weight, int64 (object beyond int64): a new [m] array on every access."""
        return self.weight_table[self.weight_index]

    def edge_sources(self) -> np.ndarray:
        """Return the source vertex of every CSR edge (the COO row array)."""
        return np.repeat(np.arange(self.num_vertices, dtype=np.int64), np.diff(self.indptr))

    def reverse(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return the edges into each vertex as CSR: ``(indptr, sources, weight_index)``, sources increasing.

        ``indptr`` is int32 while the edges number fewer than 2**31 (int64 beyond); ``sources``
        has ``indices``' width and ``weight_index`` the product's dtype, so the reverse graph
        costs what the forward one does. Built by scipy's CSR → CSC conversion, one counting pass
        in compiled code with no per-edge temporary (the data carried are the one-byte weight
        classes; an argsort of all m edges would need an 8-byte permutation per edge).
        """
        n = self.num_vertices
        g = sp.csr_matrix((self.weight_index, self.indices, self.indptr), shape=(n, n))
        c = g.tocsc()
        del g
        sources = c.indices if c.indices.dtype == self.indices.dtype else c.indices.astype(self.indices.dtype)
        return c.indptr, sources, np.asarray(c.data, dtype=self.weight_index.dtype)

    def strong_components(self) -> tuple[np.ndarray, np.ndarray]:
        """Return ``(component, cyclic)``: each vertex's strongly connected component, and per component
        whether it holds a cycle (two vertices or more, or a self-loop).

        Reads no per-edge array beyond the float64 copy scipy's search makes itself: whether a
        component is cyclic comes from its size and the self-loops, not from comparing the
        components of every edge's ends.
        """
        n = self.num_vertices
        if n == 0:
            return np.zeros(0, dtype=np.int32), np.zeros(0, dtype=bool)
        g = sp.csr_matrix((np.ones(self.num_edges), self.indices, self.indptr), shape=(n, n))
        count, comp = connected_components(g, directed=True, connection="strong")
        del g
        cyclic = np.bincount(comp, minlength=count) >= 2
        for lo, hi in _chunks(self.indptr[1:]):
            e0, e1 = int(self.indptr[lo]), int(self.indptr[hi])
            src = np.repeat(np.arange(lo, hi, dtype=np.int64), np.diff(self.indptr[lo:hi + 1]))
            cyclic[comp[src[self.indices[e0:e1] == src]]] = True
        return comp, cyclic


def _chunks(ends: np.ndarray) -> list[tuple[int, int]]:
    """Split rows with cumulative out-degrees ``ends`` into ranges of about ``CHUNK_EDGES`` edges (one row at least)."""
    out, start = [], 0
    while start < len(ends):
        base = int(ends[start - 1]) if start else 0
        stop = max(start + 1, int(np.searchsorted(ends, base + CHUNK_EDGES, "right")))
        out.append((start, stop))
        start = stop
    return out


def _label_classes(system: WeightedTS) -> tuple[np.ndarray, list[frozenset[str]]]:
    """Group the system's states by label set; classes are numbered in sorted label order."""
    distinct = sorted(set(system.labels), key=lambda lab: (len(lab), sorted(lab)))
    number = {lab: i for i, lab in enumerate(distinct)}
    dtype = np.int32 if len(distinct) < 2**31 else np.int64
    cls = np.fromiter((number[lab] for lab in system.labels), dtype=dtype, count=system.num_states)
    return cls, distinct


def _automaton_table(automaton: Buchi, letters: list[frozenset[str]]) -> tuple[np.ndarray, np.ndarray]:
    """Return the CSR ``(indptr, dst)`` of automaton successors keyed by ``letter · |S| + state``.

    Every guard is evaluated once per letter; successor sets are deduplicated (two edges
    ``s → s'`` enabled by the same letter make one product edge, not two).
    """
    k = automaton.num_states
    succ: list[set[int]] = [set() for _ in range(len(letters) * k)]
    for src, guard, dst in automaton.edges:
        if guard == FALSE:
            continue
        for c, letter in enumerate(letters):
            if evaluate(guard, letter):
                succ[c * k + src].add(dst)
    counts = np.fromiter((len(x) for x in succ), dtype=np.int64, count=len(succ))
    indptr = np.zeros(len(succ) + 1, dtype=np.int64)
    np.cumsum(counts, out=indptr[1:])
    targets = np.fromiter((d for x in succ for d in sorted(x)), dtype=np.int64, count=int(indptr[-1]))
    return indptr, targets


#: Successor lists are padded to their longest one (``_padded``) while that costs at most this
#: many slots per list on average beyond the lists' own mean length.
PAD_SLACK = 1.0


def _padded(indptr: np.ndarray, deg: np.ndarray, dst: np.ndarray,
            weight: np.ndarray | None) -> tuple[np.ndarray | None, np.ndarray | None]:
    """Return CSR lists as a (rows, longest) table padded with -1 (and their weight classes), or
    ``(None, None)`` when the longest list exceeds the mean length by more than ``PAD_SLACK``."""
    rows = len(deg)
    most = int(deg.max()) if rows else 0
    if not rows or most == 0 or most > len(dst) / rows + PAD_SLACK:
        return None, None
    dtype = np.int32 if int(dst.max(initial=0)) < 2**31 else np.int64
    table = np.full((rows, most), -1, dtype=dtype)
    w = np.zeros((rows, most), dtype=weight.dtype) if weight is not None else None
    for j in range(most):  # slot j of every list longer than j
        r = np.flatnonzero(deg > j)
        table[r, j] = dst[indptr[r] + j]
        if w is not None and weight is not None:
            w[r, j] = weight[indptr[r] + j]
    return table, w


class _Joins:
    """The product's edges out of given flat ids, from the system's CSR and the automaton table."""

    def __init__(self, system: WeightedTS, automaton: Buchi) -> None:
        self.k = k = automaton.num_states
        nq = system.num_states
        self.cls, self.letters = _label_classes(system)
        self.t_indptr, self.t_dst = _automaton_table(automaton, self.letters)
        self.t_deg = np.diff(self.t_indptr)
        src_q, self.dst_q, w_q = system.arrays
        self.q_indptr = np.zeros(nq + 1, dtype=np.int64)
        np.cumsum(np.bincount(src_q, minlength=nq), out=self.q_indptr[1:])
        self.q_deg = np.diff(self.q_indptr)
        self.w_table, self.w_index = weight_classes(w_q)
        # product out-degree of (q, s) = deg_T(q) · |δ(s, L(q))|, and per label class the sum over s
        self.per_class = self.t_deg.reshape(len(self.letters), k).sum(axis=1) if k else np.zeros(0, dtype=np.int64)
        self.q_pad, self.w_pad = _padded(self.q_indptr, self.q_deg, self.dst_q, self.w_index)
        self.t_pad, _ = _padded(self.t_indptr, self.t_deg, self.t_dst, None)

    def degrees(self, q: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Return the product out-degree of each pair ``(q[i], b[i])``."""
        return self.q_deg[q] * self.t_deg[self.cls[q].astype(np.int64) * self.k + b]

    def edges(self, flat: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return (row in ``flat`` of each edge's source, target flat id, system edge) of the edges out of ``flat``.

        Rows come in order; within a row the targets increase (system edges are sorted by target,
        automaton successors sorted), so the CSR needs no sort.
        """
        q, b = np.divmod(flat, self.k)
        row, edge = expand_rows(self.q_indptr[q], self.q_deg[q])
        key = self.cls[q[row]].astype(np.int64) * self.k + b[row]
        row2, succ = expand_rows(self.t_indptr[key], self.t_deg[key])
        edge = edge[row2]
        return row[row2], self.dst_q[edge] * self.k + self.t_dst[succ], edge

    def targets(self, flat: np.ndarray, weights: bool = False) -> tuple[np.ndarray, np.ndarray | None]:
        """Return the target flat ids of the edges out of ``flat`` in CSR order (rows in order, targets
        increasing within a row), and with ``weights`` each edge's weight class (``w_index``).

        Where the system's and the automaton's successor lists pad to a few slots each
        (``_padded``), every pair's edges are one (system slot × automaton slot) block of a
        broadcast, a dozen numpy calls however many rows; else ``edges``.
        """
        if self.q_pad is None or self.t_pad is None:
            _, dst, edge = self.edges(flat)
            return dst, self.w_index[edge] if weights else None
        q, b = np.divmod(flat, self.k)
        qs = self.q_pad[q]  # (rows, system slots), -1 past the degree
        bs = self.t_pad[self.cls[q].astype(np.int64) * self.k + b]  # (rows, automaton slots)
        valid = (qs >= 0)[:, :, None] & (bs >= 0)[:, None, :]
        dst = (qs.astype(np.int64) * self.k)[:, :, None] + bs[:, None, :]
        if not weights:
            return dst[valid], None
        assert self.w_pad is not None
        w = np.broadcast_to(self.w_pad[q][:, :, None], valid.shape)
        return dst[valid], w[valid]


def _reachable_small(joins: _Joins, nq: int, initial_flat: np.ndarray) -> np.ndarray:
    """Return the sorted reachable flat ids by one scipy BFS over the whole (small) product.

    The whole product is written as CSR over flat ids (int32 targets, no edge list), with one
    extra row: a super-source into the initial states.
    """
    k = joins.k
    root = nq * k
    everything = np.arange(root, dtype=np.int64)
    degree = joins.degrees(*np.divmod(everything, k))
    indptr = np.zeros(root + 2, dtype=np.int64)
    np.cumsum(degree, out=indptr[1:root + 1])
    indptr[-1] = indptr[-2] + len(initial_flat)
    indices = np.empty(int(indptr[-1]), dtype=np.int32 if root < 2**31 else np.int64)
    for lo, hi in _chunks(indptr[1:root + 1]):
        indices[indptr[lo]:indptr[hi]] = joins.targets(everything[lo:hi])[0]
    indices[indptr[root]:] = initial_flat
    g = sp.csr_matrix((np.ones(len(indices), dtype=np.int8), indices, indptr), shape=(root + 1, root + 1))
    order = breadth_first_order(g, root, directed=True, return_predecessors=False)
    return _narrow(np.sort(order[order < root]), root)


def _reachable_levels(joins: _Joins, nq: int, initial_flat: np.ndarray, dense_slots: int) -> np.ndarray:
    """Return the sorted reachable flat ids by a frontier-at-a-time BFS (module docstring, pass 1)."""
    k = joins.k
    dense = nq * k <= dense_slots
    visited = np.zeros(nq * k if dense else 0, dtype=bool)
    seen = SortedSet()
    frontier = unique_sorted(initial_flat)
    if dense:
        visited[frontier] = True
    else:
        seen.fresh(frontier)
    while len(frontier):
        q, b = np.divmod(frontier, k)
        parts = []
        for lo, hi in _chunks(np.cumsum(joins.degrees(q, b))):
            dst = joins.targets(frontier[lo:hi])[0]
            parts.append(unique_sorted(dst[~visited[dst]]) if dense else unique_sorted(dst))
        level = unique_sorted(np.concatenate(parts)) if parts else np.zeros(0, dtype=np.int64)
        if dense:
            visited[level] = True
            frontier = level
        else:
            frontier = seen.fresh(level)
    return _narrow(np.flatnonzero(visited) if dense else seen.sorted(), nq * k)


def _narrow(flat: np.ndarray, slots: int) -> np.ndarray:
    """Return flat ids as int32 when every flat id fits (half the bytes while the product is assembled)."""
    return flat.astype(np.int32 if slots < 2**31 else np.int64)


#: Whole products of at most this many edges are searched by one scipy BFS (``_reachable_small``):
#: faster than the frontier search on small products (64²–256² road grids: 1.3–2× over 0.02–0.24
#: s), but its float64 copy of every edge doubles the construction's peak, which matters from
#: 256² on (170 against 108 bytes per state there).
FULL_EDGES_MAX = 1 << 20


def build_product(system: WeightedTS, automaton: Buchi, pi: Formula, full_edges_max: int = FULL_EDGES_MAX,
                  dense_slots: int = DENSE_SLOTS) -> Product:
    """Return the part of T × B reachable from ``{q0} × S0``.

    When the whole product has at most ``full_edges_max`` edges the reachable part is found by
    one scipy BFS over all of it; otherwise by a frontier-at-a-time search whose marks are dense
    while ``|Q|·|S| <= dense_slots`` (module docstring). Either way the edges are then written
    once into the final arrays, their targets numbered by a dense map while ``|Q|·|S|`` is at
    most ``dense_slots`` and about four times the reachable part, else by binary search.
    """
    k = automaton.num_states
    nq = system.num_states
    joins = _Joins(system, automaton)
    initial_flat = np.array(sorted(system.initial * k + s for s in automaton.initial), dtype=np.int64).reshape(-1)
    if k and int((joins.q_deg * joins.per_class[joins.cls]).sum()) <= full_edges_max:
        flat = _reachable_small(joins, nq, initial_flat)
    else:
        flat = _reachable_levels(joins, nq, initial_flat, dense_slots)
    # a dense map costs 4 bytes per flat id: worth it while the whole product is not much larger
    # than its reachable part (a binary search per target costs log n)
    slots = nq * k
    dense_map = slots <= dense_slots and slots <= 4 * len(flat) + (1 << 20)
    return _assemble(joins, system, automaton, pi, flat, initial_flat, dense_map)


def _assemble(joins: _Joins, system: WeightedTS, automaton: Buchi, pi: Formula, flat: np.ndarray,
              initial_flat: np.ndarray, dense_map: bool) -> Product:
    """Number the reachable flat ids ``flat`` (sorted) and write their edges (module docstring, pass 2)."""
    k, nq, n = joins.k, system.num_states, len(flat)
    system_of: np.ndarray = (flat // k).astype(np.int32 if nq < 2**31 else np.int64) if k else flat
    buchi_of = (flat % k).astype(np.int32) if k else flat.astype(np.int32)
    index_dtype = np.int32 if n < 2**31 else np.int64
    # the row pointer is the prefix sum of deg_T(q) · |δ(s, L(q))|, computed in place
    indptr = np.zeros(n + 1, dtype=np.int64)
    step = max(1, CHUNK_EDGES // 4)
    for lo in range(0, n, step):
        indptr[lo + 1:lo + step + 1] = joins.degrees(system_of[lo:lo + step], buchi_of[lo:lo + step])
    np.cumsum(indptr, out=indptr)
    m = int(indptr[-1])
    number: Any = None
    if dense_map:
        number = np.zeros(nq * k, dtype=index_dtype)
        number[flat] = np.arange(n, dtype=index_dtype)
    indices = np.empty(m, dtype=index_dtype)
    weight_index = np.empty(m, dtype=joins.w_index.dtype)
    for lo, hi in _chunks(indptr[1:]):
        dst, w = joins.targets(flat[lo:hi].astype(np.int64), weights=True)
        at = slice(int(indptr[lo]), int(indptr[hi]))
        # (dst in flat's dtype: searchsorted would otherwise copy all of flat to a common one)
        indices[at] = number[dst] if number is not None else np.searchsorted(flat, dst.astype(flat.dtype))
        weight_index[at] = w
    del number
    acc = np.zeros(k, dtype=bool)
    acc[list(automaton.accepting)] = True
    pi_cls = np.array([evaluate(pi, letter) for letter in joins.letters], dtype=bool)
    return Product(
        system=system_of,
        buchi=buchi_of,
        indptr=indptr,
        indices=indices,
        weight_index=weight_index,
        weight_table=joins.w_table,
        initial=np.searchsorted(flat, initial_flat).astype(np.int64),
        accepting=acc[buchi_of],
        pi=pi_cls[joins.cls[system_of]],
        full_size=nq * k,
    )
