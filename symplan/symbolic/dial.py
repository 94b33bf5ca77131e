"""The cost-layered (Dial) search the engine's weighted searches share, written once.

The product's relation is partitioned by integer weight, so a least-cost search needs no
priority queue: ``CostLayers`` keeps, per cost, the raw images not yet settled; popping the least
cost gives a whole layer of states at once, and expanding a set at cost c images it once per
weight w into layer c + w (skipped beyond an optional bound). Three searches use it:

    PairTable       forward, all S-state sources at once (segments.py)
    bounded_pre     backward, bounded by τ, one target set (fixpoints.py)
    CheapestPaths   forward from the initial states, for the prefix (witness.py)

The first two search *segments* — items (v, flag) with flag = "F seen" — and settle a layer by
the same rules, ``SegmentLayers.settle``: interior states stay in the region; reaching an
accepting state sets the flag; (v, 0) is dominated once (v, 1) is settled at no higher cost.
"""

from __future__ import annotations

from typing import Any

__all__ = ["CostLayers", "SegmentLayers"]


class CostLayers:
    """The pending layers of a cost-layered search: cost -> raw images (``forward``: post, else pre).

    Forward, a layer's images stay over the ``nxt`` bits until the layer is popped, so a layer
    that several weights' images reach is renamed to ``cur`` once, not once per image; backward,
    the items are renamed to ``nxt`` once per expansion, not once per weight (a renaming costs
    about as much as an image on small sets: 0.9 of 4.4 s on a far-lots grid, measured).
    """

    def __init__(self, product: Any, forward: bool = True, bound: int | None = None):
        self.product = product
        self.mgr = product.mgr
        self.forward = forward
        self.bound = bound
        self.pending: dict[int, Any] = {}
        #: forward, when each edge's weight is decided by its target (``Product.arrival_weights``)
        self.arrivals = product.arrival_weights if forward else None
        #: costs expanded so far, and costs given items by ``add`` (``_expand_by_arrival``)
        self._expanded: set[int] = set()
        self._added: set[int] = set()

    def __bool__(self) -> bool:
        return bool(self.pending)

    def least(self) -> int:
        """Return the least pending cost (the queue must not be empty)."""
        return min(self.pending)

    def add(self, items: Any, cost: int) -> None:
        """Put ``items`` (over ``cur`` bits) raw into layer ``cost``."""
        self._added.add(cost)
        self._add(self.mgr.let(self.product.layout.cur_to_nxt, items) if self.forward else items, cost)

    def _add(self, raw: Any, cost: int) -> None:
        if raw != self.mgr.false:
            self.pending[cost] = self.pending[cost] | raw if cost in self.pending else raw

    def expand(self, items: Any, cost: int) -> None:
        """Image ``items`` (settled at ``cost``) once per weight into the layers cost + w (≤ the bound)."""
        mgr, lay = self.mgr, self.product.layout
        if self.arrivals is not None:
            self._expand_by_arrival(items, cost, self.arrivals)
            return
        if self.forward:
            x, over = items, lay.cur_vars
        else:
            x, over = mgr.let(lay.cur_to_nxt, items), lay.nxt_vars
        for w, r in self.product.parts.items():
            c = cost + w
            if self.bound is not None and c > self.bound:
                continue
            self._add(mgr.and_exists(x, r, over), c)

    def _expand_by_arrival(self, items: Any, cost: int, arrivals: dict[int, Any]) -> None:
        """Expand by one image through ``step``, its part inside T_w going into layer cost + w.

        Layer c + w holds nothing inside T_w but what an expansion at cost c put there, so while
        cost c is expanded for the first time (and layer c + w was given no raw items) the part
        is put in by one ``ite(T_w, image, layer)`` instead of a conjunction and a union. Far
        lots 64²–256², missions A and D: whole solves 1.17–1.28× faster than one image per
        weight (same runs).
        """
        mgr = self.mgr
        y = mgr.and_exists(items, self.product.step, self.product.layout.cur_vars)
        if y == mgr.false:
            return
        fresh = cost not in self._expanded
        self._expanded.add(cost)
        for w, into in arrivals.items():
            c = cost + w
            if self.bound is not None and c > self.bound:
                continue
            old = self.pending.get(c)
            if old is None:
                new = y & into
            elif fresh and c not in self._added:
                new = mgr.bdd.ite(into, y, old)
            else:
                new = old | (y & into)
            if new != mgr.false:
                self.pending[c] = new

    def pop(self) -> tuple[int, Any]:
        """Remove and return the least cost and its raw items (over ``cur`` bits)."""
        c = min(self.pending)
        raw = self.pending.pop(c)
        return c, self.mgr.let(self.product.layout.nxt_to_cur, raw) if self.forward else raw


class SegmentLayers(CostLayers):
    """A cost-layered search over segment items (v, flag), settled by the segment rules (module docstring).

    The region and the flag are applied once per layer when it is settled — both distribute over
    the union of the weights' images — not once per weight. Settled items and dominated ones are
    one set, ``blocked``: (v, 1) settled blocks (v, 0) and (v, 1) alike, so a layer's new items
    are its candidates outside it, and the flag-1 ones among them block their (v, 0) in the same
    layer (10 BDD operations per layer instead of 16: far lots 1.0–1.2× faster whole solves,
    64² and 256², missions A and D). The flag-1 states of a layer are one cofactor, and a layer
    that enters no accepting state (most of them) skips the flag rule after one conjunction: 7
    operations, far lots 64² 1.0–1.1× (same runs).
    """

    def __init__(self, product: Any, region: Any, forward: bool = True, bound: int | None = None):
        super().__init__(product, forward, bound)
        lay = product.layout
        mgr = self.mgr
        self.region: Any = None
        self.restrict(region)
        self.accepting = product.accepting
        self.flag = mgr.bdd.var(lay.flag)
        self._fv = [lay.flag]
        self._flag_set = {lay.flag: True}
        #: the items settled so far, and every (v, 0) whose (v, 1) is settled: none of them is new again
        self.blocked = mgr.false

    def restrict(self, region: Any) -> None:
        """Settle only items inside ``region`` from the next layer on."""
        # every raw item is an image, hence a valid state: a region holding them all restricts nothing
        self.region = None if self.product.valid & ~region == self.mgr.false else region

    @property
    def settled(self) -> Any:
        """The settled items and those they dominate (``blocked``)."""
        return self.blocked

    def flag_seeds(self, states: Any) -> Any:
        """Return the items of ``states`` at their start: flag set exactly on the accepting ones."""
        acc = self.accepting
        return (states & acc & self.flag) | (states & ~acc & ~self.flag)

    def settle(self) -> tuple[int, Any]:
        """Pop the least layer and return (its cost, its newly settled items; possibly empty)."""
        mgr, flag = self.mgr, self.flag
        c, new = self.pop()
        mgr.counters.fixpoint_iterations += 1
        if self.region is not None:
            new &= self.region
        # entering an accepting state sets the flag: ite(F, ∃flag. new ∧ flag, new), written so that
        # the common layer, which enters no accepting state, pays one conjunction for it
        entering = new & self.accepting
        if entering != mgr.false:
            new = (new & ~self.accepting) | (mgr.exist(self._fv, entering) & flag)
        new &= ~self.blocked
        through_f = mgr.bdd.let(self._flag_set, new)  # the states newly settled with the flag set (a cofactor)
        if through_f != mgr.false:
            new &= flag | ~through_f  # (v, 0) is dominated by (v, 1) at the same cost
            self.blocked |= through_f
        if new != mgr.false:
            self.blocked |= new
        return c, new
