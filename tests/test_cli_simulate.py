"""`symplan simulate`: one run's JSON, trials, figures, and bad input as exit 2 with one line."""

from __future__ import annotations

import json
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest

from symplan.cli import main
from symplan.numbers import loads, to_fraction

ROOT = Path(__file__).resolve().parents[1]
ROADS = str(ROOT / "encodings" / "testbed" / "roads.toml")
TS = str(ROOT / "encodings" / "testbed" / "ts.json")
FAST = ["--engine", "explicit"]


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def exact(value) -> Fraction:
    return to_fraction(value if not isinstance(value, (int, float)) else str(value))


def test_one_run_of_case_d_reports_the_log_and_equal_gaps(capsys):
    code, out, _ = run(capsys, "simulate", "--case", "D", "--cycles", "3", "--json", *FAST)
    assert code == 0
    doc = loads(out)
    assert doc["status"] == "ok" and doc["kept"] is True
    assert exact(doc["max_gap_seconds"]) == exact(doc["planned_gap_seconds"])
    speed = exact(doc["speed_m_per_s"])
    assert exact(doc["planned_gap_seconds"]) == exact(doc["cost"]) * Fraction(254, 10000) / speed
    events = doc["events"]
    assert events[0]["t"] == 0 and events[0]["state"] == (doc["prefix"] + doc["suffix"])[0]
    assert {"t", "state", "primitive", "props", "upload"} <= set(events[0])
    assert [e["state"] for e in events] == (doc["prefix"] + doc["suffix"] * 3 + doc["suffix"][:1])


def test_overheads_and_speed_change_the_gaps(capsys):
    _, out, _ = run(capsys, "simulate", "--case", "A", "--cycles", "2", "--json", *FAST)
    base = loads(out)
    _, out, _ = run(capsys, "simulate", "--case", "A", "--cycles", "2", "--json", "--speed", "0.0845",
                    "--overhead", "enter_lot=4", *FAST)
    doc = loads(out)
    assert exact(doc["max_gap_seconds"]) == exact(doc["planned_gap_seconds"])
    assert exact(doc["max_gap_seconds"]) > exact(base["max_gap_seconds"]) / 2  # half the driving, plus parking
    assert doc["overheads_seconds"] == {"enter_lot": 4}


def test_trials_report_kept_replans_and_the_observed_gaps(capsys):
    code, out, _ = run(capsys, "simulate", "--case", "D", "--trials", "5", "--seed", "3", "--cycles", "6",
                       "--recover", "replan", "--json", *FAST)
    assert code == 0
    doc = loads(out)
    assert doc["trials"] == 5 and doc["kept"] == 5
    assert doc["replans"] >= 0 and doc["failures"] >= doc["replans"]
    assert exact(doc["worst_max_gap_seconds"]) >= exact(doc["median_max_gap_seconds"]) >= exact(doc["planned_gap_seconds"])
    assert doc["failure_probabilities"]["turn_left"] == Fraction(3, 50)
    again = loads(run(capsys, "simulate", "--case", "D", "--trials", "5", "--seed", "3", "--cycles", "6",
                      "--recover", "replan", "--json", *FAST)[1])
    assert again["rows"] == doc["rows"]


def test_text_output_names_the_verdict(capsys):
    code, out, _ = run(capsys, "simulate", "--case", "F", "--trials", "6", "--seed", "1", "--cycles", "5",
                       "--fail-left", "0.3", "--fail-straight", "0.3", *FAST)
    assert code == 0
    assert "6 trials" in out and "kept" in out and "violations" in out


def test_a_roads_file_with_a_formula(capsys, tmp_path):
    code, out, _ = run(capsys, "simulate", ROADS, "--formula", "GF g1 & GF g2", "--pi", "u1 | u2",
                       "--cycles", "2", *FAST)
    assert code == 0 and "measured" in out and "no violation" in out
    code, out, _ = run(capsys, "simulate", TS, "--roads", ROADS, "--formula", "GF g1", "--pi", "u1 | u2",
                       "--cycles", "2", "--json", *FAST)
    assert code == 0 and loads(out)["kept"] is True


