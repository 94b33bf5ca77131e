"""``symplan team``: the JSON document, plain text, exit codes and one-line errors."""

from __future__ import annotations

import json
import sys
import types
from pathlib import Path

import pytest

from symplan.cli import main
from symplan.explicit import team as explicit_team

FIG2 = str(Path(__file__).resolve().parents[2] / "encodings" / "examples" / "fig2.json")
MISSION = "GF gather & GF upload & GF recharge"
REQUIRED = {"status", "engine", "cost", "cost_run", "period", "robots", "team_states", "seconds", "verified"}
ROADS = """
[network]
unit = "m"
initial = "i1.N"
lot_depth = 1

[intersections]
i1 = { pos = [0, 0] }
i2 = { pos = [10, 0] }

[[roads]]
name = "top"
from = "i1.E"
to = "i2.W"
length = 10

[[roads]]
name = "bottom"
from = "i1.S"
to = "i2.S"
length = 12

[[lots]]
name = "g1"
road = "top"
at = 4
props = ["gather"]

[[lots]]
name = "u1"
road = "bottom"
at = 6
props = ["upload"]
"""


def run(capsys, *argv):
    code = main(["team", *argv])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def one_line_error(err: str) -> str:
    assert err.startswith("symplan: error: ") and err.count("\n") == 1, err
    return err


def test_json_document(capsys):
    code, out, err = run(capsys, "--robot", f"a={FIG2}", "--robot", f"b={FIG2}", "-f", MISSION, "--pi", "upload",
                         "--engine", "explicit", "--json")
    assert (code, err) == (0, "")
    doc = json.loads(out)
    assert REQUIRED <= set(doc)
    assert doc["status"] == "ok" and doc["engine"] == "explicit" and doc["verified"] is True
    assert [r["name"] for r in doc["robots"]] == ["a", "b"]
    assert all(set(r) == {"name", "prefix", "suffix"} and r["suffix"] for r in doc["robots"])
    assert doc["cost_mode"] == "suffix" and doc["unit"] == 1 and doc["team_states"] > 4


def test_plain_text_names_every_robot(capsys):
    code, out, err = run(capsys, "--robot", f"car_a={FIG2}", "--robot", f"b={FIG2}", "-f", "GF car_a.recharge",
                         "--pi", "upload", "--engine", "explicit", "--cost", "lex")
    assert (code, err) == (0, "")
    assert out.startswith("cost ") and "\nperiod " in out and "cost mode lex, verified" in out
    assert "robot car_a  prefix: " in out and "robot b      prefix: " in out and out.count("(repeated)") == 2


def test_a_road_network_is_a_robot_system(capsys, tmp_path):
    roads = tmp_path / "roads.toml"
    roads.write_text(ROADS)
    code, out, _ = run(capsys, "--robot", f"car={roads}", "--robot", f"bot={FIG2}",
                       "-f", "GF car.gather & GF bot.gather", "--pi", "upload", "--engine", "explicit", "--json")
    doc = json.loads(out)
    assert code == 0 and doc["verified"] is True
    assert "g1" in doc["robots"][0]["suffix"] and "q2" in doc["robots"][1]["suffix"]  # each at its gather lot


def test_infeasible_exits_1(capsys):
    code, out, err = run(capsys, "--robot", f"a={FIG2}", "-f", "GF a.upload & FG !upload", "--pi", "upload",
                         "--engine", "explicit", "--json")
    assert code == 1 and json.loads(out)["status"] == "infeasible"


def test_auto_runs_the_explicit_engine_on_a_few_small_systems(capsys):
    # the rule (symplan.team.plan.choose_engine): a few small explicit systems → explicit
    code, out, _ = run(capsys, "--robot", f"a={FIG2}", "-f", MISSION, "--pi", "upload", "--json")
    assert code == 0 and json.loads(out)["engine"] == "explicit"


def test_auto_runs_the_symbolic_engine_on_many_positions(capsys, monkeypatch, tmp_path):
    fake = types.ModuleType("symplan.symbolic.team")
    fake.solve_team = explicit_team.solve_team  # stands in for the symbolic engine: the rule is what is tested
    monkeypatch.setitem(sys.modules, "symplan.symbolic.team", fake)
    monkeypatch.setattr("symplan.team.plan.AUTO_EXPLICIT_POSITIONS", 1)
    code, out, _ = run(capsys, "--robot", f"a={FIG2}", "-f", MISSION, "--pi", "upload", "--json")
    assert code == 0 and json.loads(out)["engine"] == "symbolic"


@pytest.mark.parametrize("robots, formula, message", [
    (["a={FIG2}", "a={FIG2}"], MISSION, "robot name 'a' is used twice"),
    (["1a={FIG2}"], MISSION, "robot name '1a' is not an identifier"),
    (["{FIG2}"], MISSION, "expected NAME=SYSTEM"),
    (["a="], MISSION, "expected NAME=SYSTEM"),
    (["a={FIG2}"], "GF b.upload", "there is no robot called 'b'"),
    (["a={FIG2}"], "GF a.swim", "robot a has no state labelled 'swim'"),
    (["a={FIG2}", "b={BLOCKING}"], MISSION, "has no outgoing edge"),
    (["a={FIG2}", "b={BROKEN}"], MISSION, "not JSON"),
    (["a={FIG2}", "b={MISSING}"], MISSION, "missing.json"),
    (["a={FIG2}", "b={BADROADS}"], MISSION, "roads.toml"),
])
def test_bad_input_is_one_line_exit_2(capsys, tmp_path, robots, formula, message):
    blocking, broken, bad_roads = tmp_path / "blocking.json", tmp_path / "broken.json", tmp_path / "roads.toml"
    blocking.write_text('{"initial": "x", "states": {"x": {}, "y": {}}, '
                        '"edges": [{"from": "x", "to": "y", "weight": 1}]}')
    broken.write_text('{"initial": "x",')
    bad_roads.write_text("[network]\nunit = 'parsec'\n")
    paths = {"FIG2": FIG2, "BLOCKING": blocking, "BROKEN": broken, "MISSING": tmp_path / "missing.json",
             "BADROADS": bad_roads}
    argv = [a for r in robots for a in ("--robot", r.format(**paths))]
    code, out, err = run(capsys, *argv, "-f", formula, "--pi", "upload", "--engine", "explicit")
    assert (code, out) == (2, "")
    assert message in one_line_error(err)


def test_a_team_too_large_is_a_resource_limit(capsys):
    code, out, err = run(capsys, "--robot", f"a={FIG2}", "--robot", f"b={FIG2}", "-f", MISSION, "--pi", "upload",
                         "--engine", "explicit", "--max-team-states", "3", "--json")
    assert code == 2 and "max_team_states = 3" in json.loads(out)["message"]
    assert "max_team_states = 3" in one_line_error(err)


def test_the_team_limit_belongs_to_the_explicit_engine(capsys):
    code, _, err = run(capsys, "--robot", f"a={FIG2}", "-f", MISSION, "--pi", "upload", "--max-team-states", "3")
    assert code == 2 and "--engine explicit" in one_line_error(err)


def test_robot_is_required(capsys):
    code, _, err = run(capsys, "-f", MISSION, "--pi", "upload")
    assert code == 2 and "--robot" in one_line_error(err)


def test_the_help_states_the_engines_default_limit(capsys):
    from symplan.cli import build_parser
    from symplan.explicit.team_system import MAX_TEAM_STATES

    team = build_parser()._subparsers._group_actions[0].choices["team"]
    assert f"(default {MAX_TEAM_STATES})" in team.format_help()
