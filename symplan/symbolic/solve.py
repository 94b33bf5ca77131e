"""Plan an optimal run symbolically: encode, reach, check fairness, search τ, extract the witness.

    fair       Fair  = Emerson–Lei over {F, S} inside the valid states; ``Infeasible`` at once
               when it is empty or the initial states reach none of it. The pair table computes
               it only after 2 failing probes (``FAIR_AFTER_FAILURES``): its probes decide
               fairness on the segment graph, and until then its region is every valid state
               (far lots, mission D 64²: 1,144 of 2,700 images saved)
    reach      on demand: one resumable forward search from the initial states answers each
               probe's "is W(τ) reachable" and stops at the first ring that meets it; the whole
               reachable set Reach = μX. Init ∪ Post(X) only with ``count_reachable`` (on a road
               grid it costs ~2N images, the answer a few rings)
    threshold  segments between S-states (S = π ∩ Fair, or π for the pair table) — the pair
               table (``pairs``) or a bounded search per fixpoint step (``seg``) — and the least
               τ (exponential then binary search) for the cost mode:
                 suffix  C:  a fair cycle of segments ≤ τ            (W(τ) ≠ ∅)
                 run     C′: a first π-visit inside W(τ)              (the time before it is free)
                 lex     C′ among the C-optimal runs: τ* for C, then the least b ≥ τ* such that a
                         first π-visit reaches W(τ*) by segments ≤ b
    witness    onion rings → S-cycle (first segment through F) → concrete segments → prefix
               (``seg`` builds a pair table for this, from the fixpoint's states only, up to τ)

C and C′ of the returned run are recomputed from its states and must equal the thresholds found.
"""

from __future__ import annotations

import time
from fractions import Fraction
from functools import partial
from typing import Any

from ..automata.buchi import Buchi
from ..errors import Infeasible, ModelError
from ..ltl.syntax import Formula
from ..result import MAX_GAP_MODES, Lasso
from ..systems.ts import WeightedTS
from .counter import Handover, prefers_counter
from .counter import plan as counter_plan
from .encoding import ExplicitEncoding, SystemEncoding
from .fixpoints import ForwardSearch, backward_rings, fair_segment_states, fair_states
from .layout import Layout
from .manager import Manager, resource_guard
from .product import Product
from .segments import BoundedSegments, PairTable, SegmentGraph
from .threshold import least_integer_threshold, least_threshold
from .witness import (State, expand_segment, fair_cycle, lasso_costs, nearest_state, pick_state, ring_path,
                      segment_path)

__all__ = ["solve", "METHODS"]

METHODS = ("pairs", "seg", "counter")
#: failing probes of the pair table before the fair states are computed (``_Solver._probe_failed``)
FAIR_AFTER_FAILURES = 2


