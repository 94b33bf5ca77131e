"""Time the translator on the formulas that once hung it or ended at a limit (issue 13).

    .venv/bin/python benchmarks/translator_scale.py                  # prints the markdown table
    .venv/bin/python benchmarks/translator_scale.py --write          # also rewrites translator_scale.md
    .venv/bin/python benchmarks/translator_scale.py --before DIR     # adds a column for the checkout DIR

Every formula is translated in a subprocess of its own (``symplan.ltl.translate.translate`` on
a parsed formula, default limits unless the row says otherwise), with a wall-clock timeout and
an address-space limit, so a run that hangs or eats memory is reported as such instead of
stopping the benchmark. ``--before DIR`` runs the same rows against the ``symplan`` package of
another checkout (``PYTHONPATH=DIR``), e.g. a worktree of the commit before a change, so both
columns come from the same run on the same machine. Seconds are the child's CPU seconds for
the translation alone (parsing excluded); the machine is shared, so they carry noise.
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import platform
import subprocess
import sys

TIMEOUT = 30.0  # seconds of wall clock per translation
MEMORY = 3 * 2**30  # bytes of address space per translation


def _response(n: int) -> str:
    return " & ".join(f"G(p{i} -> F q{i})" for i in range(n))


def _and_gf(n: int) -> str:
    return " & ".join(f"GF p{i}" for i in range(1, n + 1))


def _nest(op: str, n: int, leaf: str = "a") -> str:
    return f"{op}(" * n + leaf + ")" * n


def _chain(op: str, n: int) -> str:
    return "".join(f"(a{i % 3} {op} " for i in range(n)) + "b" + ")" * n


# (row name, formula, max_states)
ROWS: list[tuple[str, str, int]] = [
    ("G(p_i -> F q_i), i < 4", _response(4), 5000),
    ("G(p_i -> F q_i), i < 5", _response(5), 5000),
    ("G(p_i -> F q_i), i < 5, --max-states 100", _response(5), 100),
    ("GF p1 & … & GF p16", _and_gf(16), 5000),
    ("GF p1 & … & GF p14 & G(a -> X b)", _and_gf(14) + " & G(a -> X b)", 5000),
    ("GF p1 & … & GF p24", _and_gf(24), 5000),
    ("G(G(…G(a)…)), 200 deep", _nest("G", 200), 5000),
    ("X(F(X(F(…a…)))), 390 deep", _nest("XF", 195), 5000),
    ("G(X(G(X(…a…)))), 390 deep", _nest("GX", 195), 5000),
    ("X X … X a, 350 deep", "X " * 350 + "a", 5000),
    ("a0 U (a1 U (… U b)), 120 deep", _chain("U", 120), 5000),
    ("a0 R (a1 R (… R b)), 120 deep", _chain("R", 120), 5000),
    ("p0 & p1 & … (1,600 propositions)", " & ".join(f"p{i}" for i in range(1600)), 5000),
    ("p0 & p1 & … (6,400 propositions)", " & ".join(f"p{i}" for i in range(6400)), 5000),
]

NOTES = """\
The machine's load average was 7-9 during this run (other jobs on 2 cores), which inflates
CPU seconds too (shared cores and caches) and makes a row vary by ±30 % from run to run; the
ratios between the columns are the comparison.

What changed (this round: time only, every automaton the same size as before):
- the five response properties spent half their time in a reverse simulation whose signature
  BDDs outgrew their node budget and was then given up; a reverse simulation now runs on
  letter sets (`symplan/automata/letters.py`: a label over at most 12 variables is an integer,
  one bit per letter), where a signature is a set of (class, letters) terms and cannot blow
  up: it completes in a quarter of the time the BDDs took to give up (here it merges no
  state), and wherever the BDD refinement finishes the two give the same classes (tested);
- a memo per translation returns a simulation already computed on the same automaton (the
  candidate degeneralizations and the rounds of a reduction meet the same ones often), charging
  the steps it took then, so every limit decides as before;
- the degeneralization ranks its candidate mark orders by the number of states the plain
  construction builds (on the trimmed generalized automaton all of them are useful), with no
  search for accepting cycles per order;
- no trim after a reduction that changed nothing, and the guards' check walks shared nodes once.

