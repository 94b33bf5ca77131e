"""`symplan plan`: the JSON document of docs/cli.md, exit codes, one-line errors and warnings."""

from __future__ import annotations

import importlib
import json
import subprocess
import sys
from pathlib import Path

import pytest

from symplan.cli import main

sys.path.insert(0, str(Path(__file__).resolve().parent))
from test_plan_api import brute_force_solve  # noqa: E402  (the reference engine of the API tests)

FIG2 = str(Path(__file__).resolve().parents[1] / "encodings" / "examples" / "fig2.json")
MISSION = "GF gather & GF upload & GF recharge"
GF_RECHARGE_HOA = """HOA: v1
States: 2
Start: 0
AP: 1 "recharge"
acc-name: Buchi
Acceptance: 1 Inf(0)
--BODY--
State: 0
[0] 1
[!0] 0
State: 1 {0}
[0] 1
[!0] 0
--END--
"""


@pytest.fixture
def fake_engines(monkeypatch):
    for name in ("explicit", "symbolic"):
        module = importlib.import_module(f"symplan.{name}")
        monkeypatch.setattr(module, "solve", brute_force_solve, raising=False)


def run(capsys, *argv):
    code = main(list(argv))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_json_document_as_in_the_contract(capsys, fake_engines, tmp_path):
    hoa = tmp_path / "gf_recharge.hoa"
    hoa.write_text(GF_RECHARGE_HOA)
    code, out, err = run(capsys, "plan", FIG2, "--automaton", str(hoa), "--pi", "upload", "--engine", "explicit", "--json")
    assert (code, err) == (0, "")
    doc = json.loads(out)
    assert doc["status"] == "ok" and doc["engine"] == "explicit" and doc["verified"] is True
    assert doc["cost"] == 7 and doc["cost_run"] == 7
    assert doc["prefix"][:1] == ["q0"] or doc["suffix"][0] == "q0"
    assert (doc["buchi_states"], doc["product_states"], doc["reachable_states"]) == (2, 8, 4)
    assert {"translate", "plan"} <= set(doc["seconds"])


def test_human_summary(capsys, fake_engines, tmp_path):
    hoa = tmp_path / "gf_recharge.hoa"
    hoa.write_text(GF_RECHARGE_HOA)
    code, out, err = run(capsys, "plan", FIG2, "--automaton", str(hoa), "--pi", "upload", "--engine", "explicit")
    assert code == 0
    lines = out.splitlines()
    assert lines[0].startswith("cost 7 ") and lines[1].startswith("cost_run 7 ")
    assert lines[2].startswith("prefix: ") and lines[3].startswith("suffix: ")
    assert "verified" in out and "2 Büchi states, 8 product states, 4 reachable" in out


def test_infeasible_exits_1(capsys, fake_engines, tmp_path):
    hoa = tmp_path / "gf_recharge.hoa"
    hoa.write_text(GF_RECHARGE_HOA)
    argv = ["plan", FIG2, "--automaton", str(hoa), "--pi", "gather & upload", "--engine", "explicit"]
    code, out, err = run(capsys, *argv)
    assert (code, out) == (1, "")
    assert err == "symplan: no run of the system satisfies the specification\n"
    code, out, err = run(capsys, *argv, "--json")
    assert code == 1
    assert json.loads(out) == {"status": "infeasible", "message": "no run of the system satisfies the specification"}


def test_duplicate_edges_warn_on_one_stderr_line(capsys, fake_engines, tmp_path):
    system = json.loads(Path(FIG2).read_text())
    system["edges"].append({"from": "q0", "to": "q2", "weight": 5})
    path = tmp_path / "dup.json"
    path.write_text(json.dumps(system))
    hoa = tmp_path / "gf_recharge.hoa"
    hoa.write_text(GF_RECHARGE_HOA)
    code, out, err = run(capsys, "plan", str(path), "--automaton", str(hoa), "--pi", "upload", "--engine", "explicit", "--json")
    assert code == 0 and json.loads(out)["cost"] == 7  # the cheaper q0 -> q2 (2) was kept
    assert err == (
        f"symplan: warning: {path}: edge 'q0' -> 'q2' is given 2 times (weights 2, 5); keeping the smallest, 2\n"
    )


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--formula", "GF gather", "--pi", "lot"],
         "unknown proposition 'lot'; the system's propositions are 'gather', 'recharge', 'upload'"),
        (["--formula", "GF (gather", "--pi", "upload"], "at column"),
        (["--formula", "GF gather", "--pi", "F upload"], "--pi must be propositional"),
        (["--pi", "upload"], "give the mission with either --formula or --automaton"),
        (["--pi", "upload", "-f", "GF gather", "--automaton", "x.hoa"], "give the mission with either --formula"),
        (["--formula", "GF gather"], "the following arguments are required: --pi"),
        (["--formula", "GF gather", "--pi", "upload", "--engine", "quantum"], "invalid choice: 'quantum'"),
        (["--formula", "GF gather", "--pi", "upload", "--cost", "mean"], "invalid choice: 'mean'"),
    ],
)
def test_bad_input_exits_2_with_one_line(capsys, fake_engines, argv, message):
    code, out, err = run(capsys, "plan", FIG2, *argv)
    assert (code, out) == (2, "")
    assert err.startswith("symplan: error: ") and err.count("\n") == 1
    assert message in err
    code, out, err = run(capsys, "plan", FIG2, *argv, "--json")
    assert code == 2 and json.loads(out)["status"] == "error"


