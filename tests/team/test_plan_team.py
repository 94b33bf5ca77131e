"""``plan_team``, the team front door: arguments, propositions, engines, verification, one robot = ``plan``."""

from __future__ import annotations

import random
import sys
import types
from dataclasses import replace
from fractions import Fraction
from pathlib import Path

import pytest

import symplan
from symplan.errors import Infeasible, ModelError, SymplanError, UnknownPropositionError, VerificationError
from symplan.explicit import team as explicit_team
from symplan.systems.json_io import load_system
from symplan.team.plan import plan_team
from tests.explicit.randomized import random_system

FIG2 = load_system(Path(__file__).resolve().parents[2] / "encodings" / "examples" / "fig2.json")
MISSION = "GF gather & GF upload & GF recharge"


def test_exported_from_the_package():
    assert symplan.plan_team is plan_team
    assert symplan.TeamPlan.__name__ == "TeamPlan" and callable(symplan.verify_team)


@pytest.mark.parametrize("mode", ["suffix", "run", "lex"])
def test_one_robot_is_the_single_robot_optimum(mode):
    single = symplan.plan(FIG2, MISSION, "upload", cost=mode)  # the symbolic engine: independent of explicit
    team = plan_team({"solo": FIG2}, MISSION, "upload", engine="explicit", cost=mode)
    assert (team.cost, team.cost_run) == (single.cost, single.cost_run)
    cycle = [FIG2.index(q) for q in team.robots[0].suffix]
    assert team.team_states == 4  # a team of one is its robot's system
    assert team.period == sum(FIG2.weight(a, b) for a, b in zip(cycle, cycle[1:] + cycle[:1]))
    # a robot's own proposition means the same as the shared one in a team of one
    assert plan_team({"solo": FIG2}, "GF solo.gather & GF recharge", "solo.upload", engine="explicit",
                     cost=mode).cost == symplan.plan(FIG2, "GF gather & GF recharge", "upload", cost=mode).cost


@pytest.mark.parametrize("seed", range(20))
def test_one_random_robot_is_the_single_robot_optimum(seed):
    rng = random.Random(seed)
    ts = random_system(rng, 2, 6, 3)
    formula = rng.choice(["GF q", "true", "G (p -> X !p)", "FG !q | GF (p & q)"])
    for mode in ("suffix", "run", "lex"):
        try:
            single = symplan.plan(ts, formula, "p", engine="explicit", cost=mode)
        except (Infeasible, UnknownPropositionError) as err:
            with pytest.raises(type(err)):
                plan_team([ts], formula, "p", engine="explicit", cost=mode)
            continue
        team = plan_team([ts], formula, "p", engine="explicit", cost=mode)
        assert (team.cost, team.cost_run) == (single.cost, single.cost_run), f"seed {seed} {mode}"


def test_plan_fields_and_timings():
    plan = plan_team({"a": FIG2, "b": FIG2}, MISSION, "upload", engine="explicit")
    assert plan.verified is True and plan.cost_mode == "suffix" and plan.buchi_states >= 1
    assert set(plan.seconds) == {"translate", "plan", "verify"}
    assert [r.name for r in plan.robots] == ["a", "b"]
    doc = plan.to_json()
    assert {"status", "engine", "cost", "cost_run", "period", "robots", "team_states", "seconds",
            "verified"} <= set(doc)
    assert plan_team({"a": FIG2}, MISSION, "upload", engine="explicit", verify=False).verified is None


@pytest.mark.parametrize("kwargs, message", [
    ({"formula": 5}, "formula must be LTL text or a Formula, not int"),
    ({"formula": None}, "formula must be LTL text or a Formula, not NoneType"),
    ({"pi": None}, "pi must be a propositional formula"),
    ({"cost": "average"}, "unknown cost mode 'average'"),
    ({"engine": "fast"}, "unknown engine 'fast'; choose one of auto, symbolic, explicit"),
    ({"max_states": 0}, "max_states must be a positive integer, not 0"),
    ({"verify": "yes"}, "verify must be True or False"),
])
def test_bad_arguments_are_named(kwargs, message):
    args = {"formula": MISSION, "pi": "upload", "engine": "explicit", **kwargs}
    with pytest.raises(ModelError, match=message):
        plan_team({"a": FIG2}, **args)


