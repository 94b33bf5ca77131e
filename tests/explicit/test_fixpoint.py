"""The fixpoint decision procedure (``procedure="fixpoint"``) against brute force, the pair table and its own parts."""

from __future__ import annotations

import random

import numpy as np
import pytest
from randomized import PIS, random_buchi, random_system

from symplan.errors import Infeasible, ResourceLimit
from symplan.explicit import solve
from symplan.explicit.dial import INF
from symplan.explicit.fixpoint import FixpointSearch
from symplan.explicit.product import build_product
from symplan.explicit.shortest_paths import SegmentGraph
from tests.oracle import brute_force_costs, check_lasso

MAX_LEN = 8
N_CASES = 320
KEY = {"suffix": lambda l: l.cost, "run": lambda l: l.cost_run, "lex": lambda l: (l.cost, l.cost_run)}


def _solve(*args, **kw):
    try:
        return solve(*args, **kw)
    except Infeasible:
        return None


def _both_procedures(system, automaton, pi, where):
    """Return the fixpoint procedure's plans in every mode, each equal in cost to the pair table's and checked.

    A mode where one procedure plans, the other must too (else both find no run)."""
    plans = []
    for mode in ("suffix", "run", "lex"):
        ref = _solve(system, automaton, pi, mode, procedure="pairs")
        got = _solve(system, automaton, pi, mode, procedure="fixpoint")
        assert (ref is None) == (got is None), f"{where} {mode}"
        if got is None:
            continue
        assert KEY[mode](got) == KEY[mode](ref), f"{where} {mode}: fixpoint {KEY[mode](got)}, pairs {KEY[mode](ref)}"
        check_lasso(system, automaton, pi, got)
        plans.append(got)
    return plans