def test_bad_system_file_exits_2_naming_the_file(capsys, tmp_path):
    path = tmp_path / "bad.json"
    path.write_text('{"initial": "q0", "states": {"q0": {}}, "edges": [{"from": "q0", "to": "q1", "weight": 1}]}')
    code, out, err = run(capsys, "plan", str(path), "--formula", "GF a", "--pi", "a", "--engine", "explicit")
    assert code == 2
    assert err == f"symplan: error: {path}: edge 'q0' -> 'q1': unknown target state 'q1'\n"
    code, out, err = run(capsys, "plan", str(tmp_path / "none.json"), "--formula", "GF a", "--pi", "a")
    assert code == 2 and "none.json: cannot read the file" in err


def test_subprocess_reports_bad_input_without_traceback(tmp_path):
    path = tmp_path / "blocking.json"
    path.write_text('{"initial": "a", "states": {"a": {"props": ["u"]}, "b": {}}, '
                    '"edges": [{"from": "a", "to": "b", "weight": 1}]}')
    proc = subprocess.run(
        [sys.executable, "-m", "symplan", "plan", str(path), "--formula", "GF u", "--pi", "u"],
        capture_output=True, text=True, timeout=60,
    )
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr == (
        f"symplan: error: {path}: state 'b' has no outgoing edge (the system must be non-blocking)\n"
    )


def test_subprocess_plans_fig2_with_the_explicit_engine():
    proc = subprocess.run(
        [sys.executable, "-m", "symplan", "plan", FIG2, "--formula", MISSION, "--pi", "upload",
         "--engine", "explicit", "--cost", "lex", "--json"],
        capture_output=True, text=True, timeout=60,
    )
    assert (proc.returncode, proc.stderr) == (0, "")
    doc = json.loads(proc.stdout)
    assert doc["status"] == "ok" and doc["verified"] is True and doc["cost_mode"] == "lex"
    assert (doc["cost"], doc["cost_run"]) == (7, 7)
    run = doc["prefix"] + doc["suffix"]
    assert run[0] == "q0" and {"q1", "q3"} <= set(doc["suffix"])


def test_formula_and_real_engine_in_process(capsys):
    code, out, err = run(capsys, "plan", FIG2, "-f", "G !recharge", "--pi", "upload", "--engine", "explicit", "--json")
    assert (code, err) == (0, "")
    doc = json.loads(out)
    assert doc["cost"] == 4 and "q3" not in doc["prefix"] + doc["suffix"]
    code, out, err = run(capsys, "plan", FIG2, "-f", "GF recharge & G !upload", "--pi", "gather", "--engine", "explicit")
    assert (code, out, err) == (1, "", "symplan: no run of the system satisfies the specification\n")


@pytest.mark.parametrize("w1, w2, text", [("0.1", "0.2", '"cost": 0.3,'), (2.54, "1/3", '"cost": "431/150",')])
def test_costs_are_printed_exactly(capsys, tmp_path, w1, w2, text):
    path = tmp_path / "two.json"
    path.write_text(json.dumps({
        "initial": "a", "states": {"a": {"props": ["u"]}, "b": {}},
        "edges": [{"from": "a", "to": "b", "weight": w1}, {"from": "b", "to": "a", "weight": w2}],
    }))
    code, out, err = run(capsys, "plan", str(path), "-f", "true", "--pi", "u", "--engine", "explicit", "--json")
    assert code == 0
    assert text in out  # 0.1 + 0.2 is 0.3, and 2.54 + 1/3 has no finite decimal


def test_default_engine_is_auto_and_says_what_it_chose(capsys):
    # a system file of 4 states: the auto rule picks an engine (which one depends on whether the
    # explicit engine is imported yet: symplan.engine_choice) and the output says which and why
    code, out, err = run(capsys, "plan", FIG2, "-f", MISSION, "--pi", "upload", "--json")
    assert (code, err) == (0, "")
    doc = json.loads(out)
    assert doc["engine"] in ("explicit", "symbolic") and doc["verified"] is True and doc["cost"] == 7
    assert doc["engine_choice"] == "auto" and "product states" in doc["engine_reason"]
    code, out, err = run(capsys, "plan", FIG2, "-f", MISSION, "--pi", "upload", "--engine", "symbolic", "--json")
    doc = json.loads(out)
    assert (doc["engine"], doc["engine_choice"], doc["engine_reason"], doc["cost"]) == ("symbolic", "given", None, 7)
    code, out, err = run(capsys, "plan", FIG2, "-f", MISSION, "--pi", "upload")
    # the start-up rule while the explicit engine is not imported, else the memory estimate
    assert code == 0 and "(auto: " in out
    assert "16 product states <= 10,000: the symbolic" in out or "16 product states, est. 1 MB" in out


