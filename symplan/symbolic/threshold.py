"""Find the least threshold τ at which a monotone predicate over segment graphs holds.

The predicates (``solve`` builds them) are "a fair cycle whose every segment costs ≤ τ exists"
(cost C), "... and a first S-visit leads into it with every later segment ≤ τ" (cost C′), and the
lexicographic one. Each is monotone in τ, and its least τ is a segment cost (an arrival cost of
the pair table). So: grow the table layer by layer, probing the largest arrival cost whenever
the growth since the last probe has cost as much as that probe, until the predicate holds; then
bisect over the arrival costs between the last failing and the first holding probe. A probe is given
the answer of the smallest holding threshold found so far, as a warm start for the ν-fixpoint (Z(τ) ⊆ Z(τ′) for τ ≤ τ′).
"""

from __future__ import annotations

import bisect
from typing import Any, Callable, Protocol

from ..errors import Infeasible
from .segments import PairTable, SegmentGraph

__all__ = ["least_threshold", "least_integer_threshold", "bisect_threshold"]


class IntegerGraphs(Protocol):
    """What ``least_integer_threshold`` probes: a graph per integer threshold (``seg``, ``counter``)."""

    mgr: Any
    product: Any

    def graph(self, tau: int) -> Any: ...


#: predicate(graph, warm) -> its witness data when it holds at graph.tau, else None.
Predicate = Callable[[Any, Any], Any]  # (a SegmentGraph or a BoundedGraph, a warm start) -> data or None


def least_threshold(table: PairTable, holds: Predicate, lower: int = 0,
                    on_failure: Callable[[], None] | None = None) -> tuple[int, SegmentGraph, Any]:
    """Return ``(τ, graph, data)`` for the least arrival cost τ ≥ ``lower`` where ``holds`` is not None.

    The table grows one cost layer at a time, and the largest known arrival cost is probed once
    the work spent growing since the last probe has reached that probe's own work (a ski-rental
    balance, in BDD nodes, so runs are reproducible): neither the growth past the optimum nor the
    probes can cost much more than the other. Growing is what costs on unstructured systems (the
    layers' item sets grow with the cost, and doubling the bound overshot the optimum by up to
    2×, 10 of 16 s measured); probing is what costs on the testbed (few, small layers).
    Raises ``Infeasible`` when the predicate fails even with every segment known. ``on_failure``
    (optional) is called after each failing probe, outside the probe's measured work.
    """
    counters = table.mgr.counters
    failed = -1  # index of the largest arrival cost known to fail
    found = None
    grown = last_probe = 0  # work grown since the last probe, and that probe's work
    while found is None:
        failed = max(failed, bisect.bisect_left(table.costs, lower) - 1)
        i = len(table.costs) - 1
        if i > failed and (grown >= last_probe or table.complete):
            counters.probes += 1
            g = table.graph(i)
            before = counters.image_ops
            data = holds(g, None)
            if data is not None:
                found = (i, g, data)
                break
            failed, grown = i, 0
            last_probe = (counters.image_ops - before) * max(1, len(g.edges))
            if on_failure is not None:
                on_failure()
        elif table.complete:
            raise Infeasible()
        else:
            grown += table.settle_next()
    hi, g_hi, data_hi = bisect_threshold(failed, *found, table.graph, holds, counters, on_failure)
    table.observe()
    return table.costs[hi], g_hi, data_hi


def least_integer_threshold(segments: IntegerGraphs, holds: Predicate, lower: int, upper: int,
                            grow: Callable[[int], int] = lambda tau: 2 * tau) -> tuple[int, Any, Any]:
    """Return ``(τ, graph, data)`` for the least integer τ in [``lower``, ``upper``] where ``holds`` is not None.

    The ``seg`` and ``counter`` procedures have no table of segment costs to bisect over, so they
    search the integers: from the least weight, τ → ``grow(τ)`` (default doubling) until the
    predicate holds, then bisection. The least τ is a segment cost anyway (feasibility only
    changes there). Raises ``Infeasible`` beyond ``upper``.
    """
    counters = segments.mgr.counters
    tau = max(lower, min(segments.product.weights, default=1), 1)
    failed = tau - 1  # below the least weight no segment exists; below ``lower`` nothing is asked
    while True:
        counters.probes += 1
        g = segments.graph(tau)
        data = holds(g, None)
        if data is not None:
            break
        failed = tau
        if tau >= upper:
            raise Infeasible()
        tau = min(max(grow(tau), tau + 1), upper)
    return bisect_threshold(failed, tau, g, data, segments.graph, holds, counters)


def bisect_threshold(failed: int, hi: int, g_hi: Any, data_hi: Any, graph_at: Callable[[int], Any],
                     holds: Predicate, counters: Any,
                     on_failure: Callable[[], None] | None = None) -> tuple[int, Any, Any]:
    """Narrow (failed, hi] to the least point where ``holds``, warm-starting each probe from ``hi``'s data."""
    while hi - failed > 1:
        mid = (hi + failed) // 2
        counters.probes += 1
        g = graph_at(mid)
        data = holds(g, data_hi)
        if data is None:
            failed = mid
            if on_failure is not None:
                on_failure()
        else:
            hi, g_hi, data_hi = mid, g, data
    return hi, g_hi, data_hi