def test_a_given_plan_is_driven_and_its_violation_reported(capsys, tmp_path):
    # A plan that drives from g1 round i4 into g2 and back: two gathers in a row, against case D.
    _, out, _ = run(capsys, "simulate", "--case", "D", "--cycles", "1", "--json", *FAST)
    plan = loads(out)
    path = tmp_path / "plan.json"
    path.write_text(json.dumps({"prefix": plan["prefix"], "suffix": plan["suffix"]}))
    code, out, _ = run(capsys, "simulate", "--case", "D", "--plan", str(path), "--cycles", "2", "--json")
    assert code == 0 and loads(out)["kept"] is True
    code, out, _ = run(capsys, "simulate", "--case", "B", "--plan", str(path), "--cycles", "2", "--json")
    assert code == 0  # D's plan also satisfies B
    code, out, _ = run(capsys, "simulate", "--case", "F", "--plan", str(path), "--cycles", "2", "--json")
    doc = loads(out)
    uses_forbidden_road = any(a.startswith("i4") and b.startswith("i2")
                              for a, b in zip(plan["suffix"], plan["suffix"][1:] + plan["suffix"][:1]))
    assert doc["kept"] is (not uses_forbidden_road)


def test_figures_are_written(capsys, tmp_path):
    target = tmp_path / "run.png"
    code, out, _ = run(capsys, "simulate", "--case", "C", "--cycles", "2", "--figure", str(target), *FAST)
    assert code == 0
    for path in (target, tmp_path / "run-gaps.png"):
        data = path.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000
    assert str(target) in out


@pytest.mark.parametrize("argv, words", [
    (["--case", "Z"], "no case 'Z'"),
    (["--case", "D", "--fail-left", "1.5"], "outside [0, 1]"),
    (["--case", "D", "--fail-enter", "-0.01"], "outside [0, 1]"),
    (["--case", "D", "--fail-leave", "sometimes"], "not a number"),
    (["--case", "D", "--speed", "0"], "not positive"),
    (["--case", "D", "--overhead", "enter_lot"], "KIND=SECONDS"),
    (["--case", "D", "--overhead", "hover=3"], "not a primitive"),
    (["--case", "D", "--cycles", "0"], "at least 1"),
    ([TS, "--formula", "GF g1", "--pi", "u1"], "--roads"),
    ([ROADS, "--formula", "GF g9", "--pi", "u1"], "unknown proposition"),
    (["--case", "D", ROADS], "not both"),
    ([], "--case"),
])
def test_bad_input_exits_2_with_one_line(capsys, argv, words):
    code, out, err = run(capsys, "simulate", *argv)
    assert code == 2
    assert words in err and err.count("\n") == 1 and err.startswith("symplan: error:")
    code, out, _ = run(capsys, "simulate", *argv, "--json")
    assert code == 2 and json.loads(out)["status"] == "error"


def test_a_plan_that_is_not_a_path_of_the_road_network_exits_2(capsys, tmp_path):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps({"prefix": ["u1"], "suffix": ["i1.E", "g3", "u1"]}))
    code, _, err = run(capsys, "simulate", "--case", "D", "--plan", str(path))
    assert code == 2 and "not a path of the road network" in err and "'i1.E' -> 'g3'" in err
    path.write_text(json.dumps({"prefix": [], "suffix": ["nowhere"]}))
    code, _, err = run(capsys, "simulate", "--case", "D", "--plan", str(path))
    assert code == 2 and "'nowhere'" in err


def test_the_installed_command_runs_without_traceback():
    proc = subprocess.run([sys.executable, "-m", "symplan", "simulate", "--case", "Q"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr and "no case 'Q'" in proc.stderr
