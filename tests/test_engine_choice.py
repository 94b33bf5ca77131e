"""``engine="auto"``: the rule's choice on a grid, a uniform random graph and the testbed, and its answers."""

from __future__ import annotations

import random
from dataclasses import replace

import pytest

import symplan
from symplan.engine_choice import (EXPLICIT_PRODUCT_LIMIT, FAR_LOTS_PRODUCT_LIMIT, GRID_EXPLICIT_STATES,
                                   GRID_PRODUCT_LIMIT, STARTUP_PRODUCT, choose, explicit_form, solve as auto_solve)
from symplan.errors import ModelError
from symplan.explicit import solve as explicit_solve
from symplan.ltl.parse import parse
from symplan.ltl.translate import translate
from symplan.symbolic.grid_encoding import grid_encoding
from symplan.systems.builder import SystemBuilder
from symplan.systems.grid import GridView, explicit_system, grid_spec
from symplan.verify import check, specification
from symplan.workloads.cases import load_missions
from symplan.workloads.grid_missions import mission


def uniform_graph(n: int, out: int = 3, seed: int = 1) -> symplan.WeightedTS:
    """A seeded uniform random graph: ``out`` successors per state, weights 1..5, u on a tenth."""
    rng = random.Random(seed)
    b = SystemBuilder()
    for i in range(n):
        b.add_state(f"s{i}", ("u",) if i % 10 == 0 else ())
    for i in range(n):
        for j in rng.sample(range(n), out):
            b.add_edge(f"s{i}", f"s{j}", rng.randint(1, 5))
    b.set_initial("s0")
    return b.build()


def test_a_grid_encoding_goes_to_the_symbolic_engine_and_its_explicit_form_to_the_explicit_one():
    spec = grid_spec(16, seed=0)
    m = mission("D")
    automaton = translate(specification(m.formula, m.pi))
    assert choose(grid_encoding(spec), automaton.num_states, "suffix").engine == "symbolic"
    assert choose(explicit_system(spec), automaton.num_states, "suffix").engine == "explicit"
    lasso = auto_solve(grid_encoding(spec), automaton, m.pi, "lex")
    ref = explicit_solve(explicit_system(spec), automaton, m.pi, "lex")
    assert lasso.stats["engine"] == "symbolic" and "GridEncoding" in lasso.stats["engine_choice"]
    assert (lasso.cost, lasso.cost_run) == (ref.cost, ref.cost_run)