def solve(system: WeightedTS | SystemEncoding, automaton: Buchi, pi: Formula, cost: str = "suffix", *,
          backend: str | None = None, reordering: bool | None = None, method: str | None = None,
          max_memory: int | None = None, count_reachable: bool = False) -> Lasso:
    """Return an optimal run of ``system`` accepted by ``automaton`` for cost mode ``cost``.

    Parameters
    ----------
    system : an explicit ``WeightedTS`` or any ``SystemEncoding`` (e.g. an arithmetic road grid).
        A ``WeightedTS`` is encoded by ``ExplicitEncoding``: breadth-first state codes, and the
        pair search's source bits at the bottom when those codes show no locality (``stats``
        report ``numbering`` and ``sources``); pass ``ExplicitEncoding(ts, "given")`` to keep
        the system's own indices.
    automaton : the Büchi automaton of φ (state-based, guards over the system's propositions).
    pi : the optimizing proposition, a propositional formula.
    cost : ``suffix`` (C), ``run`` (C′) or ``lex`` (C′ among the C-optimal runs).
    backend : ``"cudd"`` or ``"autoref"``; default ``dd.cudd`` when it imports.
    reordering : dynamic variable reordering (default off; reported in ``stats``).
    method : the decision procedure: ``"pairs"`` (one multi-source segment table, bisection
        over its costs), ``"seg"`` (a bounded backward search per fixpoint step, no source bits;
        least memory) or ``"counter"`` (the cost since the last π-visit as counter bits, one
        Büchi fixpoint per probe; no segments). Default: the rule of ``counter.prefers_counter``
        — ``counter`` when the relation is irregular (relation nodes ≥ 10 × state bits²:
        aperiodic grids, unstructured systems) or the system a team of three or more robots,
        handing over to ``pairs`` after 16 failing probes; ``pairs`` otherwise (structured
        encodings, two robots, large optima).
    max_memory : CUDD's memory ceiling in bytes (default 2 GiB); beyond it ``ResourceLimit``.
    count_reachable : also compute the whole reachable product and report its size in
        ``Lasso.reachable_states`` (else ``None``: the plan never needs that set, and on large
        grids it is most of the work).

    Raises ``Infeasible`` when no run satisfies the specification.
    """
    if cost == "average":
        raise ModelError("the symbolic engine does not plan cost average; use the explicit engine")
    if cost not in MAX_GAP_MODES:
        raise ValueError(f"unknown cost mode {cost!r}; choose one of {', '.join(MAX_GAP_MODES)}")
    if method is not None and method not in METHODS:
        raise ValueError(f"unknown method {method!r}; choose one of {', '.join(METHODS)}")
    if isinstance(system, WeightedTS):
        encoding: SystemEncoding = ExplicitEncoding(system)
    elif isinstance(system, SystemEncoding):
        encoding = system
    else:
        raise ModelError(f"a WeightedTS or a SystemEncoding is required, not {type(system).__name__}")
    if automaton.num_states == 0 or not automaton.initial:
        raise Infeasible("no run of the system satisfies the specification (the automaton has no initial state)")
    with resource_guard("symbolic engine", max_memory):
        solver = _Solver(encoding, automaton, pi, cost, method, backend, reordering, max_memory)
        return solver.run(count_reachable)


