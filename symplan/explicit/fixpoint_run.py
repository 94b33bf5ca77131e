"""An optimal run for C, C′ or lex by the fixpoint decision procedure (``fixpoint``): a lasso of product vertices.

The optimum is the least τ of ``fixpoint``'s docstring for the cost mode; the lasso is assembled
from its witness walk as ``optimal_run`` assembles the pair table's: for C a cheapest prefix to
the nearest state of the cycle (the prefix is free), for C′ and lex the free path to the first
π-visit, then the walk's lead-in segments, then its cycle.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np

from ..errors import Infeasible
from .dial import INF
from .fixpoint import Fair, FixpointSearch, Walk
from .product import Product

__all__ = ["plan", "applies"]


def applies(prod: Product) -> bool:
    """Tell whether the fixpoint search is exact here: int64 weights and segment costs within its range."""
    table = prod.weight_table
    if table.dtype == object:
        return False
    return not len(table) or prod.num_vertices * int(table[-1]) < 2**60


def _first_visits(prod: Product, fs: FixpointSearch) -> tuple[np.ndarray, np.ndarray, Callable[[int], list[int]]]:
    """Return the S-indices a run can first meet (mask), the time to get there, and a lead-path maker."""
    init = prod.initial
    start = np.zeros(fs.ns, dtype=bool)
    cost = np.full(fs.ns, np.inf)
    if prod.pi[init].all():  # the initial states share q0: all of them carry π or none does
        start[fs.stop_of(init)] = True
        cost[fs.stop_of(init)] = 0
        return start, cost, lambda s: [int(fs.s_vertices[s])]
    # one forward search from the initial states with S as its stops: a path to an S-state then
    # avoids S inside (no copy of the product without S's out-edges, no float weights)
    hits = fs.first_visits(init)
    start = hits < INF
    return start, np.where(start, hits, np.inf), lambda s: fs.lead_path(init, s, int(hits[s]))


def _vertices(segments: list[list[int]]) -> list[int]:
    out: list[int] = []
    for seg in segments:
        out.extend(seg[:-1])  # a segment's last state is the next one's first
    return out


def plan(prod: Product, cost: str,
         feasible: Callable[[], bool] | None = None) -> tuple[list[int], list[int], int, dict[str, Any]]:
    """Return (prefix, cycle, optimum, statistics): the lasso as product vertices, optimum in weight units.

    Raises ``Infeasible`` when no accepting run passes π infinitely often. ``feasible``: a check
    that some fair cycle exists, asked only after a few failed probes (``FixpointSearch.least``).
    """
    clock = time.perf_counter()
    fs = FixpointSearch(prod, feasible=feasible)
    seconds: dict[str, float] = {}

    def lap(phase: str) -> None:
        nonlocal clock
        now = time.perf_counter()
        seconds[phase] = now - clock
        clock = now

    def fair_cycle_exists(tau: int, warm: Fair | None) -> Fair | None:
        w = fs.fair(tau, None if warm is None else warm.w)
        return w if w.w.any() else None

    def suffix_bound(fair: Fair) -> int:  # C of one fair cycle of W(τ)
        cost = fs.walk(int(np.flatnonzero(fair.rank == 0)[0]), fair).cycle_cost
        fs.release_forward()  # the probes go on: their arrays, not the walk's
        return cost

    floor = fs.least_f_segment()  # no C or C′ below it
    if cost == "suffix":
        tau, fair = fs.least(fair_cycle_exists, floor, suffix_bound)
        fs.end_search()
        lap("search")
        a = int(np.flatnonzero(fair.rank == 0)[0])
        cycle = _vertices(fs.walk(a, fair).cycle)
        path, j = fs.nearest(prod.initial, cycle)  # nearest cycle state, first on the cycle among equals
        prefix = path[:-1]
        lap("witness")
        return prefix, cycle[j:] + cycle[:j], tau, _stats(fs, seconds)

    start, start_cost, lead = _first_visits(prod, fs)
    if not start.any():
        raise Infeasible()

    def cheapest_start(w: np.ndarray) -> int:  # the first π-visit in ``w`` reached at least cost
        return int(np.argmin(np.where(start & w, start_cost, np.inf)))
    if cost == "run":
        def first_visit_in_fair(b: int, warm: Fair | None) -> Fair | None:
            w = fs.fair(b, None if warm is None else warm.w)
            return w if (w.w & start).any() else None

        def run_bound(fair: Fair) -> int:  # C′ of one plan from a first π-visit in W(b)
            walk = fs.walk(cheapest_start(fair.w), fair)
            fs.release_forward()
            return max(walk.lead_cost, walk.cycle_cost)

        b, fair = fs.least(first_visit_in_fair, floor, run_bound)
        fs.end_search()
        lap("search")
        s0 = cheapest_start(fair.w)
        walk: Walk = fs.walk(s0, fair)
    else:
        tau, star = fs.least(fair_cycle_exists, floor, suffix_bound)
        everything = np.ones(fs.ns, dtype=bool)

        def first_visit_reaches(b: int, warm: Any) -> Fair | None:
            y, rank = fs.reach(star.w, everything, b, stop_at=start)
            return Fair(b, y, rank) if (y & start).any() else None

        def lex_bound(towards: Fair) -> int:  # C′ of one plan into W(τ*) from a first π-visit
            s0 = cheapest_start(towards.w)
            walk = fs.walk(s0, star, lead_in=towards, lead_tau=towards.tau)
            fs.release_forward()
            return max(walk.lead_cost, walk.cycle_cost)

        b, towards = fs.least(first_visit_reaches, tau, lex_bound)
        fs.end_search()
        lap("search")
        s0 = cheapest_start(towards.w)
        walk = fs.walk(s0, star, lead_in=towards, lead_tau=b)
    prefix = lead(s0)[:-1] + _vertices(walk.lead)
    lap("witness")
    return prefix, _vertices(walk.cycle), b, _stats(fs, seconds)


def _stats(fs: FixpointSearch, seconds: dict[str, float]) -> dict[str, Any]:
    return {"pi_states": fs.ns, "probes": fs.probes, "searches": fs.searches, "cost_buckets": fs.steps,
            "seconds": seconds}

