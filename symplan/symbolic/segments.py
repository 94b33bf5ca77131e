"""Minimum-cost segments between S-states, all sources at once.

A *segment* is a path from an S-state to the next S-state whose interior avoids S; its cost is
its total weight, and it is *through F* when one of its states (endpoints included) is accepting.
One forward cost-layered search (``dial.SegmentLayers``) over items (src, v, flag) — the segment's
start riding along in the ``src`` bits, never imaged; ``flag`` = "F seen" — settles, cost layer by cost layer, the
arrivals A_c(src, t, flag) at S-states t. Cost layers are popped in increasing order, each
imaged once per distinct weight: the work is (cost layers) × (weights), whatever the number of
states.

Rules that are easy to get wrong: S-states are arrivals and are not expanded;
the seeds (s, s, F(s)) are expanded at cost 0 but not settled, so a segment may return to its own
start; interior states stay inside ``region`` (the fair states: every state of an accepting run
lies there); (v, 0) is dominated once (v, 1) is settled at no higher cost.

``graph(i)`` is the segment graph of threshold ``costs[i]``: an S-state steps to every S-state it
reaches by a segment of cost ≤ that threshold (through F, for ``pre_f``).

``BoundedSegments`` is the ``seg`` procedure's segment graph: no table, no source bits; each
``pre`` is one cost-bounded backward search (``fixpoints.bounded_pre``) — low memory, more images.
"""

from __future__ import annotations

import bisect
from typing import Any

from .dial import SegmentLayers
from .fixpoints import bounded_pre
from .product import Product

__all__ = ["PairTable", "SegmentGraph", "BoundedSegments", "BoundedGraph"]


class SegmentGraph:
    """The S-states and their segments of cost ≤ τ: ``pre``, ``pre_f`` (through F) and ``post``."""

    def __init__(self, table: PairTable, edges: Any, f_edges: Any, tau: int):
        self.mgr = table.mgr
        self.layout = table.layout
        self.edges = edges  # E(src, cur)
        self.f_edges = f_edges  # EF(src, cur)
        self.tau = tau

    def _pre(self, rel: Any, y: Any) -> Any:
        lay = self.layout
        return self.mgr.let(lay.src_to_cur, self.mgr.and_exists(rel, y, lay.cur_vars))

    def pre(self, y: Any) -> Any:
        """Return the S-states with a segment (≤ τ) into ``y``."""
        return self._pre(self.edges, y)

    def pre_f(self, y: Any) -> Any:
        """Return the S-states with a segment (≤ τ) through F into ``y``."""
        return self._pre(self.f_edges, y)

    def post(self, x: Any) -> Any:
        """Return the S-states a segment (≤ τ) from ``x`` reaches."""
        lay = self.layout
        return self.mgr.and_exists(self.mgr.let(lay.cur_to_src, x), self.edges, lay.src_vars)


