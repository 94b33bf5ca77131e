"""Extract a concrete optimal run from the fixpoints, explicitly, one state at a time.

Onion rings as in NuSMV's fair-EG witness (Clarke, Grumberg, McMillan, Zhao, DAC'95), on the
segment graph: pick a segment through F inside the final fixpoint, search forward from its end
keeping rings; if its start is reached, backtrack a chain of segments closing the cycle; else
shrink the region to the forward set of its end (which still holds a fair cycle) and retry.
Each segment is then expanded into a concrete minimum-cost path by backtracking through the pair
table's cost layers. The prefix is the fewest-step path through the rings of a forward search
the threshold probes already ran (``ring_path``): no cost mode weighs the time before the first
π-visit, and cost C ignores the whole prefix, so its cost is free and the search costs no new image.
A cost-layered forward search over the product (``CheapestPaths``) remains for callers that want
the cheapest prefix.
"""

from __future__ import annotations

from typing import Any

from .dial import CostLayers
from .fixpoints import ForwardSearch, rings_into
from .product import Product
from .segments import PairTable, SegmentGraph

__all__ = ["pick_state", "fair_cycle", "segment_path", "expand_segment", "cheapest_path", "CheapestPaths",
           "nearest_state", "ring_path", "lasso_costs"]

State = tuple[int, ...]


def pick_state(p: Product, u: Any) -> State:
    """Return one state of the non-empty set ``u`` (over ``cur`` bits)."""
    return p.layout.decode(p.mgr.pick(u, p.layout.cur_vars))


def fair_cycle(g: SegmentGraph, region: Any, p: Product, near: State) -> list[State]:
    """Return S-states ``[u, v, …]`` forming a cycle of ``g`` inside ``region`` whose first segment is through F.

    ``region`` must be closed under a fair path (each of its states has one staying inside it)
    and hold ``near``. The segment through F is one nearest to ``near`` (fewest segments), so the
    cycle is found close to where the run already is.
    """
    mgr, lay = p.mgr, p.layout
    while True:
        f_in = g.f_edges & mgr.let(lay.cur_to_src, region) & region
        f_sources = mgr.let(lay.src_to_cur, mgr.exist(lay.cur_vars, f_in))
        ring = seen = lay.cube(near)
        while ring & f_sources == mgr.false:
            mgr.counters.fixpoint_iterations += 1
            ring = g.post(ring) & region & ~seen
            seen |= ring
        pick = mgr.pick(f_in & mgr.let(lay.cur_to_src, ring & f_sources), lay.src_vars + lay.cur_vars)
        u, v = lay.decode(pick, "src"), lay.decode(pick, "cur")
        u_set = lay.cube(u)
        rings = [lay.cube(v)]
        seen = rings[0]
        while seen & u_set == mgr.false:
            mgr.counters.fixpoint_iterations += 1
            ring = g.post(rings[-1]) & region & ~seen
            if ring == mgr.false:
                break
            rings.append(ring)
            seen |= ring
        if seen & u_set != mgr.false:
            back = _backtrack(g, p, rings, u)  # v … u
            return [u] + back[:-1]
        region, near = seen, v  # u is not reachable from v: a fair cycle lies ahead of v


def _backtrack(g: SegmentGraph, p: Product, rings: list[Any], last: State) -> list[State]:
    """Return a chain ring 0 → … → ``last`` (``last`` in the last ring that meets it)."""
    lay, mgr = p.layout, p.mgr
    k = next(i for i, r in enumerate(rings) if r & lay.cube(last) != mgr.false)
    chain = [last]
    for j in range(k - 1, -1, -1):
        chain.append(pick_state(p, rings[j] & g.pre(lay.cube(chain[-1]))))
    return chain[::-1]


def segment_path(g: SegmentGraph, p: Product, start: State, targets: Any, region: Any) -> list[State]:
    """Return the fewest-segment S-path of ``g`` inside ``region`` from ``start`` into ``targets``."""
    rings = rings_into(g, p.layout.cube(start), targets, region, "the segment target")
    return _backtrack(g, p, rings, pick_state(p, rings[-1] & targets))


def expand_segment(table: PairTable, a: State, b: State, through_f: bool, tau: int) -> list[State]:
    """Return a minimum-cost concrete segment ``[a, …, b]`` (through F if asked) of cost ≤ ``tau``."""
    p, mgr, lay = table.product, table.mgr, table.layout
    src = p.cube(a, "src")
    pair = src & p.cube(b)
    want = pair & table.flag if through_f else pair
    for cost, arrived in zip(table.costs, table.arrivals):
        if cost > tau:
            break
        hit = arrived & want
        if hit != mgr.false:
            flag = mgr.pick(hit, [lay.flag])[lay.flag]
            break
    else:
        raise RuntimeError(f"internal error: no segment of cost <= {tau} between the chosen S-states")
    path, state = [b], b
    while cost > 0:
        allowed = src & _flag_before(table, state, flag)
        for w, r in p.parts.items():
            c0 = cost - w
            if c0 < 0 or (c0 > 0 and c0 not in table.layers):
                continue
            # the state's few predecessors first: every conjunction after it is with a small set
            pred = p.pre_state(state, r) & allowed
            if pred == mgr.false:
                continue
            pred = pred & table.seeds if c0 == 0 else pred & table.layers[c0] & ~table.s
            if pred != mgr.false:
                pick = mgr.pick(pred, lay.cur_vars + (lay.flag,))
                state, flag, cost = lay.decode(pick), pick[lay.flag], c0
                path.append(state)
                break
        else:
            raise RuntimeError("internal error: a segment does not backtrack")
    return path[::-1]


