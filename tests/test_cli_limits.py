"""Work limits from the command line: automata files against --max-states, memory as a resource limit,
simulate's --cycles."""

from __future__ import annotations

import importlib
import json
import os
from pathlib import Path

import pytest

import symplan
from symplan.cli import main
from symplan.errors import ResourceLimit
from symplan.automata.neverclaim import read_never_claim
from symplan.systems.json_io import load_system

ROOT = Path(__file__).resolve().parents[1]
FIG2 = str(ROOT / "encodings" / "examples" / "fig2.json")
PLAN_MODULE = importlib.import_module("symplan.plan")

HUGE = ('HOA: v1\nStates: 100000000000\nStart: 0\nAP: 1 "upload"\nAcceptance: 1 Inf(0)\n--BODY--\n'
        "State: 0 {0}\n[0] 1\nState: 1\n[t] 0\n--END--\n")
NEVER = "never {\nT0_init:\n  if\n  :: (upload) -> goto a\n  :: (1) -> goto b\n  fi;\na:\n  if\n  :: (1) -> goto T0_init\n  fi;\nb:\n  if\n  :: (1) -> goto accept_c\n  fi;\naccept_c:\n  if\n  :: (1) -> goto T0_init\n  fi;\n}\n"


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_a_header_declaring_1e11_states_is_refused_at_once(capsys, tmp_path):
    path = tmp_path / "huge.hoa"
    path.write_text(HUGE)
    code, out, err = run(capsys, "plan", FIG2, "--pi", "upload", "--automaton", str(path))
    assert (code, out) == (2, "")
    assert err == (f"symplan: error: {path}:2: the automaton declares 100000000000 states (States:), "
                   "more than the limit of 5000 (max_states)\n")


def test_max_states_applies_to_a_never_claim(capsys, tmp_path):
    path = tmp_path / "claim.spin"
    path.write_text(NEVER)
    code, _, _ = run(capsys, "plan", FIG2, "--pi", "upload", "--automaton", str(path))
    assert code == 0
    code, _, err = run(capsys, "plan", FIG2, "--pi", "upload", "--automaton", str(path), "--max-states", "3")
    assert code == 2 and "the automaton has 4 states, more than the limit of 3 (max_states)" in err


def test_the_front_door_applies_max_states_to_an_automaton():
    ts = load_system(FIG2)
    aut = read_never_claim(NEVER)
    assert symplan.plan(ts, None, "upload", automaton=aut).verified
    with pytest.raises(ResourceLimit, match="has 4 states, more than the limit of 3"):
        symplan.plan(ts, None, "upload", automaton=aut, max_states=3)


def test_running_out_of_memory_is_a_resource_limit_naming_the_limit(capsys, monkeypatch):
    def greedy(*args, **kwargs):
        raise MemoryError

    monkeypatch.setattr(PLAN_MODULE, "_solver", lambda engine: greedy)
    with pytest.raises(ResourceLimit, match=r"the explicit engine on \d+ states × \d+ Büchi states ran out of "
                                            r"memory: it needs more than the (machine's memory|process's address)"):
        symplan.plan(load_system(FIG2), "GF gather", "upload", engine="explicit")
    code, out, err = run(capsys, "plan", FIG2, "-f", "GF gather", "--pi", "upload", "--json")
    doc = json.loads(out)
    assert code == 2 and doc["status"] == "error" and "ran out of memory" in doc["message"]
    assert "internal error" not in err and err.count("\n") == 1


def test_memory_error_anywhere_in_a_command_is_exit_2(capsys, monkeypatch):
    from symplan.cli import translate

    def greedy(args, out):
        raise MemoryError

    monkeypatch.setattr(translate, "run", greedy)
    code, _, err = run(capsys, "translate", "-f", "GF a")
    assert code == 2 and err.startswith("symplan: error: symplan ran out of memory: it needs more than")


# A real allocation failure, not a mocked one: a child process plans under an address-space limit a
# little above what it has mapped once imported (``ulimit -v``, so MemoryError rather than the
# kernel's OOM killer). 500 states × a 4000-state automaton whose every state is reachable before
# the first u: 2 M reachable product states, ~140 MB for the explicit engine by its estimate.
UNDER_LIMIT = """
import resource, sys
import symplan.cli, symplan.explicit, symplan.symbolic
mapped = next(int(l.split()[1]) * 1024 for l in open("/proc/self/status") if l.startswith("VmSize:"))
resource.setrlimit(resource.RLIMIT_AS, (mapped + 64 * 2**20, mapped + 64 * 2**20))
sys.exit(symplan.cli.main(sys.argv[1:]))
"""


def _ring_and_counter(tmp_path: Path) -> tuple[str, str]:
    n, k = 500, 4000
    states = {f"s{i}": {"props": ["u"] if i % 7 == 0 else []} for i in range(n)}
    edges = [{"from": f"s{i}", "to": f"s{j}", "weight": 1 + (i + j) % 3}
             for i in range(n) for j in sorted({(i + 1) % n, (3 * i + 1) % n})]
    system = tmp_path / "ring.json"
    system.write_text(json.dumps({"initial": "s0", "states": states, "edges": edges}))
    body = [f"State: {s}{' {0}' if s == 0 else ''}\n[!0] {(s + 1) % k}\n[0] 0" for s in range(k)]
    automaton = tmp_path / "counter.hoa"
    automaton.write_text(f'HOA: v1\nStates: {k}\nStart: 0\nAP: 1 "u"\nAcceptance: 1 Inf(0)\n--BODY--\n'
                         + "\n".join(body) + "\n--END--\n")
    return str(system), str(automaton)


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="reads VmSize (Linux)")
def test_the_explicit_engine_out_of_memory_is_one_line_and_exit_2_and_auto_avoids_it(tmp_path):
    import subprocess
    import sys

    system, automaton = _ring_and_counter(tmp_path)

    def plan(engine: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run([sys.executable, "-c", UNDER_LIMIT, "plan", system, "--automaton", automaton,
                               "--pi", "u", "--engine", engine], capture_output=True, text=True, timeout=120,
                              env={**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"})

    explicit = plan("explicit")
    assert (explicit.returncode, explicit.stdout) == (2, ""), explicit.stderr
    assert explicit.stderr.count("\n") == 1 and "Traceback" not in explicit.stderr
    assert explicit.stderr.startswith("symplan: error: the explicit engine on 500 states × 4000 Büchi states ran "
                                      "out of memory: it needs more than the process's address-space limit of ")
    # auto reads the limit, predicts that the explicit product would not fit, and plans symbolically
    auto = plan("auto")
    assert auto.returncode == 0, auto.stderr
    assert "engine symbolic" in auto.stdout and "would not fit" in auto.stdout and "verified" in auto.stdout