The round before (commit 118d4bd → 9418b22) made these formulas translate at all: one
acceptance mark kept by a level counter for many propositional recurrences, simulations given
up past a node budget or a round count, marks cleared inside rejecting components, near-linear
conjunctions.
"""

_CHILD = r"""
import json, resource, sys, time
resource.setrlimit(resource.RLIMIT_AS, ({memory}, {memory}))
from symplan.errors import ResourceLimit
from symplan.ltl.parse import parse
from symplan.ltl.translate import translate
f = parse(sys.stdin.read())
start = time.process_time()
try:
    b = translate(f, max_states={max_states})
    out = {{"states": b.num_states, "transitions": b.num_transitions}}
except ResourceLimit as e:
    out = {{"limit": str(e)}}
except MemoryError:
    out = {{"limit": "MemoryError"}}
except RecursionError:
    out = {{"limit": "RecursionError"}}
out["seconds"] = time.process_time() - start
import symplan
out["package"] = symplan.__file__
print(json.dumps(out))
"""


def measure(formula: str, max_states: int, path: str | None) -> str:
    """Return one table cell: states/transitions and CPU seconds, or what stopped the run."""
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    # ``python -c`` puts its working directory first on the path: run it in the checkout.
    cwd = path if path is not None else str(pathlib.Path(__file__).resolve().parent.parent)
    if path is not None:
        env["PYTHONPATH"] = path
    code = _CHILD.format(memory=MEMORY, max_states=max_states)
    try:
        run = subprocess.run(
            [sys.executable, "-c", code], input=formula, capture_output=True, text=True,
            timeout=TIMEOUT, env=env, cwd=cwd,
        )
    except subprocess.TimeoutExpired:
        return f"killed after {TIMEOUT:.0f} s"
    if run.returncode != 0:
        last = (run.stderr.strip().splitlines() or ["?"])[-1]
        return f"crashed: {last[:60]}"
    out = json.loads(run.stdout)
    if path is not None and not out["package"].startswith(str(pathlib.Path(path).resolve())):
        raise SystemExit(f"--before {path}: the child imported {out['package']} instead")
    if "limit" in out:
        text = out["limit"]
        kind = ("work limit" if "work limit" in text else "transition limit" if "transition" in text
                else "state limit" if "states" in text else text[:40])
        return f"{kind}, {out['seconds']:.2f}"
    return f"{out['states']} / {out['transitions']}, {out['seconds']:.2f}"


def least(formula: str, max_states: int, path: str | None, runs: int) -> str:
    """Return ``measure``'s cell with the least CPU seconds of ``runs`` runs (the same result each time)."""
    cells = [measure(formula, max_states, path) for _ in range(runs)]

    def seconds(cell: str) -> float:
        try:
            return float(cell.rsplit(", ", 1)[1])
        except (IndexError, ValueError):
            return float("inf")

    return min(cells, key=seconds)


def table(before: str | None, runs: int = 1) -> str:
    head = "| formula | max states | states / transitions, CPU seconds |"
    rule = "|---|---|---|"
    if before is not None:
        head += " before: states / transitions, CPU seconds |"
        rule += "---|"
    lines = [head, rule]
    for name, formula, max_states in ROWS:
        after_cell = least(formula, max_states, None, runs)
        row = f"| {name} | {max_states} | {after_cell} |"
        if before is not None:
            row += f" {least(formula, max_states, before, runs)} |"
        lines.append(row)
        print(row, file=sys.stderr, flush=True)
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help="rewrite benchmarks/translator_scale.md")
    ap.add_argument("--before", metavar="DIR", help="a checkout whose symplan to measure beside this one")
    ap.add_argument("--label", default="", help="what --before is (a commit), for the page")
    ap.add_argument("--runs", type=int, default=1, help="runs per cell, the least CPU time shown (default 1)")
    args = ap.parse_args(argv)
    body = table(args.before, args.runs)
    text = (
        "# Translator at scale: the formulas that hung it or ended at a limit\n\n"
        "Regenerate with `.venv/bin/python benchmarks/translator_scale.py --write"
        + (" --before DIR --label ..." if args.before else "") + (f" --runs {args.runs}" if args.runs > 1 else "")
        + "` "
        f"(Python {platform.python_version()}, {platform.machine()}, the 2-core development machine "
        "shared with other jobs: CPU seconds of the child process, parsing excluded, "
        + ("one run each; " if args.runs == 1 else f"the least of {args.runs} runs each; ")
        + f"each translation in its own process, killed after {TIMEOUT:.0f} s of wall clock, "
        f"{MEMORY // 2**30} GB of address space)."
        + (f" \"Before\" is {args.label}, measured in the same run." if args.label else "")
        + "\n\n" + body + "\n\n" + NOTES
    )
    print(text)
    if args.write:
        pathlib.Path(__file__).with_name("translator_scale.md").write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
