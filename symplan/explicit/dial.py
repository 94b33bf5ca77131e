"""One bounded, multi-seed segment search over a CSR graph of product vertices, vectorized per cost bucket.

The decision procedure (``fixpoint``) asks, for a set of S-states, which S-states have a segment
of cost ≤ τ into it (backward), and its witness asks for a concrete minimum segment out of one
S-state (forward). Both are the same search:

- *seeds* are expanded at cost 0 but not settled (a segment may return to its own start);
- a vertex in the *stop* set (S) reached by an edge is a *hit*, recorded with its cost and not
  expanded (a segment ends at the first S-state it meets);
- every other vertex is a label ``2v + f``, ``f`` the "F seen" flag (an accepting vertex on the
  segment so far, endpoints included; an unflagged search tracks no flag: ``f`` is always 0);
- costs above ``bound`` are dropped.

Weights are integers ≥ 1, so with buckets ``[k·w, (k+1)·w)`` (``w`` the least weight) no label
in a bucket can improve another of the same bucket: a whole bucket settles at once, a few numpy
operations over every label in it (Dial's buckets, widened to the least weight). The best cost
of every label persists between ``run`` calls, so seeding more targets later (the reachability
rounds of ``fixpoint``) only re-expands the labels whose cost improves — a shortest-path search
from new sources, pruned by the old distances, is exact for the union of the sources.

Memory and speed (these searches are most of the explicit engine's time and, beside the product,
its memory): one array of best costs over the 2|V| labels, int32 while every cost the search can
meet fits (a caller may share one between searches: ``Labels``), and nothing else per label — a
bucket's duplicates are found by writing each entry's position into ``best`` itself, then
restoring the cost. Each vertex's stop index and acceptance are one int32 *code* (``stop_codes``),
one gather per edge. A bucket of width 1 holds no costs (its key is its cost) and sends its edges
to later buckets by weight class (the product's one-byte classes), not by a cost per edge. Where
the order of the entries cannot matter (no predecessors kept: the answer is costs only), a
bucket's edges are listed slot by slot (the j-th edge of every vertex with more than j) instead
of row by row, and a large bucket is expanded a slice at a time.
"""

from __future__ import annotations

import heapq
from typing import Any

import numpy as np

from .arrays import expand_rows

__all__ = ["Csr", "Dial", "Labels", "INF", "stop_codes"]

#: "not reached" for a hit cost; every cost this search meets is below it (``fixpoint`` checks the bound)
INF = 2**62
#: Labels expanded at once: a bigger bucket is expanded a slice at a time, so its per-edge
#: temporaries (~30 bytes per edge) stay near 6 MB however large the bucket.
CHUNK_LABELS = 1 << 16
#: Out-degree up to which edges are listed slot by slot (one pass per slot) instead of by ``np.repeat``.
SLOTS = 8
#: Weight classes up to which a width-1 bucket's edges are split by one mask per class.
CLASS_MASKS = 16
#: int32 best costs where every cost a search meets fits (False: always int64; tests compare both).
NARROW_COSTS = True


class Csr:
    """Adjacency of product vertices: ``indptr`` (n + 1), neighbour ``nbr`` per edge, and edge ``e``'s
    weight ``table[index[e]]`` (the product's own one-byte-or-so classes: no weight array per edge).

    ``least`` is the least weight (≥ 1), the width of a cost bucket; ``deg`` the out-degrees in
    the narrowest unsigned dtype (one byte on product graphs).
    """

    __slots__ = ("indptr", "deg", "nbr", "index", "table", "n", "least", "max_deg", "weights")

    def __init__(self, indptr: np.ndarray, nbr: np.ndarray, index: np.ndarray, table: np.ndarray) -> None:
        self.indptr, self.nbr, self.index, self.table = indptr, nbr, index, table
        self.n = len(indptr) - 1
        deg = np.diff(indptr)
        self.max_deg = int(deg.max()) if self.n else 0
        self.deg = deg.astype(_unsigned(self.max_deg))
        del deg
        self.weights = [int(w) for w in table.tolist()]
        self.least = max(1, self.weights[0]) if self.weights else 1


def _unsigned(most: int) -> type[np.unsignedinteger]:
    for dtype in (np.uint8, np.uint16, np.uint32):
        if most <= np.iinfo(dtype).max:
            return dtype
    return np.uint64


def stop_codes(stop_index: np.ndarray, accepting: np.ndarray | None) -> np.ndarray:
    """Return each vertex's code: ``2·i + a`` for stop ``i`` (``a`` its acceptance), else ``-1 - a``.

    int32 while the stops fit, int64 beyond. ``accepting=None``: ``a`` is 0 everywhere.
    """
    dtype: Any = np.int32 if len(stop_index) < 2**30 else np.int64
    a = np.zeros(len(stop_index), dtype=dtype) if accepting is None else accepting.astype(dtype)
    stop = stop_index >= 0
    return np.where(stop, 2 * stop_index.astype(dtype) + a, -1 - a).astype(dtype)