@pytest.mark.parametrize("block", range(4))
def test_fixpoint_matches_brute_force(block):
    feasible = long_runs = 0
    for seed in range(block * N_CASES // 4, (block + 1) * N_CASES // 4):
        rng = random.Random(seed)
        system, automaton, pi = random_system(rng, 2, 5, 3), random_buchi(rng), rng.choice(PIS)
        brute = brute_force_costs(system, automaton, pi, MAX_LEN)
        for mode in ("suffix", "run", "lex"):
            lasso = _solve(system, automaton, pi, mode, procedure="fixpoint")
            if lasso is None:
                assert brute[mode] is None, f"seed {seed} {mode}: fixpoint infeasible, brute force {brute[mode]}"
                continue
            assert lasso.stats["procedure"] == "fixpoint"
            feasible += mode == "suffix"
            c, c_run = check_lasso(system, automaton, pi, lasso)
            got = c if mode == "suffix" else c_run
            if mode == "lex":
                assert brute["suffix"] is None or c <= brute["suffix"], f"seed {seed} lex: C {c} > {brute['suffix']}"
            if len(lasso.prefix) + len(lasso.suffix) <= MAX_LEN:
                assert got == brute[mode], f"seed {seed} {mode}: fixpoint {got}, brute force {brute[mode]}"
            else:
                long_runs += 1
                assert brute[mode] is None or got <= brute[mode], f"seed {seed} {mode}: {got} > {brute[mode]}"
    assert long_runs <= 0.1 * 3 * N_CASES / 4
    assert feasible >= 10


@pytest.mark.parametrize("block", range(3))
def test_fixpoint_matches_the_pair_table_on_larger_systems(block):
    """20–120 states, up to 4 automaton states: long segments, many probes, several ν-iterations."""
    compared = 0
    for seed in range(block * 30, (block + 1) * 30):
        rng = random.Random(1000 + seed)
        system, automaton, pi = random_system(rng, 20, 120, 3), random_buchi(rng, 4), rng.choice(PIS)
        compared += len(_both_procedures(system, automaton, pi, f"seed {seed}"))
    assert compared >= 30


def test_backward_search_gives_the_least_segment_into_the_targets():
    """One backward search from a target set = the minimum over the pair table's segments into it."""
    checked = 0
    for seed in range(60):
        rng = random.Random(seed)
        system, automaton, pi = random_system(rng, 4, 30, 3), random_buchi(rng, 3), rng.choice(PIS)
        prod = build_product(system, automaton, pi)
        fs = FixpointSearch(prod)
        if fs.ns == 0:
            continue
        seg = SegmentGraph(prod).segments()
        targets = np.array([rng.random() < 0.5 for _ in range(fs.ns)])
        tau = rng.randint(1, 20)
        hits = fs._search(targets, tau, True)
        for through_f, (a, b, c) in ((False, (seg.a0, seg.b0, seg.c0)), (True, (seg.a1, seg.b1, seg.c1))):
            want = np.full(fs.ns, INF, dtype=np.int64)
            into = targets[b] & (c <= tau)
            np.minimum.at(want, a[into], c[into])
            got = hits[1::2] if through_f else np.minimum(hits[0::2], hits[1::2])
            got = np.where(got <= tau, got, INF)
            assert (got == want).all(), f"seed {seed}, F {through_f}"
        checked += 1
    assert checked >= 30


def test_the_searches_honour_their_work_limit():
    rng = random.Random(7)
    while True:
        system, automaton, pi = random_system(rng, 30, 60, 3), random_buchi(rng), rng.choice(PIS)
        prod = build_product(system, automaton, pi)
        if prod.pi.any():
            break
    fs = FixpointSearch(prod, max_steps=1)
    with pytest.raises(ResourceLimit):
        fs.fair(10**6)


def test_an_unknown_procedure_is_refused():
    rng = random.Random(0)
    system, automaton, pi = random_system(rng), random_buchi(rng), rng.choice(PIS)
    with pytest.raises(ValueError, match="procedure"):
        solve(system, automaton, pi, "suffix", procedure="bisect")


def test_a_layer_of_dead_ends_with_many_distinct_weights():
    """Regression: the pair table's layered search crashed (IndexError) when a whole cost layer
    had no out-edges and the weights had more than 16 distinct values (the exact testbed's team)."""
    from fractions import Fraction

    from symplan.systems.ts import WeightedTS

    rng = random.Random(290)
    n = rng.randint(3, 8)
    labels = tuple(frozenset(x for x in ("p", "q") if rng.random() < 0.4) for _ in range(n))
    edges = []
    for u in range(n):
        for v in sorted(rng.sample(range(n), rng.randint(1, min(3, n)))):
            edges.append((u, v, Fraction(rng.randint(1, 60))))
    ts = WeightedTS(tuple(f"q{i}" for i in range(n)), 0, labels, tuple(edges))
    automaton, pi = random_buchi(rng), rng.choice(PIS)
    for mode in ("suffix", "run", "lex"):
        table = _solve(ts, automaton, pi, mode, procedure="pairs", dense_entries=0, initial_limit=1)
        fix = _solve(ts, automaton, pi, mode, procedure="fixpoint")
        assert (table is None) == (fix is None)
        if fix is not None:
            assert KEY[mode](table) == KEY[mode](fix)


@pytest.mark.parametrize("variant", ["rows", "slices", "costs", "int64", "check first", "check never"])
def test_the_search_variants_give_the_same_plans(monkeypatch, variant):
    """The backward searches list edges slot by slot, expand large buckets a slice at a time, split
    width-1 buckets by weight class and keep int32 costs; each alternative (row by row, no
    slices, a cost per edge, int64 costs) must give the same optimum and the very same lasso.
    The fair-cycle check, asked after a few failed probes, may be asked at once or never: the
    same plans, the same infeasible instances."""
    from symplan.explicit import dial, fixpoint

    cases = []
    for seed in range(24):
        rng = random.Random(5000 + seed)
        system, automaton, pi = random_system(rng, 10, 80, 3), random_buchi(rng, 4), rng.choice(PIS)
        for mode in ("suffix", "run", "lex"):
            cases.append((seed, mode, system, automaton, pi, _solve(system, automaton, pi, mode, procedure="fixpoint")))
    setting = {"rows": (dial, "SLOTS", 0), "slices": (dial, "CHUNK_LABELS", 1), "costs": (dial, "CLASS_MASKS", 0),
               "int64": (dial, "NARROW_COSTS", False), "check first": (fixpoint, "FEASIBLE_AFTER", 1),
               "check never": (fixpoint, "FEASIBLE_AFTER", 10**9)}[variant]
    monkeypatch.setattr(*setting)
    planned = infeasible = 0
    for seed, mode, system, automaton, pi, ref in cases:
        got = _solve(system, automaton, pi, mode, procedure="fixpoint")
        assert (ref is None) == (got is None), f"seed {seed} {mode}"
        if got is None:
            infeasible += 1
            continue
        assert (got.cost, got.cost_run) == (ref.cost, ref.cost_run), f"seed {seed} {mode}"
        assert (got.prefix, got.suffix) == (ref.prefix, ref.suffix), f"seed {seed} {mode}"
        planned += 1
    assert planned >= 20 and infeasible >= 3


def test_weights_past_int32_costs_plan_as_the_pair_table_does():
    """Weights of 10⁹ beside small ones: the cheapest F-segment is searched within int32 costs first,
    then (none there) up to the upper bound; probes past int32 costs switch the label array to int64."""
    from fractions import Fraction

    from symplan.systems.ts import WeightedTS

    compared = wide = 0
    for seed in range(40):
        rng = random.Random(7000 + seed)
        n = rng.randint(3, 12)
        labels = tuple(frozenset(x for x in ("p", "q") if rng.random() < 0.4) for _ in range(n))
        edges = []
        for u in range(n):
            for v in sorted(rng.sample(range(n), rng.randint(1, min(3, n)))):
                edges.append((u, v, Fraction(rng.choice((1, 2, 10**9, 10**9)))))
        ts = WeightedTS(tuple(f"q{i}" for i in range(n)), 0, labels, tuple(edges))
        automaton, pi = random_buchi(rng, 3), rng.choice(PIS)
        for fix in _both_procedures(ts, automaton, pi, f"seed {seed}"):
            assert fix.stats["procedure"] == "fixpoint"
            compared += 1
            wide += fix.cost >= 2**31
    assert compared >= 20 and wide >= 3