def test_a_uniform_random_graph_goes_to_the_explicit_engine_until_its_product_is_too_large():
    ts = uniform_graph(5000)
    both = ("explicit", "symbolic")
    assert choose(ts, 7, "suffix", loaded=both).engine == "explicit"
    assert choose(ts, 7, "lex", loaded=()).engine == "explicit"  # 35,000 product states: start-up is no matter
    over = EXPLICIT_PRODUCT_LIMIT // ts.num_states + 1  # Büchi states that push the product past the limit
    big = choose(ts, over, "suffix", loaded=both)
    assert big.engine == "symbolic" and f"{ts.num_states * over:,} product states" in big.reason
    assert choose(ts, over - 1, "suffix", loaded=both).engine == "explicit"
    assert choose(ts, over, "average", loaded=()).engine == "explicit"  # average has only the explicit engine
    # a small one: the engine that is already loaded, or the one that starts faster
    small = uniform_graph(500)
    assert choose(small, 7, "suffix", loaded=()).engine == "symbolic"
    assert choose(small, 7, "suffix", loaded=("symbolic",)).engine == "symbolic"
    assert choose(small, 7, "suffix", loaded=both).engine == "explicit"
    assert choose(small, STARTUP_PRODUCT // 500 + 1, "suffix", loaded=()).engine == "explicit"
    result = symplan.plan(small, "GF u", "u", cost="run")
    assert result.engine_choice and result.verified
    assert result.cost_run == symplan.plan(small, "GF u", "u", cost="run", engine="symbolic").cost_run
    assert result.cost_run == symplan.plan(small, "GF u", "u", cost="run", engine="explicit").cost_run


def test_the_testbed_goes_to_the_engine_that_starts_faster_unless_the_explicit_one_is_loaded():
    missions = load_missions()
    system = symplan.load_system(missions.system)
    for case in missions.cases:  # 26 states × at most 29 Büchi states
        automaton = translate(specification(parse(case.formula), parse(case.pi)))
        assert choose(system, automaton.num_states, "suffix", loaded=()).engine == "symbolic", case.case
        assert choose(system, automaton.num_states, "lex", loaded=("explicit",)).engine == "explicit", case.case
        assert choose(system, automaton.num_states, "average", loaded=()).engine == "explicit", case.case


@pytest.mark.parametrize("cost", ["suffix", "lex", "average"])
def test_the_testbed_cases_plan_alike_under_auto(cost):
    missions = load_missions()
    system = symplan.load_system(missions.system)
    for case in missions.cases[:3]:
        result = symplan.plan(system, case.formula, case.pi, cost=cost)
        assert result.verified and result.engine_choice, case.case
        assert ("average" in result.engine_choice) == (cost == "average")
        named = symplan.plan(system, case.formula, case.pi, cost=cost, engine="explicit")
        assert (result.cost, result.cost_run, named.engine_choice) == (named.cost, named.cost_run, None)


def test_a_grid_that_does_not_repeat_goes_to_the_explicit_engine_while_small():
    d = translate(specification(mission("D").formula, mission("D").pi)).num_states
    both = ("explicit", "symbolic")
    aperiodic = grid_encoding(grid_spec(64, seed=0, length_period=None))
    choice = choose(aperiodic, d, "suffix", loaded=both)
    assert choice.engine == "explicit" and "road lengths drawn independently" in choice.reason
    # irregular lengths: explicit up to 256² (GRID_EXPLICIT_STATES) while the product fits, symbolic beyond
    side = 256
    assert side * side * 4 == GRID_EXPLICIT_STATES
    at_limit = grid_encoding(grid_spec(side, seed=0, length_period=None))
    assert choose(at_limit, d, "suffix", loaded=both).engine == "explicit"
    over = choose(grid_encoding(grid_spec(side + 1, seed=0, length_period=None)), d, "suffix", loaded=both)
    assert over.engine == "symbolic" and f"{4 * (side + 1) ** 2:,} states > {GRID_EXPLICIT_STATES:,}" in over.reason
    f = GRID_PRODUCT_LIMIT // GRID_EXPLICIT_STATES  # Büchi states at the grid's product limit, then one more
    assert f >= 14 and choose(at_limit, f, "suffix", loaded=both).engine == "explicit"  # mission F's 14 fit
    by_product = choose(at_limit, f + 1, "suffix", loaded=both)
    assert by_product.engine == "symbolic" and f"product states > {GRID_PRODUCT_LIMIT:,}" in by_product.reason
    # a length period as long as the side is no repetition; a shorter one is
    assert choose(grid_encoding(grid_spec(32, seed=0, length_period=32)), d, "suffix", loaded=both).engine == "explicit"
    assert choose(grid_encoding(grid_spec(64, seed=0, length_period=8)), d, "suffix", loaded=both).engine == "symbolic"
    # far lots: a lot pattern as large as the grid, explicit while the product is at most FAR_LOTS_PRODUCT_LIMIT
    # (the measured crossover lies between 64², explicit faster on A and D, and 128², symbolic faster on both)
    a = translate(specification(mission("A").formula, mission("A").pi)).num_states
    far = grid_spec(64, seed=0, period=64, density="0.00001")
    assert len(far.pattern) == 2
    for buchi in (a, d):
        choice = choose(grid_encoding(far), buchi, "suffix", loaded=both)
        assert choice.engine == "explicit" and "lot pattern of period 64" in choice.reason
    far = grid_encoding(far)
    assert far.num_states * d <= FAR_LOTS_PRODUCT_LIMIT
    f = FAR_LOTS_PRODUCT_LIMIT // far.num_states + 1  # Büchi states that push its product past the limit
    over = choose(far, f, "suffix", loaded=both)
    assert over.engine == "symbolic" and f"product states > {FAR_LOTS_PRODUCT_LIMIT:,}" in over.reason
    far128 = grid_encoding(grid_spec(128, seed=0, period=128, density="0.00001"))
    for buchi in (a, d):
        assert far128.num_states * buchi > FAR_LOTS_PRODUCT_LIMIT
        assert choose(far128, buchi, "suffix", loaded=both).engine == "symbolic"
    # 512² far lots as the benchmark builds them (grid_spec caps the period: the pattern is replaced)
    far512 = replace(grid_spec(512, seed=0), period=512, pattern=((0, 0, 3, "gather"), (511, 511, 0, "upload")))
    assert choose(grid_encoding(far512), a, "suffix", loaded=both).engine == "symbolic"
    # small: the start-up rule, as for an explicit system
    tiny = grid_encoding(grid_spec(16, seed=0, length_period=None))
    assert choose(tiny, d, "suffix", loaded=()).engine == "symbolic"
    assert choose(tiny, d, "suffix", loaded=both).engine == "explicit"
    assert choose(tiny, d, "average", loaded=()).engine == "explicit"


def test_auto_on_a_grid_it_gives_the_explicit_engine_plans_it_as_both_engines_do():
    import symplan.symbolic

    spec = grid_spec(12, seed=3, length_period=None)
    m = mission("A")
    automaton = translate(specification(m.formula, m.pi))
    for cost in ("suffix", "lex"):
        lasso = auto_solve(grid_encoding(spec), automaton, m.pi, cost)
        assert lasso.stats["engine"] == "explicit" and "built from the grid" in lasso.stats["engine_choice"]
        sym = symplan.symbolic.solve(grid_encoding(spec), automaton, m.pi, cost)
        # what the mode optimizes agrees (C for suffix, whose prefix — and so C′ — each engine picks its own way)
        optimized = (lambda r: (r.cost,)) if cost == "suffix" else (lambda r: (r.cost, r.cost_run))
        assert optimized(lasso) == optimized(sym)
        assert not check(GridView(spec), m.formula, m.pi, lasso)
    with pytest.raises(ModelError, match="explicit engine cannot plan"):
        explicit_form(object())
