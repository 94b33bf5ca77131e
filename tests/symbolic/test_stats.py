"""What the symbolic engine reports about itself, and the settings it must honour."""

from __future__ import annotations

from pathlib import Path

import pytest

from symplan.ltl.parse import parse
from symplan.ltl.translate import translate
from symplan.symbolic import solve
from symplan.systems import load_system
from symplan.verify import specification

FIG2 = load_system(Path(__file__).resolve().parents[2] / "encodings" / "examples" / "fig2.json")
PI = parse("upload")
AUTOMATON = translate(specification(parse("GF gather & GF recharge"), PI))


@pytest.mark.parametrize("backend", ["cudd", "autoref"])
@pytest.mark.parametrize("method", ["pairs", "seg", "counter"])
def test_stats_name_the_backend_method_and_work_done(backend, method):
    lasso = solve(FIG2, AUTOMATON, PI, backend=backend, method=method)
    s = lasso.stats
    assert (s["backend"], s["method"], s["reordering"], s["numbering"]) == (backend, method, False, "bfs")
    assert s["relation_nodes"] > 0 and s["largest_set_nodes"] > 0
    # the partitions together, shared nodes once: at most their sum, at least the largest one
    assert s["relation_nodes"] <= s["partition_nodes"]
    if backend == "cudd":  # the manager's own peak: every set the engine held was live at some point
        assert s["peak_live_nodes"] >= s["largest_set_nodes"]
    else:
        assert s["peak_live_nodes"] is None
    assert s["probes"] >= 1 and s["image_ops"] > 0 and s["fixpoint_iterations"] > 0
    assert set(s["seconds"]) == {"encode", "reach", "fair", "threshold", "witness"}
    assert sum(s["image_ops_per_phase"].values()) == s["image_ops"]
    assert lasso.cost == 7


def test_dynamic_reordering_is_used_when_asked_and_changes_no_answer():
    plain = solve(FIG2, AUTOMATON, PI, "lex", backend="cudd")
    reordered = solve(FIG2, AUTOMATON, PI, "lex", backend="cudd", reordering=True)
    assert reordered.stats["reordering"] is True
    assert (reordered.cost, reordered.cost_run) == (plain.cost, plain.cost_run)


def test_autoref_managers_are_released_without_reference_cycles():
    """dd.autoref refuses to be garbage-collected before its nodes: the engine must leave no cycles."""
    import gc

    from symplan.errors import Infeasible

    gc.collect()
    gc.disable()
    try:
        solve(FIG2, AUTOMATON, PI, "lex", backend="autoref")
        with pytest.raises(Infeasible):
            solve(FIG2, AUTOMATON, parse("gather & upload"), backend="autoref")
        assert gc.collect() == 0
    finally:
        gc.enable()


def test_the_counter_reports_its_probes_domains_among_the_largest_sets(monkeypatch):
    # the counter procedure's largest sets are its probes' domains (the counter states a π-state
    # reaches), not the W it ends with: largest_set_nodes must cover every domain it built
    import symplan.symbolic.counter as counter
    from symplan.symbolic.grid_encoding import grid_encoding
    from symplan.systems.grid import grid_spec
    from symplan.workloads.grid_missions import mission

    built: list[int] = []
    domain = counter.CounterGraph.domain

    def recorded(self, layers):
        u = domain(self, layers)
        built.append(len(u))
        return u

    monkeypatch.setattr(counter.CounterGraph, "domain", recorded)
    m = mission("D")
    lasso = solve(grid_encoding(grid_spec(16, seed=5, length_period=None)), translate(specification(m.formula, m.pi)),
                  m.pi, method="counter")
    assert built and lasso.stats["largest_set_nodes"] >= max(built)
