"""The symbolic team engine: its encoding is ``Team.moves``, it agrees with the explicit engine and the oracle.

1. ``TeamEncoding`` decoded bit by bit is the team system of ``symplan.team.model``: every team
   state of the encoded domain, its labels, and every team edge with its weight, in every variable
   order (the relation is never compared with the explicit engine's, only with the definition).
2. On 300 seeded random teams (2–3 robots, every cost mode) both engines give the same optimum,
   the same "infeasible", the same number of reachable team states, and the symbolic plan passes
   the independent team checker; a subset is proved optimal by the brute-force oracle directly.
3. Road grids (``GridView``, each robot on its own arithmetic encoding) and mixed teams plan as
   their explicit forms do; a team too large for its memory limit is a ``ResourceLimit``.
"""

from __future__ import annotations

import random
from functools import lru_cache
from itertools import product

import dd.cudd
import pytest
from random_teams import FORMULAS, PIS, random_team
from team_oracle import TeamProduct, feasible, has_fair_cycle, in_units

from symplan.errors import Infeasible, ResourceLimit
from symplan.explicit.team import solve_team as explicit_solve
from symplan.ltl.parse import parse, parse_propositional
from symplan.ltl.translate import translate
from symplan.symbolic.layout import Layout
from symplan.symbolic.team import ORDERS, solve_team
from symplan.symbolic.team_encoding import STEPS, TeamEncoding
from symplan.systems.grid import GridView, explicit_system, grid_spec
from symplan.team.model import team_of
from symplan.team.plan import plan_team
from symplan.team.result import TeamPlan, period, robot_runs
from symplan.team.verify import check_team
from symplan.verify import specification

N_AGREE, AGREE_BLOCKS = 300, 6
N_ORACLE = 60


@lru_cache(maxsize=None)
def _automaton(formula: str, pi: str):
    return translate(specification(parse(formula), parse_propositional(pi)))


def _plan(team, lasso, mode) -> TeamPlan:
    return TeamPlan(robot_runs(team, lasso.prefix, lasso.suffix), lasso.cost, lasso.cost_run,
                    period(team, lasso.suffix) * team.unit, mode, "symbolic", None, 0, lasso.team_states, {})


# -- 1. the encoding is the definition --------------------------------------------------------
def _decode(layout, enc, u, copies):
    names = [b for c in copies for f in layout.system_fields for b in layout.field_bits(f.name, c)]
    out = set()
    for a in layout.bdd.pick_iter(u, care_vars=names):
        got = tuple(enc.team_state(enc.state_index(layout.system_values(layout.decode(a, c)))) for c in copies)
        out.add(got if len(got) > 1 else got[0])
    return out


def _domain(team, enc):
    """Every team state the encoding can hold: q_i < n_i, r_i < W_i."""
    per_robot = [[(q, r) for q in range(m.num_states) for r in range(m.max_weight)] for m in enc.members]
    return set(product(*per_robot))


def _team_moves(enc, steps, domain, layout, valid, valid_nxt):
    """Return the encoding's team edges (x, y, w); in time units, unit steps chained through silent codes."""
    unit = set()
    for w, r in enc.relation(layout).items():
        unit |= {(x, y, w) for x, y in _decode(layout, enc, r & valid & valid_nxt, ("cur", "nxt"))}
    if steps == "event":
        return unit
    after: dict = {}
    for x, y, w in unit:
        assert w == 1
        after.setdefault(x, set()).add(y)

    def silent(x):
        return all(r > 0 for _, r in x)

    edges = set()
    for x in domain:
        if silent(x):
            # between arrivals time just passes: one successor, every robot one unit nearer
            assert after.get(x, set()) <= {tuple((q, r - 1) for q, r in x)}, x
            continue
        for y in after.get(x, ()):
            w = 1
            while silent(y):
                (y,) = after[y]
                w += 1
            edges.add((x, y, w))
    return edges


