"""One bounded, multi-seed segment search over a CSR graph of product vertices, vectorized per cost bucket.

The decision procedure (``fixpoint``) asks, for a set of S-states, which S-states have a segment
of cost ≤ τ into it (backward), and its witness asks for a concrete minimum segment out of one
S-state (forward). Both are the same search:

- *seeds* are expanded at cost 0 but not settled (a segment may return to its own start);
- a vertex in the *stop* set (S) reached by an edge is a *hit*, recorded with its cost and not
  expanded (a segment ends at the first S-state it meets);
- every other vertex is a label ``2v + f``, ``f`` the "F seen" flag (an accepting vertex on the
  segment so far, endpoints included; ``accepting=None`` tracks no flag: ``f`` is always 0);
- costs above ``bound`` are dropped.

Weights are integers ≥ 1, so with buckets ``[k·w, (k+1)·w)`` (``w`` the least weight) no label
in a bucket can improve another of the same bucket: a whole bucket settles at once, a few numpy
operations over every label in it (Dial's buckets, widened to the least weight). The best cost
of every label persists between ``run`` calls, so seeding more targets later (the reachability
rounds of ``fixpoint``) only re-expands the labels whose cost improves — a shortest-path search
from new sources, pruned by the old distances, is exact for the union of the sources.
"""

from __future__ import annotations

import heapq

import numpy as np

from .arrays import expand_rows

__all__ = ["Csr", "Dial", "INF"]

#: "not reached" for a cost; every cost this search meets is below it (``fixpoint`` checks the bound)
INF = 2**62


class Csr:
    """Adjacency of product vertices: ``indptr`` (n + 1), neighbour ``nbr`` per edge, and edge ``e``'s
    weight ``table[index[e]]`` (the product's own one-byte-or-so classes: no weight array per edge).

    ``least`` is the least weight (≥ 1), the width of a cost bucket.
    """

    __slots__ = ("indptr", "deg", "nbr", "index", "table", "n", "least")

    def __init__(self, indptr: np.ndarray, nbr: np.ndarray, index: np.ndarray, table: np.ndarray) -> None:
        self.indptr, self.nbr, self.index, self.table = indptr, nbr, index, table
        self.deg = np.diff(indptr)
        self.n = len(indptr) - 1
        self.least = max(1, int(table[0])) if len(table) else 1