@pytest.mark.parametrize("robots, message", [
    ([("a", FIG2), ("a", FIG2)], "robot name 'a' is used twice"),
    ({"car-1": FIG2}, "robot name 'car-1' is not an identifier"),
    ({}, "a team needs at least one robot"),
    ({"a": "fig2.json"}, "robot a: its system has no 'names'"),
])
def test_bad_teams_are_named(robots, message):
    with pytest.raises(ModelError, match=message):
        plan_team(robots, MISSION, "upload", engine="explicit")


@pytest.mark.parametrize("formula, pi, message", [
    ("GF r3.upload", "upload", "'r3.upload': there is no robot called 'r3' (robots: r1, r2)"),
    ("GF r1.swim", "upload", "robot r1 has no state labelled 'swim' (its propositions: gather, recharge, upload)"),
    ("GF gather", "swim", "no robot has a state labelled 'swim'"),
])
def test_unknown_propositions_name_the_robot_or_proposition(formula, pi, message):
    with pytest.raises(UnknownPropositionError) as err:
        plan_team([FIG2, FIG2], formula, pi, engine="explicit")
    assert str(err.value) == message


def _fake_symbolic(monkeypatch, solve_team):
    module = types.ModuleType("symplan.symbolic.team")
    module.solve_team = solve_team
    monkeypatch.setitem(sys.modules, "symplan.symbolic.team", module)


def test_auto_gives_a_few_small_systems_to_the_explicit_engine():
    plan = plan_team({"a": FIG2, "b": FIG2}, MISSION, "upload")
    assert plan.engine == "explicit" and plan.verified


def test_auto_gives_grids_large_teams_and_symbolic_options_to_the_symbolic_engine():
    from symplan.systems.grid import GridView, explicit_system, grid_spec
    from symplan.team.model import team_of
    from symplan.team.plan import AUTO_EXPLICIT_POSITIONS, choose_engine

    small = team_of({"a": FIG2, "b": FIG2})
    assert choose_engine("auto", small) == "explicit"
    assert choose_engine("auto", small, {"order": "blocks"}) == "symbolic"
    assert choose_engine("auto", small, {"steps": "event"}) == "symbolic"
    assert choose_engine("auto", team_of({"a": GridView(grid_spec(2)), "b": FIG2})) == "symbolic"
    # 64 states each: 4,096 positions stay explicit, a third robot makes 262,144
    grid = explicit_system(grid_spec(4))
    assert grid.num_states ** 2 == AUTO_EXPLICIT_POSITIONS
    assert choose_engine("auto", team_of({"a": grid, "b": grid})) == "explicit"
    assert choose_engine("auto", team_of({"a": grid, "b": grid, "c": grid})) == "symbolic"
    assert choose_engine("auto", team_of({"a": grid, "b": grid, "c": grid}), {"max_team_states": 9}) == "explicit"
    spec = grid_spec(4)
    plan = plan_team({"a": GridView(spec), "b": GridView(spec.corner_start(1))}, "GF a.gather & GF b.gather", "upload")
    assert plan.engine == "symbolic" and plan.verified


def test_a_missing_engine_says_so(monkeypatch):
    monkeypatch.setitem(sys.modules, "symplan.symbolic.team", None)
    with pytest.raises(SymplanError, match="the symbolic team engine is not available"):
        plan_team({"a": FIG2}, MISSION, "upload", engine="symbolic")


def test_a_plan_that_does_not_verify_is_a_verification_error(monkeypatch):
    def lying(*args, **kwargs):
        lasso = explicit_team.solve_team(*args, **kwargs)
        return replace(lasso, cost=lasso.cost - Fraction(1, 2))

    _fake_symbolic(monkeypatch, lying)
    with pytest.raises(VerificationError, match="cost is reported as"):
        plan_team({"a": FIG2, "b": FIG2}, MISSION, "upload", engine="symbolic")


def test_a_run_that_is_not_a_team_run_is_a_verification_error(monkeypatch):
    def broken(*args, **kwargs):
        lasso = explicit_team.solve_team(*args, **kwargs)
        travelling = tuple(((q, 1), x[1]) for (q, _), x in lasso.suffix)  # robot a never arrives
        return replace(lasso, suffix=travelling)

    _fake_symbolic(monkeypatch, broken)
    with pytest.raises(VerificationError, match="never arrives"):
        plan_team({"a": FIG2, "b": FIG2}, MISSION, "upload", engine="symbolic")


def test_engine_options_reach_the_engine():
    with pytest.raises(symplan.ResourceLimit, match="max_team_states = 3 "):
        plan_team([FIG2, FIG2], MISSION, "upload", engine="explicit", max_team_states=3)
