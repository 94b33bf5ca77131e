"""The bottleneck by bisection over τ, one greatest fixpoint per probe, without a table of segments.

For a candidate τ let H_τ be the S-graph of ``optimal_run`` (segments of cost ≤ τ; an *F-edge*
is a segment ≤ τ that meets F). Its fair part is

    W(τ) = νZ. μY. (PreF_τ(Z) ∪ Pre_τ(Y)) ∩ Z,

the S-states from which a sequence of segments ≤ τ passes F infinitely often. ``Pre_τ(Y)`` (the
S-states with a segment ≤ τ into Y) and ``PreF_τ(Z)`` (... with one that meets F) are one
backward multi-target search each (``dial``), over the product's arrays: no per-source state.
The inner μY runs in rounds — each round seeds the states that joined in the last one, and the
search keeps its distances, so a round only re-expands what improves — and the round in which
a state joins is its *rank*: a state of rank r > 0 has a segment ≤ τ to a state of rank < r, one
of rank 0 an F-edge into W(τ).

The three cost modes, as in ``optimal_run``'s docstring (Start = the first π-visits):

    suffix  C* = min{τ : W(τ) ≠ ∅}            (every product state is reachable)
    run     b* = min{b : Start ∩ W(b) ≠ ∅}
    lex     τ* as for suffix, then min{b ≥ τ* : Start ∩ μY. (W(τ*) ∪ Pre_b(Y)) ≠ ∅}

each monotone in its parameter, so the least one is found over the integers: doubling from
the least F-segment (one search: every fair cycle has one; or from τ*), then bisection, never
beyond ``upper`` (a minimum segment is a simple path: at most |V| vertices of at most the
largest weight). A probe below a holding τ starts its
ν-iteration from W(τ) (W is monotone in τ).

Witness: from a state of W(τ), follow rank-decreasing segments and, at rank 0, an F-edge into
W(τ), each found by one forward search from that state alone (bounded by τ); the walk repeats a
state within |W(τ)| steps, and the loop between the two visits contains an F-edge (ranks only
decrease between F-edges). Only the states on this walk are ever searched from.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import Infeasible, ResourceLimit
from .dial import INF, Csr, Dial, Labels, stop_codes
from .product import Product

__all__ = ["FixpointSearch", "Fair", "Walk"]

#: Failed probes after which ``least`` asks ``feasible`` (whether any fair cycle exists) before
#: doubling further: an instance without one would otherwise double up to ``upper``, and one
#: whose probes hold early never pays for the check.
FEASIBLE_AFTER = 3


@dataclass
class Fair:
    """W(τ) as a mask over S-indices, with the rank of each of its states (-1 outside)."""

    tau: int
    w: np.ndarray
    rank: np.ndarray


@dataclass
class Walk:
    """A plan on S-states: ``lead`` segments (product vertices each, S-state to S-state) then ``cycle`` ones.

    ``lead_cost`` and ``cycle_cost`` are the largest segment costs of each part (0 when empty).
    """

    lead: list[list[int]]
    cycle: list[list[int]]
    lead_cost: int
    cycle_cost: int


_NARROW_INF = np.iinfo(np.int32).max


def _narrow(hits: np.ndarray, bound: int) -> np.ndarray:
    """Hit costs ≤ ``bound`` (else ``INF``) as int32 when ``bound`` fits (sentinel 2**31 - 1): half the cache."""
    if bound >= _NARROW_INF:
        return hits
    return np.where(hits > bound, _NARROW_INF, hits).astype(np.int32)


def _widen(hits: np.ndarray) -> np.ndarray:
    """Undo ``_narrow``: int64 hit costs, ``INF`` where none."""
    if hits.dtype == np.int64:
        return hits
    return np.where(hits == _NARROW_INF, INF, hits.astype(np.int64))


class FixpointSearch:
    """The product's forward and backward adjacency, the S-states, and the searches over them."""

    def __init__(self, prod: Product, max_steps: int = 10_000_000,
                 feasible: Callable[[], bool] | None = None) -> None:
        n = prod.num_vertices
        self.n = n
        self.s_vertices = np.flatnonzero(prod.pi).astype(np.int64)
        self.ns = ns = len(self.s_vertices)
        stop_index = np.full(n, -1, dtype=np.int32 if ns < 2**30 else np.int64)
        stop_index[self.s_vertices] = np.arange(ns)
        # each vertex's S-index and acceptance in one int32 (``dial.stop_codes``): one gather per edge
        self.code = stop_codes(stop_index, prod.accepting)
        del stop_index
        table = prod.weight_table
        self.most = most = int(table[-1]) if len(table) else 1
        self.forward = Csr(prod.indptr, prod.indices, prod.weight_index, table)
        self._prod = prod
        self._backward: Csr | None = None
        self.upper = max(1, n * most)  # no minimum segment is longer (a simple path)
        # the work limit: cost buckets settled over all searches (a bucket is a few numpy calls,
        # ~0.1 ms on small ones: 10⁷ is hours; grids and random graphs of 10⁵–10⁶ states settle 350–2,600)
        self.max_steps = max_steps
        self.steps = 0
        self.searches = 0
        self.probes = 0
        self.horizon = 0  # searches run at least this far (``_search``)
        self._cache: dict[tuple[bool, bytes], tuple[int, np.ndarray]] = {}
        # one array of best costs for every backward search, one after the other (each clears it),
        # and one for the witness's forward searches (each resets what it wrote)
        self._backward_labels: Labels | None = None
        self._forward_labels: Labels | None = None
        self._last_walk: tuple[tuple[Any, ...], Walk] | None = None
        # ``least`` asks it after a few failed probes: no fair cycle at all ends the doubling there
        self.feasible = feasible

    def stop_of(self, vertices: np.ndarray | int) -> np.ndarray:
        """Return the S-index of each S-state among ``vertices``."""
        return np.asarray(self.code[vertices] >> 1, dtype=np.int64)

    @property
    def backward(self) -> Csr:
        """The edges into each vertex (``Product.reverse``), built when a backward search first needs them."""
        if self._backward is None:
            self._backward = Csr(*self._prod.reverse(), self._prod.weight_table)
        return self._backward

    def _dial(self, graph: Csr, flagged: bool, bound: int, keep_pred: bool = False) -> Dial:
        self.searches += 1
        labels = self._backward_labels
        if labels is None or (labels.inf < INF and bound + self.most >= labels.inf):
            # int32 costs while the searches' bounds allow (``Labels``), int64 from the first that does not
            labels = self._backward_labels = None
            labels = self._backward_labels = Labels(self.n, bound, self.most)
        else:
            labels.clear()
        return Dial(graph, self.code, self.ns, flagged, bound, keep_pred, labels=labels)

    def _count(self, d: Dial, before: int) -> None:
        self.steps += d.steps - before
        if self.steps > self.max_steps:
            raise ResourceLimit(f"explicit engine: the fixpoint searches passed {self.max_steps} cost buckets")

    # -- the decision procedure -----------------------------------------------------------
    def _search(self, targets: np.ndarray, tau: int, flagged: bool) -> np.ndarray:
        """Return the hit costs (``Dial.hits``) of a backward search from ``targets``, valid up to τ.

        Probes ask the same question again at other τ: the first outer iteration of every probe
        that starts from all S-states, or from the same warm start, searches from the same
        targets. A search bounded by B answers every τ ≤ B exactly (costs ≤ τ are a prefix of
        costs ≤ B), so the last few are kept (their hit costs only, 2·|S| integers each) and run
        up to ``horizon`` (the top of the bisection interval) when that is further.
        """
        key = (flagged, targets.tobytes())
        known = self._cache.get(key)
        if known is not None and known[0] >= tau:
            return _widen(known[1])
        bound = max(tau, self.horizon)
        d = self._dial(self.backward, flagged, bound)
        d.seed(self.s_vertices[targets])
        d.run()
        self._count(d, 0)
        self._cache[key] = (bound, _narrow(d.hits, bound))
        # the oldest go first: at most 8, and beyond two at most 4 bytes per product state in all
        while len(self._cache) > 8 or (len(self._cache) > 2 and sum(h.nbytes for _, h in self._cache.values())
                                       > 4 * self.n):
            del self._cache[next(iter(self._cache))]
        return d.hits

    def end_search(self) -> None:
        """Drop what only the decision procedure uses (the backward graph, its label array, the cache):
        the witness's forward searches then run beside the product alone."""
        self._backward = None
        self._backward_labels = None
        self._cache = {}

    def release_forward(self) -> None:
        """Drop the forward searches' label array until the next forward search (probes run between)."""
        self._forward_labels = None

    def least_f_segment(self) -> int:
        """Return the least cost of a segment that meets F (every fair cycle has one): a lower bound."""
        if not self.ns:
            raise Infeasible()
        every = np.ones(self.ns, dtype=bool)
        # first within what int32 costs hold (every segment of road grids and most systems), then,
        # only if none is found there, up to ``upper``
        narrow = np.iinfo(np.int32).max - 1 - self.most
        cost = INF
        for bound in ([narrow] if 0 < narrow < self.upper else []) + [self.upper]:
            cost = int(self._search(every, bound, True)[1::2].min())
            if cost <= bound:
                break
        if cost >= INF:
            raise Infeasible()
        return cost

    def reach(self, seeds: np.ndarray, within: np.ndarray, tau: int,
              stop_at: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Return μY. seeds ∪ (Pre_τ(Y) ∩ within) as a mask and each state's round (-1 outside).

        ``stop_at`` (a mask): return as soon as one of its states has joined (the probe's answer
        is known then; its ranks are exact as far as they go). The first round (from ``seeds``)
        may come from ``_search``'s cache; later ones are one resumed search.
        """
        rank = np.full(self.ns, -1, dtype=np.int64)
        rank[seeds] = 0
        y = seeds.copy()
        if not seeds.any():
            return y, rank
        first = self._search(seeds, tau, False)
        into = np.minimum(first[0::2], first[1::2])
        d: Dial | None = None
        r = 0
        new = seeds
        while True:
            if stop_at is not None and (y & stop_at).any():
                break
            if r > 0:
                if d is None:
                    d = self._dial(self.backward, False, tau)
                before = d.steps
                d.seed(self.s_vertices[new])
                d.run()
                self._count(d, before)
                into = np.minimum(into, d.hit_cost(False))
            r += 1
            new = within & ~y & (into <= tau)
            if not new.any():
                break
            rank[new] = r
            y |= new
        return y, rank

    def fair(self, tau: int, start: np.ndarray | None = None) -> Fair:
        """Return W(τ), iterating down from ``start`` (a superset of it; default every S-state)."""
        z = np.ones(self.ns, dtype=bool) if start is None else start.copy()
        while True:
            if not z.any():
                return Fair(tau, z, np.full(self.ns, -1, dtype=np.int64))
            f_edge = z & (self._search(z, tau, True)[1::2] <= tau)
            y, rank = self.reach(f_edge, z, tau)
            if (y == z).all():
                return Fair(tau, z, rank)
            z = y

    def least(self, holds: Callable[[int, Any], Any], lower: int,
              bound_of: Callable[[Any], int] | None = None) -> tuple[int, Any]:
        """Return (τ, data) for the least integer τ ≥ ``lower`` where ``holds(τ, warm)`` is not None.

        ``warm`` is the data of the least holding τ found so far (or None). Doubling, then
        bisection between the last failing and the first holding τ; ``Infeasible`` past ``upper``.
        ``bound_of(data)``, when given, returns the cost of a plan that the data of a holding τ
        proves (a witness walk: at most τ), which bounds the answer: bisection starts below it.
        """
        tau = max(lower, int(self.forward.least), 1)
        failed = lower - 1
        while True:
            self.probes += 1
            data = holds(tau, None)
            if data is not None:
                break
            failed = tau
            if tau >= self.upper:
                raise Infeasible()
            if self.probes == FEASIBLE_AFTER and self.feasible is not None:
                # the check's own arrays in place of the backward graph and labels (rebuilt after;
                # it is rarely asked): its peak stays that of the searches
                self._backward_labels = self._backward = None
                if not self.feasible():
                    raise Infeasible()
            tau = min(2 * tau, self.upper)
        hi, data_hi = tau, data
        if bound_of is not None and tau - failed > 1:  # (nothing to bisect: the plan cannot lower τ)
            hi = max(failed + 1, min(hi, bound_of(data)))
        self.horizon = hi
        while hi - failed > 1:
            mid = (hi + failed) // 2
            self.probes += 1
            data = holds(mid, data_hi)
            if data is None:
                failed = mid
            else:
                hi, data_hi = mid, data
        if data_hi.tau != hi:  # the bound came from a plan, not from a probe at it
            self.probes += 1
            data_hi = holds(hi, data_hi)
            if data_hi is None:
                raise RuntimeError(f"internal error: the plan of cost {hi} does not pass its own probe")
        self.horizon = 0
        return hi, data_hi

    # -- the witness ------------------------------------------------------------------------
    def _scratch(self) -> Labels:
        """The forward searches' shared best costs (a walk runs many small searches: one array for all)."""
        if self._forward_labels is None:
            self._forward_labels = Labels(self.n, self.upper, self.most)
        return self._forward_labels

    def segment(self, a: int, tau: int, targets: np.ndarray, through_f: bool) -> tuple[list[int], int]:
        """Return a least-cost segment ≤ τ from S-index ``a`` into the mask ``targets`` (meeting F if asked)."""
        self.searches += 1
        d = Dial(self.forward, self.code, self.ns, through_f, tau, keep_pred=True, labels=self._scratch())
        try:
            d.seed(self.s_vertices[a : a + 1])
            d.run()
            self._count(d, 0)
        finally:
            d.release()
        b, cost = d.cheapest_hit(targets, through_f)
        if cost > tau:
            raise RuntimeError(f"internal error: no segment ≤ {tau} from S-state {a} into its target set")
        return d.path_to_hit(b, through_f, self.s_vertices), cost

    def first_visits(self, sources: np.ndarray) -> np.ndarray:
        """Return per S-index the least cost of a path from ``sources`` whose interior avoids S (``INF``: none).

        One forward search with S as its stops (a stop ends a path); no predecessors kept.
        """
        self.searches += 1
        labels = self._scratch()
        d = Dial(self.forward, self.code, self.ns, False, self.upper, labels=labels)
        d.seed(np.asarray(sources, dtype=np.int64))
        d.run()
        self._count(d, 0)
        labels.clear()  # (a search without predecessors does not log what it wrote)
        return d.hit_cost(False)

    def lead_path(self, sources: np.ndarray, s: int, cost: int) -> list[int]:
        """Return a least-cost path from ``sources`` to S-index ``s`` whose interior avoids S, of cost
        ``cost`` (``first_visits``'): the same search bounded by it, keeping predecessors."""
        self.searches += 1
        d = Dial(self.forward, self.code, self.ns, False, cost, keep_pred=True, labels=self._scratch())
        try:
            d.seed(np.asarray(sources, dtype=np.int64))
            d.run()
            self._count(d, 0)
        finally:
            d.release()
        if d.cheapest_hit(np.arange(self.ns) == s, False)[1] != cost:
            raise RuntimeError(f"internal error: no lead of cost {cost} to S-state {s}")
        return d.path_to_hit(s, False, self.s_vertices)

    def nearest(self, sources: np.ndarray, vertices: list[int]) -> tuple[list[int], int]:
        """Return a cheapest path from ``sources`` to one of ``vertices`` (no stop at S) and its position there.

        Ties go to the earliest position in ``vertices``; a source among them is its own path.
        """
        k = len(vertices)
        at = np.asarray(vertices, dtype=np.int64)
        order = np.argsort(at[::-1], kind="stable")  # the first position of each vertex wins
        first = (k - 1 - order)[np.r_[True, np.diff(at[::-1][order]) != 0]]
        own = np.flatnonzero(np.isin(at, np.asarray(sources)))
        if len(own):
            return [int(at[own[0]])], int(own[0])
        stop = np.full(self.n, -1, dtype=self.code.dtype)
        stop[at[first]] = 2 * first
        self.searches += 1
        d = Dial(self.forward, stop, k, False, self.upper, keep_pred=True, labels=self._scratch())
        try:
            d.seed(np.asarray(sources, dtype=np.int64))
            d.run(nearest=True)
            self._count(d, 0)
        finally:
            d.release()
        j, cost = d.cheapest_hit(None, False)
        if cost >= INF:
            raise RuntimeError("internal error: the cycle is not reachable from the initial states")
        return d.path_to_hit(j, False, at), j

    def walk(self, a: int, fair: Fair, lead_in: Fair | None = None, lead_tau: int = 0) -> Walk:
        """Walk from S-index ``a`` as the module docstring says, into a cycle of ``fair``.

        With ``lead_in`` (ranks towards W(τ*) in H_b, ``lead_tau`` = b), first descend its ranks
        to a state of ``fair.w``, by segments ≤ b. The last walk is remembered: the plan's walk is
        often the one that bounded the bisection (the same start in the same W(τ)), hundreds of
        segment searches on dense lots.
        """
        key = (a, fair, lead_in, lead_tau)
        if self._last_walk is not None:
            a0, fair0, lead_in0, tau0 = self._last_walk[0]
            if a0 == a and fair0 is fair and lead_in0 is lead_in and tau0 == lead_tau:
                return self._last_walk[1]
        walk = self._walk(a, fair, lead_in, lead_tau)
        self._last_walk = (key, walk)
        return walk

    def _walk(self, a: int, fair: Fair, lead_in: Fair | None, lead_tau: int) -> Walk:
        lead: list[list[int]] = []
        costs: list[int] = []
        if lead_in is not None:
            while not fair.w[a]:
                seg, c = self.segment(a, lead_tau, (lead_in.rank >= 0) & (lead_in.rank < lead_in.rank[a]), False)
                lead.append(seg)
                costs.append(c)
                a = int(self.code[seg[-1]] >> 1)
        seen: dict[int, int] = {}
        segs: list[list[int]] = []
        while a not in seen:
            seen[a] = len(lead) + len(segs)
            r = int(fair.rank[a])
            if r == 0:
                seg, c = self.segment(a, fair.tau, fair.w, True)
            else:
                seg, c = self.segment(a, fair.tau, (fair.rank >= 0) & (fair.rank < r), False)
            segs.append(seg)
            costs.append(c)
            a = int(self.code[seg[-1]] >> 1)
        k = seen[a]
        every = lead + segs
        return Walk(every[:k], every[k:], max(costs[:k], default=0), max(costs[k:]))