@pytest.mark.parametrize("steps", STEPS)
@pytest.mark.parametrize("order", ORDERS)
@pytest.mark.parametrize("seed", range(12))
def test_the_encoding_is_the_team_system_of_the_definition(seed, order, steps):
    team = random_team(random.Random(seed))
    enc = TeamEncoding(team, order=order, steps=steps)
    layout = Layout(dd.cudd.BDD(), enc.fields, 0, bit_order=enc.bit_order)
    valid = enc.valid(layout)
    valid_nxt = layout.bdd.let(layout.cur_to_nxt, valid)
    domain = _domain(team, enc)
    assert _decode(layout, enc, valid, ("cur",)) == domain
    assert _decode(layout, enc, enc.initial(layout), ("cur",)) == {team.initial}
    for prop in sorted(team.propositions):
        want = {x for x in domain if prop in team.label(x)}
        assert _decode(layout, enc, enc.label(layout, prop) & valid, ("cur",)) == want, prop
    want_silent = {x for x in domain if all(r > 0 for _, r in x)} if steps == "unit" else set()
    assert _decode(layout, enc, enc.silent(layout) & valid, ("cur",)) == want_silent
    want_edges = {(x, y, w) for x in domain - want_silent for y, w in team.moves(x)}
    assert _team_moves(enc, steps, domain, layout, valid, valid_nxt) == want_edges, f"seed {seed}"