def test_a_fresh_process_plans_the_testbed_with_the_engine_that_starts_faster():
    import subprocess
    import sys

    proc = subprocess.run([sys.executable, "-m", "symplan", "plan", FIG2, "-f", MISSION, "--pi", "upload", "--json"],
                          capture_output=True, text=True, timeout=300)
    doc = json.loads(proc.stdout)
    assert (doc["engine"], doc["engine_choice"]) == ("symbolic", "auto") and "starts faster" in doc["engine_reason"]
    proc = subprocess.run([sys.executable, "-m", "symplan", "plan", FIG2, "-f", MISSION, "--pi", "upload", "--json",
                           "--cost", "average"], capture_output=True, text=True, timeout=300)
    assert json.loads(proc.stdout)["engine"] == "explicit"


@pytest.mark.parametrize("engine", ["explicit", "symbolic"])
def test_automaton_file_with_the_real_engines(capsys, tmp_path, engine):
    hoa = tmp_path / "gf_recharge.hoa"
    hoa.write_text(GF_RECHARGE_HOA)
    code, out, err = run(capsys, "plan", FIG2, "--automaton", str(hoa), "--pi", "upload", "--engine", engine, "--json")
    assert (code, err) == (0, "")
    doc = json.loads(out)
    assert (doc["cost"], doc["verified"], doc["buchi_states"]) == (7, True, 2)


def test_cost_average_defaults_to_the_explicit_engine(capsys):
    # Fig. 2 with G F recharge: the loop q0 q2 q1 averages 4 but misses recharge, so λ* = 4 is an
    # infimum; j such loops per q0 q2 q3 (9) average 4 + 5/(j + 1): 4.04 at j = 124 (ε = 1/100).
    code, out, err = run(capsys, "plan", FIG2, "-f", MISSION, "--pi", "upload", "--cost", "average", "--json")
    assert (code, err) == (0, "")
    doc = json.loads(out)
    assert (doc["engine"], doc["cost_mode"], doc["verified"]) == ("explicit", "average", True)
    assert (doc["cost"], doc["cost_lasso"], doc["attained"], doc["epsilon"]) == (4, 4.04, False, 0.01)
    assert doc["suffix"].count("q1") == 124 and doc["cost_run"] == 7
    code, out, err = run(capsys, "plan", FIG2, "-f", MISSION, "--pi", "upload", "--cost", "average",
                         "--epsilon", "1/2", "--json")
    assert code == 0 and '"cost_lasso": "17/3"' in out and json.loads(out)["epsilon"] == 0.5


def test_cost_average_human_summary(capsys):
    code, out, err = run(capsys, "plan", FIG2, "-f", MISSION, "--pi", "upload", "--cost", "average", "--epsilon", "0.5")
    assert (code, err) == (0, "")
    lines = out.splitlines()
    assert lines[0].startswith("cost 4 (the optimal long-run average time")
    assert lines[1].startswith("cost_lasso 17/3 ") and "no lasso attains the optimum" in lines[1] and "0.5" in lines[1]
    assert lines[2].startswith("cost_run 7 ") and "cost mode average" in out
    code, out, err = run(capsys, "plan", FIG2, "-f", "GF gather", "--pi", "upload", "--cost", "average")
    assert code == 0 and out.splitlines()[1].startswith("cost_lasso 4 (") and "attains the optimum" in out
    code, out, err = run(capsys, "plan", FIG2, "-f", "GF gather", "--pi", "upload", "--cost", "average", "--json")
    assert (json.loads(out)["cost"], json.loads(out)["attained"]) == (4, True)


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--epsilon", "0"], "--epsilon must be positive, not 0"),
        (["--epsilon", "-0.5"], "--epsilon must be positive"),
        (["--epsilon", "x"], "--epsilon must be an exact positive number: 'x' is not a number"),
        (["--epsilon", "1/0"], "--epsilon must be an exact positive number"),
        (["--epsilon", "nan"], "--epsilon must be an exact positive number"),
        (["--epsilon", "inf"], "--epsilon must be an exact positive number"),
        (["--engine", "symbolic"], "the symbolic engine does not plan cost average; use the explicit engine"),
    ],
)
def test_cost_average_bad_input_exits_2(capsys, argv, message):
    code, out, err = run(capsys, "plan", FIG2, "-f", MISSION, "--pi", "upload", "--cost", "average", *argv)
    assert (code, out) == (2, "")
    assert err.startswith("symplan: error: ") and err.count("\n") == 1 and message in err


def test_epsilon_needs_cost_average(capsys):
    code, out, err = run(capsys, "plan", FIG2, "-f", MISSION, "--pi", "upload", "--epsilon", "0.1")
    assert (code, out) == (2, "")
    assert err == "symplan: error: --epsilon applies to --cost average only, not to --cost suffix\n"


def test_cost_average_infeasible_exits_1(capsys):
    code, out, err = run(capsys, "plan", FIG2, "-f", "GF recharge & G !upload", "--pi", "upload", "--cost", "average")
    assert (code, out, err) == (1, "", "symplan: no run of the system satisfies the specification\n")
