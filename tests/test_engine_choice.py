"""``engine="auto"``: the rule's choice on a grid, a uniform random graph and the testbed, and its answers."""

from __future__ import annotations

import random
from dataclasses import replace

import pytest

import symplan
from symplan.engine_choice import (ASSUMED_AVAILABLE, EXPLICIT_BYTES_PER_PRODUCT_STATE, EXPLICIT_BYTES_PER_SLOT,
                                   FAR_LOTS_PRODUCT_LIMIT, GRID_EXPLICIT_STATES, GRID_PRODUCT_LIMIT, STARTUP_PRODUCT,
                                   SURELY_FITS, SYSTEM_ARRAY_BYTES_PER_EDGE, choose, explicit_estimate, explicit_form,
                                   solve as auto_solve)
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


def test_a_uniform_random_graph_goes_to_the_explicit_engine_while_its_product_fits_in_memory():
    ts = uniform_graph(5000)
    both = ("explicit", "symbolic")
    assert choose(ts, 7, "suffix", loaded=both).engine == "explicit"
    assert choose(ts, 7, "lex", loaded=()).engine == "explicit"  # 35,000 product states: start-up is no matter
    need = explicit_estimate(ts, 7)
    fits = choose(ts, 7, "suffix", loaded=both, available=need)
    assert fits.engine == "explicit"
    mb = round(need / 1e6)
    assert fits.reason == f"explicit system, 35,000 product states, est. {mb} MB of {mb} MB available"
    short = choose(ts, 7, "suffix", loaded=both, available=need - 1)
    assert short.engine == "symbolic" and "35,000 product states" in short.reason
    assert "available: the explicit product would not fit" in short.reason
    # no fixed product limit: past the former one (16 M product states) explicit while the estimate fits
    beyond = choose(ts, 3201, "suffix", loaded=both, available=explicit_estimate(ts, 3201))
    assert beyond.engine == "explicit" and "16,005,000 product states" in beyond.reason
    assert choose(ts, 7, "average", loaded=(), available=0).engine == "explicit"  # average has only the explicit engine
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


def test_the_memory_estimate_counts_product_states_slots_and_the_arrays_not_yet_built():
    ts = uniform_graph(2000, out=4)
    edges = ts.num_edges
    assert edges == 8000
    per_buchi = EXPLICIT_BYTES_PER_PRODUCT_STATE * 2000 + EXPLICIT_BYTES_PER_SLOT * edges
    assert explicit_estimate(ts, 5) == 5 * per_buchi + SYSTEM_ARRAY_BYTES_PER_EDGE * edges
    denser = uniform_graph(2000, out=8)  # the same states, twice the edges: the product's edges double
    assert explicit_estimate(denser, 5) - explicit_estimate(ts, 5) == (5 * EXPLICIT_BYTES_PER_SLOT
                                                                       + SYSTEM_ARRAY_BYTES_PER_EDGE) * 8000
    _ = ts.arrays  # built once: a second plan of the same system does not pay for them again
    assert explicit_estimate(ts, 5) == 5 * per_buchi
    # the measured peaks the constants were fitted above (bytes per product state, engine_choice's comment)
    for successors, measured in ((3, 64), (6, 88), (12, 261), (24, 372)):
        assert EXPLICIT_BYTES_PER_PRODUCT_STATE + EXPLICIT_BYTES_PER_SLOT * successors >= measured


def test_beyond_the_sure_fit_the_machine_is_read_and_the_reason_names_both_figures(monkeypatch):
    import symplan.memory

    ts = uniform_graph(5000)
    both = ("explicit", "symbolic")
    per_buchi = EXPLICIT_BYTES_PER_PRODUCT_STATE * ts.num_states + EXPLICIT_BYTES_PER_SLOT * ts.num_edges
    big = SURELY_FITS // per_buchi + 1  # Büchi states that push the estimate past SURELY_FITS
    need = explicit_estimate(ts, big)
    assert need > SURELY_FITS >= explicit_estimate(ts, 7)
    reads: list[int] = []

    def machine(amount: int | None):
        def read() -> int | None:
            reads.append(1)
            return amount
        return read

    monkeypatch.setattr(symplan.memory, "address_space_limit", lambda: None)  # pinned: whatever ulimit the run has
    monkeypatch.setattr(symplan.memory, "available_memory", machine(need))
    assert choose(ts, 7, "suffix", loaded=both).engine == "explicit" and not reads  # under the sure fit: not read
    # under an address-space limit the machine is read even below the sure fit: the limit may be far smaller
    monkeypatch.setattr(symplan.memory, "address_space_limit", lambda: 2**30)
    monkeypatch.setattr(symplan.memory, "available_memory", machine(explicit_estimate(ts, 7) - 1))
    limited = choose(ts, 7, "suffix", loaded=both)
    assert limited.engine == "symbolic" and reads and "would not fit" in limited.reason
    monkeypatch.setattr(symplan.memory, "address_space_limit", lambda: None)
    reads.clear()
    monkeypatch.setattr(symplan.memory, "available_memory", machine(need))
    roomy = choose(ts, big, "suffix", loaded=both)
    assert roomy.engine == "explicit" and reads and roomy.reason.endswith(" available")
    monkeypatch.setattr(symplan.memory, "available_memory", machine(need - 1))
    short = choose(ts, big, "suffix", loaded=both)
    assert short.engine == "symbolic" and f"{ts.num_states * big:,} product states" in short.reason
    monkeypatch.setattr(symplan.memory, "available_memory", machine(None))  # unreadable: the assumed amount
    unknown = choose(ts, big, "suffix", loaded=both)
    assert unknown.engine == ("explicit" if need <= ASSUMED_AVAILABLE else "symbolic")
    assert "GB assumed available" in unknown.reason


