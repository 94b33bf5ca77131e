"""Find the least threshold τ at which a monotone predicate over segment graphs holds.

The predicates (``solve`` builds them) are "a fair cycle whose every segment costs ≤ τ exists"
(cost C), "... and a first S-visit leads into it with every later segment ≤ τ" (cost C′), and the
lexicographic one. Each is monotone in τ, and its least τ is a segment cost (an arrival cost of
the pair table). So: grow the table in doubling cost bounds, probing the largest arrival cost
each time, until the predicate holds (exponential search); then bisect over the arrival costs
between the last failing and the first holding probe. A probe is given the answer of the smallest
holding threshold found so far, as a warm start for the ν-fixpoint (Z(τ) ⊆ Z(τ′) for τ ≤ τ′).
"""

from __future__ import annotations

import bisect
from typing import Any, Callable

from ..errors import Infeasible
from .segments import BoundedSegments, PairTable, SegmentGraph

__all__ = ["least_threshold", "least_integer_threshold"]

#: predicate(graph, warm) -> its witness data when it holds at graph.tau, else None.
Predicate = Callable[[SegmentGraph, Any], Any]


def least_threshold(table: PairTable, holds: Predicate, lower: int = 0) -> tuple[int, SegmentGraph, Any]:
    """Return ``(τ, graph, data)`` for the least arrival cost τ ≥ ``lower`` where ``holds`` is not None.

    Raises ``Infeasible`` when the predicate fails even with every segment known.
    """
    counters = table.mgr.counters
    bound = max(lower, min(table.product.weights, default=1), 1)
    failed = -1  # index of the largest arrival cost known to fail
    found = None
    while found is None:
        table.extend_to(bound)
        failed = max(failed, bisect.bisect_left(table.costs, lower) - 1)
        i = table.index_at_most(bound)
        if i > failed:
            counters.probes += 1
            g = table.graph(i)
            data = holds(g, None)
            if data is not None:
                found = (i, g, data)
                break
            failed = i
        if table.complete and i == len(table.costs) - 1:
            raise Infeasible()
        bound *= 2
    hi, g_hi, data_hi = found
    while hi - failed > 1:
        mid = (hi + failed) // 2
        counters.probes += 1
        g = table.graph(mid)
        data = holds(g, data_hi)
        if data is None:
            failed = mid
        else:
            hi, g_hi, data_hi = mid, g, data
    table.observe()
    return table.costs[hi], g_hi, data_hi


def least_integer_threshold(segments: BoundedSegments, holds: Predicate, lower: int, upper: int) -> tuple[int, Any, Any]:
    """Return ``(τ, graph, data)`` for the least integer τ in [``lower``, ``upper``] where ``holds`` is not None.

    The ``seg`` procedure has no table of segment costs to bisect over, so it searches the
    integers: doubling from the least weight, then bisection. The least τ is a segment cost
    anyway (feasibility only changes there). Raises ``Infeasible`` beyond ``upper``.
    """
    counters = segments.mgr.counters
    tau = max(lower, min(segments.product.weights, default=1), 1)
    failed = lower - 1
    while True:
        counters.probes += 1
        g = segments.graph(tau)
        data = holds(g, None)
        if data is not None:
            break
        failed = tau
        if tau >= upper:
            raise Infeasible()
        tau = min(2 * tau, upper)
    hi, g_hi, data_hi = tau, g, data
    while hi - failed > 1:
        mid = (hi + failed) // 2
        counters.probes += 1
        g = segments.graph(mid)
        data = holds(g, data_hi)
        if data is None:
            failed = mid
        else:
            hi, g_hi, data_hi = mid, g, data
    return hi, g_hi, data_hi