class _Solver:
    """One planning problem's state across the phases (kept together for the statistics)."""

    table: PairTable | None

    def __init__(self, encoding: SystemEncoding, automaton: Buchi, pi: Formula, cost: str, method: str | None,
                 backend: str | None, reordering: bool | None, max_memory: int | None) -> None:
        self.encoding, self.automaton, self.cost = encoding, automaton, cost
        self.clock = time.perf_counter()
        self.mgr = Manager(backend, reordering, max_memory, size_hint=encoding.num_states * automaton.num_states)
        self.layout = Layout(self.mgr.bdd, encoding.fields, automaton.num_states, bit_order=encoding.bit_order,
                             sources=encoding.source_placement)
        self.p = Product(self.mgr, self.layout, encoding, automaton, pi)
        #: the procedure, and how it was chosen: ``given``, or by the default rule (``rule``)
        self.method_rule = "given" if method is not None else "rule"
        counter = prefers_counter(self.p.relation_nodes, self.layout.state_bits, encoding.components)
        self.method = method if method is not None else ("counter" if counter else "pairs")
        self._lap("encode")

    def _lap(self, phase: str) -> None:
        """Add the time and images since the last lap to ``phase`` (a phase may be lapped more than once)."""
        now, counters = time.perf_counter(), self.mgr.counters
        counters.seconds[phase] = counters.seconds.get(phase, 0.0) + now - self.clock
        counters.phase_images[phase] = (counters.phase_images.get(phase, 0) + counters.image_ops
                                        - sum(counters.phase_images.values()))
        self.clock = now

    def run(self, count_reachable: bool = False) -> Lasso:
        mgr, p = self.mgr, self.p
        # Exact either way: an accepting run from the initial states stays among reachable ones.
        within = p.valid
        #: the reachable system states' number when they were computed (``prune_unreachable``)
        self.system_reachable: int | None = None
        if self.encoding.prune_unreachable:
            system_reach = p.system_reachable()
            # silent states are moments between states, not states of the system's runs
            self.system_reachable = mgr.count(system_reach & ~p.silent, len(self.layout.system_cur_vars))
            within = within & system_reach
            self._lap("system_reach")
        self.within = within
        # The states the initial ones reach, explored only as far as the probes ask.
        reach = self.forward = ForwardSearch(p, p.initial)
        self.fair: Any = None
        if self.method == "pairs":
            # The pair table's probes decide fairness themselves (their fixpoint over the segment
            # graph), so the Emerson–Lei fair states are only computed once probes keep failing
            # (``_probe_failed``): they prove "no run" early, nothing else needs them. The cheap
            # cases of "no run" are told at once.
            if p.accepting & within == mgr.false or p.pi & within == mgr.false or p.initial == mgr.false:
                raise Infeasible()
            self._lap("fair")
        else:
            self._fair_states()
        self._lap("reach")
        if self.fair is None:
            # π-states without a successor end no run (a violation of the mission leaves the
            # automaton no edge): one image keeps their segments, and their costs, out of the table
            region, s = within, p.pi & within & p.pre(within)
        else:
            region, s = self.fair, p.pi & self.fair
        self.region, self.s = region, s
        self.failed_probes = 0
        lower = 0  # every threshold below is known to fail
        if self.method == "counter":  # no segments: a cost counter reset at π (counter.py)
            self.table = None
            first = self.first = ForwardSearch(p, p.initial, stop=p.pi)
            try:
                prefix, suffix, want = counter_plan(p, self.cost, self.fair, reach, first, self._upper(), self._lap,
                                                    handover=self.method_rule == "rule")
                self._lap("witness")
                return self._finish(prefix, suffix, want, None, count_reachable)
            except Handover as h:  # the rule's counter search met a large optimum
                self.method, lower = "pairs", h.lower
        if self.method == "pairs":
            self.table = PairTable(p, s, region)
            search = partial(least_threshold, self.table)
        else:
            self.table = None
            segments = self.segments = BoundedSegments(p, s, region)
            search = partial(least_integer_threshold, segments, upper=self._upper())
        # First π-visits (the transient counts for run and lex), explored only as far as asked.
        first = self.first = ForwardSearch(p, p.initial, stop=p.pi)
        # the first search decides whether any run exists: its failing probes may call for the fair states
        deciding: dict[str, Any] = {"on_failure": self._probe_failed} if self.fair is None else {}

        def fair_cycle_exists(g: Any, warm: Any) -> Any:
            # a fair cycle of segments ≤ τ that a run can reach (the fixpoint ran on valid states)
            w = fair_segment_states(g, s if warm is None else warm)
            return w if reach.meet(w) != mgr.false else None

        if self.cost == "suffix":
            tau, _, w = search(fair_cycle_exists, lower=lower, **deciding)
            self._lap("threshold")
            table, (g,) = self._graphs(w, tau)
            prefix, suffix = self._suffix_witness(table, g, w)
            want = (tau, None)
        elif self.cost == "run":
            def holds(g: Any, warm: Any) -> Any:
                w = fair_segment_states(g, s if warm is None else warm[0])
                return (w, hit) if (hit := first.meet(w)) != mgr.false else None

            b, _, (w, hit) = search(holds, lower=lower, **deciding)
            self._lap("threshold")
            table, (g,) = self._graphs(w, b)
            prefix, suffix = self._compose(table, [pick_state(p, hit & s)], b, g, w)
            want = (None, b)
        else:
            tau, _, w_star = search(fair_cycle_exists, lower=lower, **deciding)

            def reaches(g: Any, warm: Any) -> Any:
                rings = backward_rings(g, w_star, s)
                hit = first.meet(_union(mgr, rings))
                return (rings, hit) if hit != mgr.false else None

            b, _, (rings, hit) = search(reaches, lower=tau)
            self._lap("threshold")
            table, (g_b, g_star) = self._graphs(_union(mgr, rings), b, tau)
            prefix, suffix = self._lex_witness(table, g_b, rings, hit, g_star, w_star)
            want = (tau, b)
        self._lap("witness")
        return self._finish(prefix, suffix, want, table, count_reachable)

    def _fair_states(self) -> Any:
        """Compute the fair states (``self.fair``); raise ``Infeasible`` when the initial states reach none."""
        p, mgr = self.p, self.mgr
        fair = self.fair = fair_states(p, self.within, [p.accepting, p.pi], stages=[p.acceptance_stages])
        self._lap("fair")
        if fair == mgr.false or self.forward.meet(fair) == mgr.false:
            raise Infeasible()
        return fair

    def _probe_failed(self) -> None:
        """Count a failing probe of the first search; after ``FAIR_AFTER_FAILURES`` compute the fair states.

        Exact without them: a state on a segment between fair S-states is fair itself, so the
        region cuts only segments no fair cycle uses. They are what proves "no run" early, though
        (else only the complete table does): so once probes keep failing, they are computed, an
        empty or unreached set raises ``Infeasible``, and the table's search continues inside them.
        """
        self.failed_probes += 1
        if self.fair is None and self.failed_probes >= FAIR_AFTER_FAILURES and self.table is not None:
            self._lap("threshold")
            self.table.restrict(self._fair_states())

    def _upper(self) -> int:
        """Return a bound on the optimum: a minimum-cost segment visits each valid product state at most once."""
        p = self.p
        return max(1, self.mgr.count(p.valid, self.layout.state_bits)) * max(p.weights)

    def _finish(self, prefix: list[State], suffix: list[State], want: tuple[int | None, int | None],
                table: PairTable | None, count_reachable: bool) -> Lasso:
        """Check the witness's costs against the thresholds found and return the run."""
        p, mgr = self.p, self.mgr
        reachable = None
        if count_reachable:
            reachable = mgr.count(self.forward.all() & ~p.silent, self.layout.state_bits)
            self._lap("count_reachable")
        c, c_run = lasso_costs(p, prefix, suffix)
        if (want[0] is not None and c != want[0]) or (want[1] is not None and c_run != want[1]):
            raise RuntimeError(f"internal error: the witness costs ({c}, {c_run}) differ from the thresholds {want}")
        return self._lasso(prefix, suffix, c, c_run, table, reachable)

    def _graphs(self, sources: Any, *taus: int) -> tuple[PairTable, tuple[SegmentGraph, ...]]:
        """Return a pair table holding the segments out of ``sources`` up to max(taus), and its graph per τ.

        ``pairs`` has it already; ``seg`` builds one now, for the witness only, from the fixpoint's
        states (``sources``) and only up to the optimum — the concrete segments come from its layers.
        """
        table = self.table
        if table is None:
            table = PairTable(self.p, self.s, self.region, sources=sources)
        table.extend_to(max(taus))
        graphs = []
        for tau in taus:
            i = table.index_at_most(tau)
            if i < 0 or table.costs[i] != tau:
                raise RuntimeError(f"internal error: no segment of the optimal cost {tau}")
            graphs.append(table.graph(i))
        return table, tuple(graphs)

    # -- witnesses ------------------------------------------------------------------------
    def _suffix_witness(self, table: PairTable, g: SegmentGraph, w: Any) -> tuple[list[State], list[State]]:
        p, mgr = self.p, self.mgr
        # The cycle is sought near the first fixpoint state the run can reach, then the prefix to it
        # (C ignores the prefix: fewest steps, through the rings the probes already searched).
        near = nearest_state(p, self.forward, w)
        cycle = self._concrete_cycle(table, g, fair_cycle(g, w, p, near))
        path = ring_path(p, self.forward, _union(mgr, [p.layout.cube(x) for x in cycle]))
        k = cycle.index(path[-1])
        return path[:-1], cycle[k:] + cycle[:k]

    def _lex_witness(self, table: PairTable, g_b: SegmentGraph, rings: Any, hit: Any, g_star: SegmentGraph,
                     w_star: Any) -> tuple[list[State], list[State]]:
        p, mgr, lay = self.p, self.mgr, self.layout
        s1 = pick_state(p, hit)
        k = next(i for i, r in enumerate(rings) if r & lay.cube(s1) != mgr.false)
        lead = [s1]
        for j in range(k - 1, -1, -1):
            lead.append(pick_state(p, rings[j] & g_b.post(lay.cube(lead[-1]))))
        return self._compose(table, lead, g_b.tau, g_star, w_star)

    def _compose(self, table: PairTable, lead: list[State], tau_lead: int, g: SegmentGraph,
                 w: Any) -> tuple[list[State], list[State]]:
        """Return (prefix, suffix): free path to ``lead[0]``, ``lead`` segments, then a fair cycle of ``g``."""
        p, mgr, lay = self.p, self.mgr, self.layout
        start = lead[-1]
        s_cycle = fair_cycle(g, w, p, start)
        s_path = segment_path(g, p, start, _union(mgr, [lay.cube(x) for x in s_cycle]), w)
        cycle = self._concrete_cycle(table, g, s_cycle)
        first = ring_path(p, self.first, lay.cube(lead[0]))  # the time before the first π-visit is free
        states = first[:-1]
        for a, b in zip(lead, lead[1:]):
            states += expand_segment(table, a, b, False, tau_lead)[:-1]
        for a, b in zip(s_path, s_path[1:]):
            states += expand_segment(table, a, b, False, g.tau)[:-1]
        k = cycle.index(s_path[-1])
        return states, cycle[k:] + cycle[:k]

    def _concrete_cycle(self, table: PairTable, g: SegmentGraph, s_cycle: list[State]) -> list[State]:
        """Expand the S-cycle (first segment through F) into its product states, closing edge left out."""
        states: list[State] = []
        n = len(s_cycle)
        for i in range(n):
            states += expand_segment(table, s_cycle[i], s_cycle[(i + 1) % n], i == 0, g.tau)[:-1]
        return states

    # -- result ---------------------------------------------------------------------------
    def _lasso(self, prefix: list[State], suffix: list[State], c: int, c_run: int, table: PairTable | None,
               reachable: int | None) -> Lasso:
        lay, enc, mgr = self.layout, self.encoding, self.mgr
        index = [enc.state_index(lay.system_values(x)) for x in prefix + suffix]
        buchi = tuple(lay.buchi_value(x) for x in prefix + suffix)
        scale = Fraction(enc.weight_scale)
        counters = mgr.counters
        stats = {
            "backend": mgr.backend,
            "reordering": mgr.reordering,
            "method": self.method,
            "method_rule": self.method_rule,
            "numbering": getattr(enc, "numbering", None),  # an ExplicitEncoding's state codes
            "sources": lay.sources,
            "coordinates": getattr(enc, "coordinates_order", None),  # a road grid's x and y bits
            "regions": counters.regions if self.method == "counter" else None,  # the counter's, near the start
            "bounded_searches": self.segments.searches if self.method == "seg" else 0,
            "relation_nodes": self.p.relation_nodes,
            "step_nodes": self.p.step_nodes,
            "partition_nodes": self.p.partition_nodes,
            "peak_live_nodes": mgr.peak_live_nodes(),
            "weights": len(self.p.weights),
            "state_bits": lay.state_bits,
            "largest_set_nodes": counters.largest_set_nodes,
            "probes": counters.probes,
            "fixpoint_iterations": counters.fixpoint_iterations,
            "image_ops": counters.image_ops,
            "image_ops_per_phase": dict(counters.phase_images),
            "cost_layers": table.layer_count if table is not None else 0,
            "segment_costs": len(table.costs) if table is not None else 0,
            "seconds": dict(counters.seconds),
            "reachable_system_states": self.system_reachable,
        }
        return Lasso(
            prefix=tuple(index[: len(prefix)]),
            suffix=tuple(index[len(prefix):]),
            cost=c * scale,
            cost_run=c_run * scale,
            product_states=enc.num_states * self.automaton.num_states,
            reachable_states=reachable,
            buchi_path=buchi,
            stats=stats,
        )


def _union(mgr: Manager, sets: list[Any]) -> Any:
    r = mgr.false
    for u in sets:
        r |= u
    return r