class PairTable:
    """The incremental multi-source segment search; ``extend_to(c)`` settles every cost ≤ c."""

    def __init__(self, product: Product, s: Any, region: Any, sources: Any = None):
        self.product = product
        self.mgr = mgr = product.mgr
        self.layout = lay = product.layout
        bdd = mgr.bdd
        self.s = s
        #: the forward cost-layered search over items (src, v, flag); it keeps the region
        self.search = SegmentLayers(product, region, forward=True)
        self.flag = self.search.flag
        self.accepting = product.accepting
        self.seeds = self.search.flag_seeds(_diagonal(bdd, lay, s if sources is None else s & sources))
        #: cost -> items first settled at that cost (for backtracking segments).
        self.layers: dict[int, Any] = {}
        #: ascending costs at which some S-state is first reached from some source.
        self.costs: list[int] = []
        self.arrivals: list[Any] = []
        self.cumulative: list[Any] = []
        self.horizon = 0
        self.layer_count = 0
        # the seeds are expanded at cost 0 but not settled: a segment may return to its start
        self.search.expand(self.seeds, 0)

    @property
    def complete(self) -> bool:
        """Tell whether every segment is known (nothing is pending)."""
        return not self.search

    @property
    def settled(self) -> Any:
        """Every item settled so far."""
        return self.search.settled

    def restrict(self, region: Any) -> None:
        """Keep the segments' interiors inside ``region`` from the next layer on.

        Exact for a region that holds every state from which a fair S-state is reachable (the fair
        states: a state reaching a fair one is fair): what it cuts leads to no fair cycle.
        """
        self.search.restrict(region)

    def extend_to(self, bound: int) -> None:
        """Settle every cost layer up to ``bound``."""
        while self.search and self.search.least() <= bound:
            self.settle_next()
        self.horizon = max(self.horizon, bound)

    def settle_next(self) -> int:
        """Settle the cheapest pending cost layer; return its work (nodes of the items it expanded × weights)."""
        mgr = self.mgr
        c, new = self.search.settle()
        self.layer_count += 1
        self.horizon = max(self.horizon, c)
        if new == mgr.false:
            return 0
        self.layers[c] = new
        arrived = new & self.s
        inner = new  # S-states are arrivals: a segment ends there (most layers reach none)
        if arrived != mgr.false:
            self.costs.append(c)
            self.arrivals.append(arrived)
            prev = self.cumulative[-1] if self.cumulative else mgr.false
            self.cumulative.append(prev | arrived)
            inner = new & ~self.s
        if inner == mgr.false:
            return 0
        self.search.expand(inner, c)
        return len(inner) * len(self.product.parts)

    def index_at_most(self, tau: int) -> int:
        """Return the index of the largest known arrival cost ≤ ``tau`` (−1 if none)."""
        return bisect.bisect_right(self.costs, tau) - 1

    def graph(self, i: int) -> SegmentGraph:
        """Return the segment graph of threshold ``costs[i]``."""
        mgr, fv = self.mgr, [self.layout.flag]
        a = self.cumulative[i]
        return SegmentGraph(self, mgr.exist(fv, a), mgr.exist(fv, a & self.flag), self.costs[i])

    def observe(self) -> None:
        """Record the size of the table's largest sets."""
        self.mgr.observe(self.settled)
        if self.cumulative:
            self.mgr.observe(self.cumulative[-1])


def _diagonal(bdd: Any, lay: Any, states: Any) -> Any:
    """Return {(src, cur) : src = cur ∈ states}, the seeds of the pair search.

    With the source bits beside their state bits the identity over every state is a chain of
    3 nodes per bit, conjoined once. With the source bits at the bottom it is exponential
    (196,605 nodes at 16 bits, 786,429 at 18), so each bit's equality is conjoined to the states
    themselves instead: 2.9× less CPU at 16 bits, 1.7× at 18 (uniform random systems of 10⁴
    and 6·10⁴ states, mission A); with interleaved bits that order is the slower one (16×).
    """
    equal = [bdd.var(a).equiv(bdd.var(b)) for a, b in zip(lay.src_vars, lay.cur_vars)]
    if lay.sources == "bottom":
        for e in equal:
            states &= e
        return states
    same = bdd.true
    for e in equal:
        same &= e
    return states & same


class BoundedGraph:
    """The segment graph of threshold ``tau`` without a table: ``pre``/``pre_f`` by bounded backward search."""

    def __init__(self, owner: BoundedSegments, tau: int):
        self.mgr = owner.product.mgr
        self.owner = owner
        self.tau = tau

    def pre(self, y: Any) -> Any:
        """Return the S-states with a segment (≤ τ) into ``y``."""
        return self.owner.search(y, self.tau)[0]

    def pre_f(self, y: Any) -> Any:
        """Return the S-states with a segment (≤ τ) through F into ``y``."""
        return self.owner.search(y, self.tau)[1]


class BoundedSegments:
    """The ``seg`` procedure's graphs over S-states, one bounded search per ``pre`` (last one cached)."""

    def __init__(self, product: Product, s: Any, region: Any):
        self.product = product
        self.mgr = product.mgr
        self.s = s
        self.region = region
        self.searches = 0
        self._last: tuple[Any, int, tuple[Any, Any]] | None = None

    def graph(self, tau: int) -> BoundedGraph:
        return BoundedGraph(self, tau)

    def search(self, y: Any, tau: int) -> tuple[Any, Any]:
        """Return (starts, starts through F) of the segments ≤ ``tau`` into ``y``; the fixpoint asks twice in a row."""
        if self._last is not None and self._last[1] == tau and self._last[0] == y:
            return self._last[2]
        self.searches += 1
        out = bounded_pre(self.product, y, tau, self.s, self.region)
        self._last = (y, tau, out)
        return out
