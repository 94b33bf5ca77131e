"""The CLI frame: exit codes for internal errors, no abbreviations, automata files, road --json."""

from __future__ import annotations

import importlib
import json
from pathlib import Path

import pytest

from symplan.cli import main
from symplan.errors import VerificationError

ROOT = Path(__file__).resolve().parents[1]
FIG2 = str(ROOT / "encodings" / "examples" / "fig2.json")
ROADS = str(ROOT / "encodings" / "testbed" / "roads.toml")
PLAN_MODULE = importlib.import_module("symplan.plan")  # symplan.plan is the function


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_a_bug_is_an_internal_error_in_one_line_not_a_traceback(capsys, monkeypatch):
    def broken(*args, **kwargs):
        raise KeyError("oops")

    monkeypatch.setattr(PLAN_MODULE, "_solver", lambda engine: broken)
    code, out, err = run(capsys, "plan", FIG2, "-f", "GF gather", "--pi", "upload")
    assert (code, out) == (3, "")
    assert err.startswith("symplan: error: internal error: KeyError") and err.count("\n") == 1
    code, out, _ = run(capsys, "plan", FIG2, "-f", "GF gather", "--pi", "upload", "--json")
    assert code == 3 and json.loads(out)["status"] == "error"


def test_a_plan_that_fails_verification_is_an_internal_error(capsys, monkeypatch):
    def unverified(*args, **kwargs):
        raise VerificationError("the explicit engine returned a plan that does not verify: cost")

    monkeypatch.setattr(PLAN_MODULE, "_solver", lambda engine: unverified)
    code, out, err = run(capsys, "plan", FIG2, "-f", "GF gather", "--pi", "upload", "--engine", "explicit")
    assert (code, out) == (3, "") and "internal error" in err and "does not verify" in err


def test_options_are_never_abbreviated(capsys):
    code, out, err = run(capsys, "plan", FIG2, "-f", "GF gather", "--pi", "upload", "--js")
    assert (code, out) == (2, "") and "unrecognized arguments: --js" in err


def test_json_syntax_errors_carry_the_caret_context(capsys):
    code, out, _ = run(capsys, "plan", FIG2, "-f", "GF (gather", "--pi", "upload", "--json")
    doc = json.loads(out)
    assert code == 2 and doc["status"] == "error"
    assert doc["context"] == "GF (gather\n   ^"


def test_max_states_below_one_is_usage(capsys):
    code, out, err = run(capsys, "plan", FIG2, "-f", "GF gather", "--pi", "upload", "--max-states", "0")
    assert (code, out) == (2, "") and "--max-states must be at least 1" in err


@pytest.mark.parametrize("fmt", ["hoa", "spin"])
def test_plan_reads_the_mission_automaton_as_hoa_or_never_claim(capsys, tmp_path, fmt):
    code, text, _ = run(capsys, "translate", "-f", "GF gather & GF recharge", "--format", fmt)
    assert code == 0
    path = tmp_path / f"mission.{fmt}"
    path.write_text(text)
    code, out, _ = run(capsys, "plan", FIG2, "--automaton", str(path), "--pi", "upload", "--json")
    assert code == 0 and json.loads(out)["cost"] == 7  # encodings/examples/README.md derives 7


def test_bench_rows_file_that_cannot_be_written_is_bad_input(capsys, tmp_path):
    code, out, err = run(capsys, "bench", "--grid", "2", "--rows", str(tmp_path / "no" / "such" / "rows.jsonl"))
    assert (code, out) == (2, "") and "cannot write the rows" in err


def test_road_commands_speak_json(capsys, tmp_path):
    code, out, _ = run(capsys, "road", "compile", ROADS, "-o", str(tmp_path / "ts.json"), "--json")
    assert code == 0 and json.loads(out) == {
        "status": "ok", "output": str(tmp_path / "ts.json"), "states": 26, "edges": 63}
    code, out, _ = run(capsys, "road", "compile", str(tmp_path / "missing.toml"), "--json")
    assert code == 2 and json.loads(out)["status"] == "error"


def test_bench_rejects_an_unknown_bdd_backend_before_running(capsys):
    code, out, err = run(capsys, "bench", "--grid", "2", "--backend", "sylvan")
    assert (code, out) == (2, "") and "unknown BDD backend 'sylvan'" in err


def test_automaton_propositions_no_state_carries_are_false_with_a_warning(capsys, tmp_path):
    hoa = tmp_path / "extra.hoa"
    hoa.write_text('HOA: v1\nStates: 1\nStart: 0\nAP: 2 "upload" "door"\nacc-name: Buchi\n'
                   'Acceptance: 1 Inf(0)\n--BODY--\nState: 0 {0}\n[!1] 0\n--END--\n')
    code, out, err = run(capsys, "plan", FIG2, "--automaton", str(hoa), "--pi", "upload", "--json")
    assert code == 0 and json.loads(out)["status"] == "ok"
    assert err == ("symplan: warning: the automaton's proposition 'door' label no state of the system: "
                   "false on every run\n")