class Dial:
    """The search of the module docstring; ``hits`` holds, per stop index and flag, the least cost found."""

    def __init__(self, graph: Csr, stop_index: np.ndarray, num_stops: int, accepting: np.ndarray | None,
                 bound: int, keep_pred: bool = False, stamp: np.ndarray | None = None,
                 best: np.ndarray | None = None) -> None:
        self.g, self.stop_index, self.acc, self.bound = graph, stop_index, accepting, int(bound)
        self.keep_pred = keep_pred
        # ``best`` may be a caller's array of INF, shared by many small searches (``release``)
        self.best = np.full(2 * graph.n, INF, dtype=np.int64) if best is None else best
        self.written: list[np.ndarray] | None = None if best is None else []  # labels to reset
        # scratch for deduplication, any content: a caller may share one between searches
        self.stamp = np.empty(2 * graph.n, dtype=np.int32) if stamp is None else stamp
        self.hits = np.full(2 * num_stops, INF, dtype=np.int64)
        self.pending: dict[int, list[tuple[np.ndarray, np.ndarray | None, np.ndarray | None]]] = {}
        self.heap: list[int] = []
        # (labels, parent labels) settled, and (hit keys, parents, costs): only with keep_pred
        self.settled: list[tuple[np.ndarray, np.ndarray]] = []
        self.hit_log: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        self.steps = 0  # buckets settled, over every run (statistics)

    # -- the search ---------------------------------------------------------------------------
    def seed(self, vertices: np.ndarray) -> None:
        """Expand ``vertices`` at cost 0 (flag: their own acceptance); a non-stop seed is settled at 0."""
        v = np.asarray(vertices, dtype=np.int64)
        if not len(v):
            return
        f = self.acc[v].astype(np.int64) if self.acc is not None else np.zeros(len(v), dtype=np.int64)
        labels = 2 * v + f
        free = self.stop_index[v] < 0
        if free.any():
            self.best[labels[free]] = 0
            if self.written is not None:
                self.written.append(labels[free])
            if self.keep_pred:
                self.settled.append((labels[free], np.full(int(free.sum()), -1, dtype=np.int64)))
        self._expand(labels, np.zeros(len(v), dtype=np.int64))

    def run(self, nearest: bool = False) -> None:
        """Settle every label of cost ≤ ``bound`` that the seeds so far lead to.

        ``nearest``: stop once the cheapest hit is known (every later one costs more than the
        bucket being settled, and that bucket's own hits cost more than it).
        """
        width = self.g.least
        while self.heap:
            if nearest and int(self.hits.min()) <= self.heap[0] * width:
                return
            key = heapq.heappop(self.heap)
            chunks = self.pending.pop(key)
            labels = chunks[0][0] if len(chunks) == 1 else np.concatenate([c[0] for c in chunks])
            # a bucket of width 1 has one cost, its key
            costs = (np.full(len(labels), key, dtype=np.int64) if width == 1
                     else np.concatenate([c[1] for c in chunks]))
            parents = np.concatenate([c[2] for c in chunks]) if self.keep_pred else None
            del chunks
            keep = costs < self.best[labels]
            labels, costs = labels[keep], costs[keep]
            parents = parents[keep] if parents is not None else None
            if width > 1 and len(labels):  # the cheapest entry of each label
                np.minimum.at(self.best, labels, costs)
                if self.written is not None:
                    self.written.append(labels)
                keep = costs == self.best[labels]
                labels, costs = labels[keep], costs[keep]
                parents = parents[keep] if parents is not None else None
            # one entry per label: the position written last wins, the others drop (no sort)
            self.stamp[labels] = np.arange(len(labels), dtype=np.int32)
            keep = self.stamp[labels] == np.arange(len(labels), dtype=np.int32)
            labels, costs = labels[keep], costs[keep]
            parents = parents[keep] if parents is not None else None
            if self.acc is not None and len(labels):
                # a flag-1 label no more costly dominates its flag-0 twin (also one of this bucket)
                one = (labels & 1) == 1
                self.best[labels[one]] = costs[one]
                if self.written is not None:
                    self.written.append(labels[one])
                keep = one | (costs < self.best[labels | 1])
                labels, costs = labels[keep], costs[keep]
                parents = parents[keep] if parents is not None else None
            if not len(labels):
                continue
            self.best[labels] = costs
            if self.written is not None:
                self.written.append(labels)
            self.steps += 1
            if parents is not None:
                self.settled.append((labels, parents))
            self._expand(labels, costs)

    def _expand(self, labels: np.ndarray, costs: np.ndarray) -> None:
        g = self.g
        v = labels >> 1
        rows, e = expand_rows(g.indptr[v], g.deg[v])
        nc = costs[rows] + g.table[g.index[e]]
        keep = nc <= self.bound
        if not keep.all():
            rows, e, nc = rows[keep], e[keep], nc[keep]
        u = g.nbr[e]
        from_label = labels[rows]
        nf = from_label & 1
        if self.acc is not None:
            nf |= self.acc[u]
        si = self.stop_index[u]
        hit = si >= 0
        if hit.any():
            keys = 2 * si[hit].astype(np.int64) + nf[hit]
            np.minimum.at(self.hits, keys, nc[hit])
            if self.keep_pred:
                self.hit_log.append((keys, from_label[hit], nc[hit]))
            free = ~hit
            u, nf, nc, from_label = u[free], nf[free], nc[free], from_label[free]
        if not len(nc):
            return
        new = 2 * u.astype(np.int64) + nf
        par = from_label if self.keep_pred else None
        lo, hi = int(nc.min()), int(nc.max())
        least = g.least
        groups: list[tuple[int, np.ndarray | slice]]
        if hi // least == lo // least:
            groups = [(lo // least, slice(None))]
        elif hi - lo < 16 and least == 1:  # few costs (road grids): one mask each, no sort
            groups = [(c, nc == c) for c in range(lo, hi + 1)]
        else:
            bucket = nc // least
            order = np.argsort(bucket, kind="stable")
            bucket, new, nc = bucket[order], new[order], nc[order]
            par = par[order] if par is not None else None
            cut = np.flatnonzero(np.diff(bucket)) + 1
            starts = np.concatenate([[0], cut])
            ends = np.concatenate([cut, [len(bucket)]])
            groups = [(int(bucket[a]), slice(int(a), int(b))) for a, b in zip(starts, ends)]
        for key, part in groups:
            part_labels = new[part]
            if not len(part_labels):
                continue
            # a bucket of width 1 has one cost, its key: no costs kept
            chunk = (part_labels, nc[part] if least > 1 else None, par[part] if par is not None else None)
            slot = self.pending.get(key)
            if slot is None:
                self.pending[key] = [chunk]
                heapq.heappush(self.heap, key)
            else:
                slot.append(chunk)

    def release(self) -> None:
        """Reset every entry this search wrote in a shared ``best`` to INF, for the next search."""
        for labels in self.written or ():
            self.best[labels] = INF
        self.written = []

    # -- answers ------------------------------------------------------------------------------
    def hit_cost(self, through_f: bool) -> np.ndarray:
        """Per stop index, the least cost of a hit (through F only, or either flag); ``INF`` if none."""
        if through_f:
            return self.hits[1::2]
        return np.minimum(self.hits[0::2], self.hits[1::2])

    def path_to_hit(self, stop: int, through_f: bool, stop_vertices: np.ndarray) -> list[int]:
        """Return the product vertices of a least-cost path from a seed to the hit ``stop`` (``keep_pred``)."""
        keys = [2 * stop + 1] if through_f else [2 * stop, 2 * stop + 1]
        k_all = np.concatenate([h[0] for h in self.hit_log])
        p_all = np.concatenate([h[1] for h in self.hit_log])
        c_all = np.concatenate([h[2] for h in self.hit_log])
        mine = np.flatnonzero(np.isin(k_all, keys))
        at = int(mine[np.lexsort((mine, c_all[mine]))[0]])  # cheapest, then first recorded
        labels = np.concatenate([s[0] for s in self.settled]) if self.settled else np.zeros(0, dtype=np.int64)
        parents = np.concatenate([s[1] for s in self.settled]) if self.settled else np.zeros(0, dtype=np.int64)
        # the last settling of a label is its final one (costs only improve)
        order = np.argsort(labels, kind="stable")
        labels, parents = labels[order], parents[order]
        last = np.ones(len(labels), dtype=bool)
        np.not_equal(labels[1:], labels[:-1], out=last[:-1])
        labels, parents = labels[last], parents[last]
        chain: list[int] = []
        node = int(p_all[at])
        while True:
            chain.append(node)
            i = int(np.searchsorted(labels, node))
            if i >= len(labels) or labels[i] != node:  # a seed: expanded, never settled
                break
            parent = int(parents[i])
            if parent < 0:
                break
            node = parent
        chain.reverse()
        out = [x >> 1 for x in chain]
        return out + [int(stop_vertices[stop])]