def _flag_before(table: PairTable, state: State, flag: bool) -> Any:
    """Return the flag values a predecessor may have so that stepping into ``state`` yields ``flag``."""
    if not flag:
        return ~table.flag
    if table.product.contains(table.accepting, state):
        return table.mgr.true
    return table.flag


def nearest_state(p: Product, search: ForwardSearch, targets: Any) -> State:
    """Return a state of ``targets`` that ``search`` reaches in the fewest steps (``RuntimeError`` if none)."""
    return pick_state(p, search.rings[_first_ring(p, search, targets)] & targets)


def ring_path(p: Product, search: ForwardSearch, targets: Any) -> list[State]:
    """Return a fewest-step path from ``search``'s initial states into ``targets``, backtracked through its rings.

    The rings are the search's own (a search over the product ``p``; resumed only if ``targets``
    lies beyond them); a path steps only out of states the search expanded (not out of its
    ``stop`` states).
    """
    k = _first_ring(p, search, targets)
    path = [pick_state(p, search.rings[k] & targets)]
    for j in range(k - 1, -1, -1):
        # the state's few predecessors first, then the (larger) ring
        path.append(pick_state(p, p.pre_state(path[-1]) & search.rings[j] & ~search.stop))
    return path[::-1]


def _first_ring(p: Product, search: ForwardSearch, targets: Any) -> int:
    mgr = p.mgr
    if search.meet(targets) == mgr.false:
        raise RuntimeError("internal error: the prefix target is not reachable")
    return next(i for i, r in enumerate(search.rings) if r & targets != mgr.false)


def cheapest_path(p: Product, sources: Any, targets: Any, expandable: Any) -> list[State]:
    """Return a least-cost path from ``sources`` into ``targets``, stepping only out of ``expandable`` states."""
    return CheapestPaths(p, sources, expandable).to(targets)


class CheapestPaths:
    """Least-cost paths from ``sources``, stepping only out of ``expandable`` states, by one resumable search.

    A forward cost-layered search (``dial.CostLayers``); ``to(targets)`` settles
    layers only until a target is settled, and a later call resumes where the last one stopped
    (the suffix witness asks twice from the initial states: for the fixpoint, then for the cycle
    found there — one search instead of two, measured 2× fewer witness images on road maps).
    A target may be a source.
    """

    def __init__(self, p: Product, sources: Any, expandable: Any):
        self.p, self.expandable = p, expandable
        self.settled = p.mgr.false
        self.search = CostLayers(p, forward=True)
        self.search.add(sources, 0)
        self.layers: dict[int, Any] = {}

    def to(self, targets: Any) -> list[State]:
        """Return a least-cost path into ``targets`` (``RuntimeError`` when none is reachable)."""
        p, mgr = self.p, self.p.mgr
        hit, c = mgr.false, -1
        for c, layer in self.layers.items():  # noqa: B007 (c is read after the loop)  # in increasing cost
            hit = layer & targets
            if hit != mgr.false:
                break
        while hit == mgr.false:
            if not self.search:
                raise RuntimeError("internal error: the prefix target is not reachable")
            c, raw = self.search.pop()
            mgr.counters.fixpoint_iterations += 1
            new = raw & ~self.settled
            if new == mgr.false:
                continue
            self.settled |= new
            self.layers[c] = new
            hit = new & targets
            self.search.expand(new & self.expandable, c)
        state = pick_state(p, hit)
        path = [state]
        while c > 0:
            for w, r in p.parts.items():
                if c - w in self.layers:
                    pred = p.pre_state(state, r) & self.layers[c - w] & self.expandable
                    if pred != mgr.false:
                        state, c = pick_state(p, pred), c - w
                        path.append(state)
                        break
            else:
                raise RuntimeError("internal error: the prefix does not backtrack")
        return path[::-1]


def lasso_costs(p: Product, prefix: list[State], suffix: list[State]) -> tuple[int, int]:
    """Return (C, C′) of the product run ``prefix · suffix^ω`` in integer weight units.

    Recomputed from the states themselves (edge weights and π), independently of how the
    witness was built. Two copies of the suffix hold every gap of the infinite run.
    """
    run = prefix + suffix + suffix
    times = [0]
    weights: dict[tuple[State, State], int | None] = {}  # the suffix's edges twice: each looked up once
    for a, b in zip(run, run[1:] + [suffix[0]]):
        w = weights[a, b] = weights[a, b] if (a, b) in weights else p.edge_weight(a, b)
        if w is None:
            raise RuntimeError("internal error: the witness is not a path of the product")
        times.append(times[-1] + w)
    on_pi = {s: p.contains(p.pi, s) for s in set(run)}
    hits = [i for i, s in enumerate(run) if on_pi[s]]
    gaps = [(i, times[j] - times[i]) for i, j in zip(hits, hits[1:])]
    first_cycle = len(prefix)
    cycle_gaps = [g for i, g in gaps if first_cycle <= i < first_cycle + len(suffix)]
    if not cycle_gaps:
        raise RuntimeError("internal error: the witness cycle never visits pi")
    return max(cycle_gaps), max(g for _, g in gaps)