def test_available_memory_is_the_machine_s_capped_by_an_address_space_limit():
    import subprocess
    import sys

    from symplan.memory import available_memory

    free = available_memory()
    assert free is None or free > 0
    code = ("import resource; from symplan.memory import available_memory; "
            "resource.setrlimit(resource.RLIMIT_AS, (2**31, 2**31)); print(available_memory())")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, check=True)
    capped = int(out.stdout)
    assert 0 < capped < 2**31  # the limit less what the interpreter has mapped already
    assert free is None or capped <= free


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
    aperiodic = grid_encoding(grid_spec(32, seed=0, length_period=None))
    choice = choose(aperiodic, d, "suffix", loaded=both)
    assert choice.engine == "explicit" and "road lengths drawn independently" in choice.reason
    # irregular lengths: explicit up to 32² (GRID_EXPLICIT_STATES) while the product fits, symbolic beyond
    side = 32
    assert side * side * 4 == GRID_EXPLICIT_STATES
    at_limit = grid_encoding(grid_spec(side, seed=0, length_period=None))
    assert choose(at_limit, d, "suffix", loaded=both).engine == "explicit"
    over = choose(grid_encoding(grid_spec(side + 1, seed=0, length_period=None)), d, "suffix", loaded=both)
    assert over.engine == "symbolic" and f"{4 * (side + 1) ** 2:,} states > {GRID_EXPLICIT_STATES:,}" in over.reason
    # the benchmark's sizes from 64² on, every mission: symbolic (its table in benchmarks/README.md)
    f_states = translate(specification(mission("F").formula, mission("F").pi)).num_states
    for n in (64, 256, 512):
        big = grid_encoding(grid_spec(n, seed=0, length_period=None))
        assert {choose(big, b, "suffix", loaded=both).engine for b in (d, f_states)} == {"symbolic"}
    f = GRID_PRODUCT_LIMIT // GRID_EXPLICIT_STATES  # Büchi states at the grid's product limit, then one more
    assert f >= f_states and choose(at_limit, f, "suffix", loaded=both).engine == "explicit"  # mission F's fit
    by_product = choose(at_limit, f + 1, "suffix", loaded=both)
    assert by_product.engine == "symbolic" and f"product states > {GRID_PRODUCT_LIMIT:,}" in by_product.reason
    # a length period as long as the side is no repetition; a shorter one is
    assert choose(grid_encoding(grid_spec(32, seed=0, length_period=32)), d, "suffix", loaded=both).engine == "explicit"
    assert choose(grid_encoding(grid_spec(64, seed=0, length_period=8)), d, "suffix", loaded=both).engine == "symbolic"
    # far lots: a lot pattern as large as the grid, explicit while the product is at most FAR_LOTS_PRODUCT_LIMIT
    # (the measured crossover lies between 32², explicit faster on A and D, and 64², symbolic as fast on A
    # and faster on D)
    a = translate(specification(mission("A").formula, mission("A").pi)).num_states
    far = grid_spec(32, seed=0, period=32, density="0.00001")
    assert len(far.pattern) == 2
    for buchi in (a, d):
        choice = choose(grid_encoding(far), buchi, "suffix", loaded=both)
        assert choice.engine == "explicit" and "lot pattern of period 32" in choice.reason
    far = grid_encoding(far)
    assert far.num_states * d <= FAR_LOTS_PRODUCT_LIMIT
    f = FAR_LOTS_PRODUCT_LIMIT // far.num_states + 1  # Büchi states that push its product past the limit
    over = choose(far, f, "suffix", loaded=both)
    assert over.engine == "symbolic" and f"product states > {FAR_LOTS_PRODUCT_LIMIT:,}" in over.reason
    far64 = grid_encoding(grid_spec(64, seed=0, period=64, density="0.00001"))
    for buchi in (a, d):
        assert far64.num_states * buchi > FAR_LOTS_PRODUCT_LIMIT
        assert choose(far64, buchi, "suffix", loaded=both).engine == "symbolic"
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