class Labels:
    """The best cost of every label ``2v + f`` of an ``n``-vertex graph: an array callers may share.

    int32 (sentinel 2**31 - 1) when ``bound + most`` stays below it — costs are then at most
    ``bound`` and every sum formed is at most ``bound + most`` — else int64 (sentinel ``INF``).
    ``clear()`` resets it; ``Dial.release`` resets only what one search wrote.
    """

    def __init__(self, n: int, bound: int, most: int) -> None:
        narrow = NARROW_COSTS and bound + most < np.iinfo(np.int32).max
        self.dtype: Any = np.int32 if narrow else np.int64
        self.inf = int(np.iinfo(np.int32).max) if narrow else INF
        self.best = np.full(2 * n, self.inf, dtype=self.dtype)
        self.label_dtype: Any = np.int32 if 2 * n < 2**31 else np.int64
        self.owner = 0  # the number of the search writing into it now (``Dial.run`` checks)
        self._parent: np.ndarray | None = None

    @property
    def parent(self) -> np.ndarray:
        """The parent label of every label settled by a search that keeps predecessors (-1: a seed).

        Entries are written as labels are settled or seeded, never reset: a path is read only
        through labels its own search wrote (allocated on first use, as ``best``'s twin).
        """
        if self._parent is None:
            self._parent = np.empty(len(self.best), dtype=self.label_dtype)
        return self._parent

    def clear(self) -> None:
        self.best.fill(self.inf)


