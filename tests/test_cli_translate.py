"""``symplan translate``: every output format reads back as the formula's automaton; bad input exits 2."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from symplan.automata.hoa import read_hoa
from symplan.automata.json_form import from_json_form
from symplan.automata.neverclaim import read_never_claim
from symplan.cli import main
from symplan.ltl.translate import translate

SYMPLAN = Path(sys.executable).with_name("symplan")
A, NONE = frozenset({"a"}), frozenset()
B = frozenset({"b"})


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_default_output_is_hoa_of_the_formulas_automaton(capsys):
    code, out, err = run(capsys, "translate", "-f", "G F a & F b")
    assert (code, err) == (0, "")
    aut = read_hoa(out)
    assert out.startswith("HOA: v1\n") and 'name: "GFa & Fb"' in out
    assert aut.num_states == translate("G F a & F b").num_states
    assert aut.accepts_lasso([B], [A, NONE])
    assert not aut.accepts_lasso([], [A])          # never b
    assert not aut.accepts_lasso([B, A], [NONE])   # a only finitely often


def test_spin_output_is_a_never_claim_with_the_same_language(capsys):
    code, out, _ = run(capsys, "translate", "-f", "a U b", "--format", "spin")
    assert code == 0 and out.startswith("never { /* a U b */\n")
    aut = read_never_claim(out)
    assert aut.accepts_lasso([A, A, B], [NONE]) and not aut.accepts_lasso([], [A])


def test_dot_output(capsys):
    code, out, _ = run(capsys, "translate", "-f", "F G a", "--format", "dot")
    assert code == 0 and out.startswith("digraph ") and "peripheries=2" in out and "style=invis" in out


@pytest.mark.parametrize("flag", [["--format", "json"], ["--json"]])
def test_json_output_is_one_document_that_reads_back(capsys, flag):
    code, out, _ = run(capsys, "translate", "-f", "G (a -> X b)", *flag)
    assert code == 0
    aut = from_json_form(json.loads(out))
    assert aut.ap == {"a", "b"}
    assert aut.accepts_lasso([], [A, B]) and not aut.accepts_lasso([A], [NONE])


def test_stats_print_states_and_transitions_as_one_json_line(capsys):
    code, out, _ = run(capsys, "translate", "-f", "G F a & F b", "--stats")
    aut = translate("G F a & F b")
    assert code == 0
    assert out.count("\n") == 1
    assert json.loads(out) == {"states": aut.num_states, "transitions": aut.num_transitions}


def test_formula_from_a_file(capsys, tmp_path):
    path = tmp_path / "mission.ltl"
    path.write_text("F a\n", encoding="utf-8")
    code, out, _ = run(capsys, "translate", "-F", str(path), "--stats")
    assert code == 0 and json.loads(out) == {"states": translate("F a").num_states,
                                             "transitions": translate("F a").num_transitions}


def test_no_simplify_still_gives_a_correct_automaton(capsys):
    code, out, _ = run(capsys, "translate", "-f", "F F a", "--no-simplify")
    aut = read_hoa(out)
    assert code == 0 and aut.accepts_lasso([NONE], [A]) and not aut.accepts_lasso([], [NONE])


@pytest.mark.parametrize("formula, message", [
    ("G F a & (", "unbalanced parenthesis"),
    ("a)", "unbalanced parenthesis"),
    ("", "empty formula"),
    ("a %% b", "unknown operator '%%'"),
    ("a U", "missing right operand"),
])
def test_bad_formulas_exit_2_with_one_line_naming_the_column(capsys, formula, message):
    code, out, err = run(capsys, "translate", "-f", formula)
    assert code == 2 and out == ""
    assert err.startswith("symplan: error: ") and err.count("\n") == 1
    assert message in err and "column" in err


def test_too_many_states_stops_with_a_clear_error(capsys):
    code, out, err = run(capsys, "translate", "-f", "G F a & G F b & G F c & F G d", "--max-states", "2")
    assert code == 2 and out == ""
    assert err.startswith("symplan: error: ") and "2 states" in err and err.count("\n") == 1


@pytest.mark.parametrize("argv, message", [
    (["translate"], "one of the arguments -f/--formula -F/--file is required"),
    (["translate", "-f", "a", "-F", "x"], "not allowed with argument"),
    (["translate", "-f", "a", "--format", "svg"], "invalid choice: 'svg'"),
    (["translate", "-f", "a", "--max-states", "0"], "--max-states must be at least 1"),
    (["translate", "-F", "/nonexistent/mission.ltl"], "/nonexistent/mission.ltl: cannot read the formula"),
])
def test_usage_errors_exit_2(capsys, argv, message):
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == "" and message in err and err.count("\n") == 1


def test_json_errors_are_one_json_document(capsys):
    code, out, err = run(capsys, "translate", "-f", "a &&& b", "--json")
    doc = json.loads(out)
    assert code == 2 and doc["status"] == "error" and "column" in doc["message"]


@pytest.mark.parametrize("formula", ["G F a & (", "X"])
def test_real_command_line_prints_no_traceback(formula):
    proc = subprocess.run([str(SYMPLAN), "translate", "-f", formula], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 2 and proc.stdout == ""
    assert "Traceback" not in proc.stderr
    assert proc.stderr.startswith("symplan: error: ") and proc.stderr.count("\n") == 1


def test_real_command_line_translates():
    proc = subprocess.run([str(SYMPLAN), "translate", "-f", "G F a", "--format", "spin"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and read_never_claim(proc.stdout).accepts_lasso([], [A])