# -- 2. against the explicit engine and the oracle ----------------------------------------------
@pytest.mark.parametrize("block", range(AGREE_BLOCKS))
def test_both_team_engines_agree(block):
    """Same optimum, same infeasibility, same reachable team states; every variable order and both steps take part."""
    both = 0
    for seed in range(block * N_AGREE // AGREE_BLOCKS, (block + 1) * N_AGREE // AGREE_BLOCKS):
        rng = random.Random(10_000 + seed)
        team = random_team(rng)
        formula, pi_text = rng.choice(FORMULAS), rng.choice(PIS)
        automaton, pi = _automaton(formula, pi_text), parse_propositional(pi_text)
        order, steps = ORDERS[seed % len(ORDERS)], STEPS[seed // len(ORDERS) % len(STEPS)]
        where = f"seed {seed} ({order}, {steps}): {formula!r}, pi {pi_text!r}"
        for mode in ("suffix", "run", "lex"):
            try:
                want = explicit_solve(team, automaton, pi, mode)
            except Infeasible:
                want = None
            try:
                got = solve_team(team, automaton, pi, mode, order=order, steps=steps)
            except Infeasible:
                assert want is None, f"{where} {mode}: symbolic infeasible, explicit planned"
                continue
            assert want is not None, f"{where} {mode}: symbolic planned, explicit infeasible"
            assert got.team_states == want.team_states, where
            if mode in ("suffix", "lex"):
                assert got.cost == want.cost, f"{where} {mode}"
            if mode in ("run", "lex"):
                assert got.cost_run == want.cost_run, f"{where} {mode}"
            assert check_team(team, formula, pi, _plan(team, got, mode)) == [], f"{where} {mode}"
            both += 1
    assert both >= N_AGREE // AGREE_BLOCKS  # most instances have plans: the comparison has teeth


@pytest.mark.parametrize("block", range(2))
def test_the_symbolic_team_engine_is_optimal_by_the_oracle(block):
    for seed in range(block * N_ORACLE // 2, (block + 1) * N_ORACLE // 2):
        rng = random.Random(seed)
        team = random_team(rng)
        formula, pi_text = rng.choice(FORMULAS), rng.choice(PIS)
        automaton, pi = _automaton(formula, pi_text), parse_propositional(pi_text)
        oracle = TeamProduct(team, automaton, pi)
        c_star = None
        for mode in ("suffix", "run", "lex"):
            try:
                lasso = solve_team(team, automaton, pi, mode)
            except Infeasible:
                assert not has_fair_cycle(oracle), f"seed {seed}: infeasible, the oracle has a run"
                break
            c, c_run = in_units(team, lasso.cost), in_units(team, lasso.cost_run)
            value = c if mode == "suffix" else c_run
            c_star = c if mode == "suffix" else c_star
            assert lasso.team_states == len(oracle.team_states)
            assert feasible(oracle, mode, value, c_star) and not feasible(oracle, mode, value - 1, c_star), \
                f"seed {seed} {mode}: {value} is not the optimum"


# -- 3. road grids, mixed teams, limits --------------------------------------------------------
GRID_MISSION = "GF r1.gather & GF r2.gather"


@pytest.mark.parametrize("mode", ["suffix", "run", "lex"])
def test_robots_on_road_grids_plan_as_their_explicit_systems(mode):
    spec = grid_spec(3, seed=2)
    robots = {"r1": GridView(spec), "r2": GridView(spec.corner_start(1))}
    symbolic = plan_team(robots, GRID_MISSION, "upload", engine="symbolic", cost=mode)
    explicit = plan_team({"r1": explicit_system(spec), "r2": explicit_system(spec.corner_start(1))},
                         GRID_MISSION, "upload", engine="explicit", cost=mode)
    assert symbolic.verified and explicit.verified
    assert (symbolic.cost if mode != "run" else symbolic.cost_run) == \
        (explicit.cost if mode != "run" else explicit.cost_run)
    assert symbolic.team_states == explicit.team_states


def test_a_team_mixes_grid_and_explicit_robots():
    spec = grid_spec(3, seed=5)
    mixed = {"r1": GridView(spec.corner_start(2)), "r2": explicit_system(spec.corner_start(3))}
    plan = plan_team(mixed, GRID_MISSION, "upload")
    want = plan_team(mixed, GRID_MISSION, "upload", engine="explicit")
    assert plan.engine == "symbolic" and plan.verified and plan.cost == want.cost
    assert plan.run_of("r1").prefix[0] == "i2_0S" and plan.run_of("r2").prefix[0] == "i0_2N"


def test_robots_on_one_grid_with_distinct_starts_share_the_work():
    spec = grid_spec(4, seed=1)
    one = plan_team({"r1": GridView(spec)}, "GF r1.gather", "upload")
    two = plan_team({"r1": GridView(spec), "r2": GridView(spec.corner_start(1))}, "GF r1.gather", "upload")
    assert two.verified and two.cost <= one.cost


def test_a_team_beyond_the_memory_limit_is_a_resource_limit():
    spec = grid_spec(8, seed=0)
    robots = team_of({f"r{i + 1}": GridView(spec.corner_start(i)) for i in range(3)})
    automaton = _automaton("GF r1.gather & GF r2.gather & GF r3.gather", "upload")
    with pytest.raises(ResourceLimit, match="ran out of memory"):
        solve_team(robots, automaton, parse_propositional("upload"), max_memory=8 * 1024**2)


def test_an_unknown_variable_order_is_refused():
    with pytest.raises(ValueError, match="unknown team variable order"):
        TeamEncoding(random_team(random.Random(0)), order="spiral")


def test_an_option_of_the_explicit_engine_is_refused_by_name():
    from symplan.errors import ModelError

    with pytest.raises(ModelError, match="unknown option.*max_team_states"):
        plan_team([explicit_system(grid_spec(2))] * 2, "GF r1.gather", "upload", engine="symbolic", max_team_states=9)


@pytest.mark.parametrize("mode", ["suffix", "run", "lex"])
def test_three_robots_take_the_counter_by_the_rule_and_two_the_pair_table(mode):
    spec = grid_spec(3, seed=3)
    key = {"suffix": lambda p: p.cost, "run": lambda p: p.cost_run, "lex": lambda p: (p.cost, p.cost_run)}[mode]
    for k, method in ((2, "pairs"), (3, "counter")):
        robots = team_of({f"r{i + 1}": GridView(spec.corner_start(i)) for i in range(k)})
        formula = " & ".join(f"GF r{i + 1}.gather" for i in range(k))
        automaton, pi = _automaton(formula, "upload"), parse_propositional("upload")
        got = solve_team(robots, automaton, pi, mode)
        assert (got.stats["method"], got.stats["method_rule"]) == (method, "rule"), k
        other = solve_team(robots, automaton, pi, mode, method="pairs" if method == "counter" else "counter")
        assert key(got) == key(other), k
        assert check_team(robots, formula, pi, _plan(robots, got, mode)) == [], k