class Dial:
    """The search of the module docstring; ``hits`` holds, per stop index and flag, the least cost found.

    ``code``: ``stop_codes`` of the stop set (with acceptance when ``flagged``); ``num_stops``
    the stops it numbers. ``labels``: a shared ``Labels`` covering ``bound`` (this search writes
    into it; call ``release`` or ``labels.clear()`` before the next one), or None for an own one.
    """

    def __init__(self, graph: Csr, code: np.ndarray, num_stops: int, flagged: bool, bound: int,
                 keep_pred: bool = False, labels: Labels | None = None) -> None:
        self.g, self.code, self.flagged, self.bound = graph, code, flagged, int(bound)
        most = graph.weights[-1] if graph.weights else 1
        if labels is None:
            labels = Labels(graph.n, self.bound, most)
        elif labels.inf != INF and self.bound + most >= labels.inf:
            raise ValueError(f"internal error: a label array of int32 costs cannot hold a search bounded by {bound}")
        self.labels = labels
        labels.owner += 1
        self.number = labels.owner
        self.best = labels.best
        self.inf = labels.inf
        self.ldtype = labels.label_dtype
        self.keep_pred = keep_pred
        self.written: list[np.ndarray] = []  # labels whose best cost this search wrote (``release``)
        # per stop and flag the least hit cost; a search keeping predecessors logs its hits instead
        # (the witness runs hundreds of small searches: nothing of the size of S per search)
        self.hits = np.full(2 * num_stops, INF, dtype=np.int64) if not keep_pred else np.zeros(0, dtype=np.int64)
        self.least_hit = INF
        self.pending: dict[int, list[tuple[np.ndarray, np.ndarray | None, np.ndarray | None]]] = {}
        self.heap: list[int] = []
        # (hit keys, parents, costs): only with keep_pred, whose parents go to ``labels.parent``
        self.parent = labels.parent if keep_pred else None
        self.hit_log: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        self.steps = 0  # buckets settled, over every run (statistics)
        self._track = keep_pred  # only the small witness searches reset what they wrote

    # -- the search ---------------------------------------------------------------------------
    def seed(self, vertices: np.ndarray) -> None:
        """Expand ``vertices`` at cost 0 (flag: their own acceptance); a non-stop seed is settled at 0."""
        v = np.asarray(vertices, dtype=self.ldtype)
        if not len(v):
            return
        code = self.code[v]
        stop = code >= 0
        f = np.where(stop, code & 1, code == -2).astype(self.ldtype) if self.flagged else 0
        labels = 2 * v + f
        free = labels[~stop]
        if len(free):
            self.best[free] = 0
            if self._track:
                self.written.append(free)
        if self.parent is not None:
            self.parent[labels] = -1  # every seed, a stop too: a path ends at it
        self._expand(labels, None if self.g.least == 1 else np.zeros(len(v), dtype=self.best.dtype), 0)

    def run(self, nearest: bool = False) -> None:
        """Settle every label of cost ≤ ``bound`` that the seeds so far lead to.

        ``nearest``: stop once the cheapest hit is known (every later one costs more than the
        bucket being settled, and that bucket's own hits cost more than it).
        """
        if self.labels.owner != self.number:
            raise RuntimeError("internal error: a later search took over this search's label array")
        width = self.g.least
        best = self.best
        while self.heap:
            if nearest and self.least_hit <= self.heap[0] * width:
                return
            key = heapq.heappop(self.heap)
            chunks = self.pending.pop(key)
            labels = chunks[0][0] if len(chunks) == 1 else np.concatenate([c[0] for c in chunks])
            costs = None if width == 1 else np.concatenate([c[1] for c in chunks if c[1] is not None])
            parents = np.concatenate([c[2] for c in chunks if c[2] is not None]) if self.keep_pred else None
            del chunks
            if costs is None and not self.keep_pred:
                # width 1, order free: sorted, the gathers below walk the arrays in order and
                # the duplicates are neighbours
                labels = np.sort(labels)
                keep = best[labels] > key
                keep[1:] &= labels[1:] != labels[:-1]
                labels = labels[keep]
                best[labels] = key
            else:
                keep = best[labels] > key if costs is None else costs < best[labels]
                labels = labels[keep]
                costs = costs[keep] if costs is not None else None
                parents = parents[keep] if parents is not None else None
                if self._track:
                    self.written.append(labels)
                if costs is not None and len(labels):  # the cheapest entry of each label
                    np.minimum.at(best, labels, costs)
                    keep = costs == best[labels]
                    labels, costs = labels[keep], costs[keep]
                    parents = parents[keep] if parents is not None else None
                # one entry per label: each entry writes its position (negative) into best, the
                # position written last wins, the others drop (no sort); then best gets the cost
                position = -1 - np.arange(len(labels), dtype=best.dtype)
                best[labels] = position
                keep = best[labels] == position
                del position
                labels = labels[keep]
                costs = costs[keep] if costs is not None else None
                parents = parents[keep] if parents is not None else None
                best[labels] = key if costs is None else costs
            if self.flagged and len(labels):
                # a flag-1 label no more costly dominates its flag-0 twin (also one of this bucket)
                cost_of = key if costs is None else costs
                keep = ((labels & 1) == 1) | (cost_of < best[labels | 1])
                if not keep.all():
                    labels = labels[keep]
                    costs = costs[keep] if costs is not None else None
                    parents = parents[keep] if parents is not None else None
            if not len(labels):
                continue
            self.steps += 1
            if self.parent is not None and parents is not None:
                self.parent[labels] = parents
            self._expand(labels, costs, key)

    def _expand(self, labels: np.ndarray, costs: np.ndarray | None, key: int) -> None:
        """Push the edges out of ``labels`` (costs ``costs``, or all ``key`` when None) to their buckets."""
        if self.keep_pred or len(labels) <= CHUNK_LABELS:
            self._expand_part(labels, costs, key)
            return
        for lo in range(0, len(labels), CHUNK_LABELS):
            self._expand_part(labels[lo:lo + CHUNK_LABELS], None if costs is None else costs[lo:lo + CHUNK_LABELS], key)

    def _expand_part(self, labels: np.ndarray, costs: np.ndarray | None, key: int) -> None:
        g = self.g
        v = labels >> 1
        if self.keep_pred or g.max_deg > SLOTS:
            rows, e = expand_rows(g.indptr[v], g.deg[v].astype(np.int64))  # row by row: the order main had
        else:
            rows, e = _slots(g.indptr[v], g.deg[v])
        if not len(e):
            return
        u = g.nbr[e]
        code = self.code[u]
        from_label = labels[rows] if self.flagged or self.keep_pred else None
        new = u.astype(self.ldtype) << 1
        if self.flagged:
            assert from_label is not None
            new |= (from_label & 1) | (code == -2)
        hit = code >= 0
        if hit.any():
            w = g.table[g.index[e[hit]]]
            hc = (costs[rows[hit]] if costs is not None else key) + w
            ok = hc <= self.bound
            keys = code[hit].astype(np.int64)
            keys = keys | (from_label[hit] & 1) if self.flagged else keys & ~1  # type: ignore[index]
            keys, hc = keys[ok], hc[ok].astype(np.int64)
            if len(hc):
                self.least_hit = min(self.least_hit, int(hc.min()))
            if self.keep_pred:
                assert from_label is not None
                self.hit_log.append((keys, from_label[hit][ok], hc))
            else:
                np.minimum.at(self.hits, keys, hc)
            free = ~hit
            new, e = new[free], e[free]
            rows = rows[free] if costs is not None else rows  # (rows only serve the costs below)
            from_label = from_label[free] if self.keep_pred and from_label is not None else None
            if not len(e):
                return
        par = from_label if self.keep_pred else None  # parents in the labels' own width
        cls = g.index[e]
        del e
        least = g.least
        groups: list[tuple[int, np.ndarray | slice]]
        nc: np.ndarray | None = None
        if costs is None and len(g.weights) <= CLASS_MASKS:  # width 1: one cost per weight class
            groups = []
            for c, w in enumerate(g.weights):
                if key + w > self.bound:
                    break  # the classes are sorted by weight
                groups.append((key + w, cls == c if len(g.weights) > 1 else slice(None)))
        else:
            nc = (costs[rows] if costs is not None else key) + g.table[cls]
            keep = nc <= self.bound
            if not keep.all():
                new, nc = new[keep], nc[keep]
                par = par[keep] if par is not None else None
            if not len(nc):
                return
            bucket = nc // least
            lo, hi = int(bucket.min()), int(bucket.max())
            if lo == hi:
                groups = [(lo * least, slice(None))]
            elif hi - lo < CLASS_MASKS:  # few buckets: one mask each, no sort
                groups = [(b * least, bucket == b) for b in range(lo, hi + 1)]
            else:  # a stable sort keeps each bucket's entries in their order, as the masks do
                order = np.argsort(bucket, kind="stable")
                bucket, new, nc = bucket[order], new[order], nc[order]
                par = par[order] if par is not None else None
                cut = np.flatnonzero(np.diff(bucket)) + 1
                starts = np.concatenate([[0], cut])
                ends = np.concatenate([cut, [len(bucket)]])
                groups = [(int(bucket[a]) * least, slice(int(a), int(b))) for a, b in zip(starts, ends)]
        for bucket_cost, part in groups:
            part_labels = new[part]
            if not len(part_labels):
                continue
            bucket = bucket_cost // least
            # a bucket of width 1 has one cost, its key: no costs kept
            chunk = (part_labels, nc[part].astype(self.best.dtype) if least > 1 and nc is not None else None,
                     par[part] if par is not None else None)
            slot = self.pending.get(bucket)
            if slot is None:
                self.pending[bucket] = [chunk]
                heapq.heappush(self.heap, bucket)
            else:
                slot.append(chunk)

    def release(self) -> None:
        """Reset every entry this search wrote in a shared ``best`` (a search with ``keep_pred``) for the next one."""
        for labels in self.written:
            self.best[labels] = self.inf
        self.written = []

    # -- answers ------------------------------------------------------------------------------
    def hit_cost(self, through_f: bool) -> np.ndarray:
        """Per stop index, the least cost of a hit (through F only, or either flag); ``INF`` if none."""
        if self.keep_pred:
            raise RuntimeError("internal error: a search keeping predecessors logs its hits (cheapest_hit)")
        if through_f:
            return self.hits[1::2]
        return np.minimum(self.hits[0::2], self.hits[1::2])

    def _log(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        if not self.hit_log:
            empty = np.zeros(0, dtype=np.int64)
            return empty, empty, empty
        return tuple(np.concatenate([h[i] for h in self.hit_log]) for i in range(3))  # type: ignore[return-value]

    def cheapest_hit(self, allowed: np.ndarray | None, through_f: bool) -> tuple[int, int]:
        """Return (stop, cost): the cheapest hit of a stop in the mask ``allowed`` (any stop when None),
        through F if asked, the least stop index among equals; cost ``INF`` when none (``keep_pred``)."""
        keys, _, costs = self._log()
        stop = keys >> 1
        ok = (keys & 1) == 1 if through_f else np.ones(len(keys), dtype=bool)
        if allowed is not None:
            ok &= allowed[stop]
        if not ok.any():
            return 0, INF
        stop, costs = stop[ok], costs[ok]
        least = int(costs.min())
        return int(stop[costs == least].min()), least

    def path_to_hit(self, stop: int, through_f: bool, stop_vertices: np.ndarray) -> list[int]:
        """Return the product vertices of a least-cost path from a seed to the hit ``stop`` (``keep_pred``)."""
        assert self.parent is not None
        k_all, p_all, c_all = self._log()
        keys = [2 * stop + 1] if through_f else [2 * stop, 2 * stop + 1]
        mine = np.flatnonzero(np.isin(k_all, keys))
        at = int(mine[np.lexsort((mine, c_all[mine]))[0]])  # cheapest, then first recorded
        chain: list[int] = []
        node = int(p_all[at])
        while node >= 0:  # the last settling of a label is its final one (costs only improve)
            chain.append(node)
            node = int(self.parent[node])
        chain.reverse()
        out = [x >> 1 for x in chain]
        return out + [int(stop_vertices[stop])]


def _slots(starts: np.ndarray, counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``expand_rows`` slot by slot: the first edge of every row, then the second, ... (one pass per slot)."""
    most = int(counts.max()) if len(counts) else 0
    if most == 0:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    rows = [np.flatnonzero(counts > j) for j in range(most)]
    edges = [starts[r] + j for j, r in enumerate(rows)]
    return np.concatenate(rows), np.concatenate(edges)
