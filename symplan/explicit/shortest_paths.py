"""Compute S-to-S segment costs and paths on the product with Dijkstra (scipy.sparse.csgraph).

A *segment* is a path ``s = v0 → v1 → … → vk = t`` (k ≥ 1) between S-states whose interior
``v1 … v(k-1)`` avoids S. Two costs per ordered pair of S-states (``s = t`` allowed):

- ``d0(s, t)``: the minimum weight of a segment from s to t;
- ``d1(s, t)``: the minimum weight of a segment from s to t that *meets F*, i.e. some
  ``vi`` with ``0 ≤ i ≤ k`` is accepting — an interior F-state, or ``s ∈ F``, or ``t ∈ F``.
  (Endpoints count: they lie on the cycle, so their F-visit is the cycle's.)

Both come out of one forward Dijkstra per S-state on the *segment graph*, the product with
(a) every vertex doubled into layers ``ℓ ∈ {0, 1}`` = "F not yet / already met", an edge into
an F-state landing in layer 1, and (b) every S-state split into a source copy (its own layer
nodes, used only as the start) and a sink copy per layer (incoming edges only), so a search
stops at the first S-state it meets. ``d0 = min(sink0, sink1)`` and ``d1 = sink1``.

This is Alg. 1 steps 1 and 4 in one pass: the paper's F→S / S→F tables followed by a minimum
over F are exactly the layer-1 distances, computed without the ``n_S · n_F · n_S`` join (the
join is quadratic in n_S per F-state when segments overlap, as they do on road grids).

Distances are float64 on integer weights: exact while every path weight is below 2**53, which
``SegmentGraph`` checks once (the total weight of its edges bounds every simple path).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import dijkstra

from ..errors import ResourceLimit
from .product import Product

__all__ = ["SegmentGraph", "Segments", "shortest_path_tree", "path_to"]

_EXACT = 2.0**53


class Segments:
    """Finite segment costs as COO triples over S-indices: ``d0 = (a0, b0, c0)``, ``d1 = (a1, b1, c1)``."""

    __slots__ = ("a0", "b0", "c0", "a1", "b1", "c1")

    def __init__(self, a0, b0, c0, a1, b1, c1):
        self.a0, self.b0, self.c0 = a0, b0, c0
        self.a1, self.b1, self.c1 = a1, b1, c1


class SegmentGraph:
    """The layered, S-split product graph of the module docstring, as a scipy CSR matrix."""

    def __init__(self, product: Product):
        n = product.num_vertices
        self.n = n
        self.s_vertices = np.flatnonzero(product.pi).astype(np.int64)
        self.ns = len(self.s_vertices)
        s_index = np.full(n, -1, dtype=np.int64)
        s_index[self.s_vertices] = np.arange(self.ns)
        self.s_index = s_index
        acc = product.accepting
        src = product.edge_sources()
        dst = product.indices
        w = product.weights
        rows, cols, vals = [], [], []
        for layer in (0, 1):
            # layer-0 copies of F-states are never entered (entering F lands in layer 1)
            keep = ~acc[src] if layer == 0 else np.ones(len(src), dtype=bool)
            u, v, wt = src[keep], dst[keep], w[keep]
            to_layer = np.where(acc[v], 1, layer)
            target = np.where(s_index[v] >= 0, 2 * n + 2 * s_index[v] + to_layer, 2 * v + to_layer)
            rows.append(2 * u + layer)
            cols.append(target)
            vals.append(wt)
        rows_a, cols_a = np.concatenate(rows), np.concatenate(cols)
        vals_a = np.concatenate(vals).astype(np.float64)
        self.size = 2 * n + 2 * self.ns
        self.bound = float(vals_a.sum()) if len(vals_a) else 0.0
        if self.bound >= _EXACT:
            raise ResourceLimit(
                f"explicit engine: total product weight {self.bound:.3g} exceeds 2**53; "
                "float64 distances would not be exact"
            )
        self.matrix = sp.csr_matrix((vals_a, (rows_a, cols_a)), shape=(self.size, self.size))
        self.matrix.sort_indices()
        self.source_node = 2 * self.s_vertices + acc[self.s_vertices].astype(np.int64)
        self.sink0 = 2 * n + 2 * np.arange(self.ns, dtype=np.int64)
        self.sink1 = self.sink0 + 1

    def vertex_of(self, node: int) -> int:
        """Return the product vertex a segment-graph node stands for."""
        if node < 2 * self.n:
            return node // 2
        return int(self.s_vertices[(node - 2 * self.n) // 2])

    def segments(self, limit: float = np.inf, chunk_bytes: int = 1 << 28) -> Segments:
        """Return all finite ``d0``/``d1`` costs ≤ ``limit`` (larger ones may be missing).

        One Dijkstra per S-state, ``chunk_bytes`` of dense distance rows at a time.
        """
        chunk = max(1, int(chunk_bytes // (8 * max(self.size, 1))))
        parts = []
        cols = np.concatenate([self.sink0, self.sink1])
        for lo in range(0, self.ns, chunk):
            idx = self.source_node[lo : lo + chunk]
            dist = dijkstra(self.matrix, directed=True, indices=idx, limit=limit)
            sub = dist[:, cols]
            parts.append((lo, sub[:, : self.ns], sub[:, self.ns :]))
        a0, b0, c0, a1, b1, c1 = ([] for _ in range(6))
        for lo, s0, s1 in parts:
            both = np.minimum(s0, s1)
            i, j = np.nonzero(np.isfinite(both))
            a0.append(i + lo), b0.append(j), c0.append(both[i, j])
            i, j = np.nonzero(np.isfinite(s1))
            a1.append(i + lo), b1.append(j), c1.append(s1[i, j])
        empty = [np.zeros(0)]

        def cat(xs, dtype):
            return np.concatenate(xs or empty).astype(dtype)

        return Segments(
            cat(a0, np.int64), cat(b0, np.int64), cat(c0, np.int64),
            cat(a1, np.int64), cat(b1, np.int64), cat(c1, np.int64),
        )


def shortest_path_tree(matrix, sources, limit: float = np.inf) -> tuple[np.ndarray, np.ndarray]:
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
