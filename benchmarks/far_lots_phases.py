"""Where the symbolic engine's time goes on far lots: CPU seconds and images per phase, per method.

    .venv/bin/python benchmarks/far_lots_phases.py [--sizes 64,256] [--missions A,D]
        [--methods pairs] [--trees DIR ...] [--repeat 3] [--timeout 120]

Each row plans the far-lots grid of ``benchmarks/auto_far_lots.py`` (one gather and one upload
lot at opposite corners) with ``symplan.symbolic.solve`` in a child process, the phases'
``stats["seconds"]`` timed by CPU (``time.process_time``) instead of the wall clock, best of
``--repeat`` solves of a freshly built grid; the images per phase are ``stats["image_ops_per_phase"]``.
``--trees`` names older ``symplan`` packages (``git archive <commit> symplan | tar -x -C DIR``),
each put first on ``PYTHONPATH`` in turn, back to back with this checkout, so both see the same
machine load. Prints one Markdown table.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

CHILD = r"""
import json, sys, time
sys.path.insert(0, {here!r})
from auto_runner import _instance
import importlib
solve_module = importlib.import_module("symplan.symbolic.solve")
solve_module.time.perf_counter = time.process_time  # the phases' laps in CPU seconds
req = json.loads(sys.argv[1])
best = None
for _ in range(req["repeat"]):
    system, view, automaton, formula, pi = _instance(req)
    t = time.process_time()
    lasso = solve_module.solve(system, automaton, pi, "suffix", method=req["method"])
    took = time.process_time() - t
    if best is None or took < best[0]:
        best = (took, lasso)
took, lasso = best
print(json.dumps({{"cpu_s": took, "cost": str(lasso.cost), "method": lasso.stats["method"],
                  "seconds": lasso.stats["seconds"], "images": lasso.stats["image_ops_per_phase"],
                  "probes": lasso.stats["probes"], "tree": solve_module.__file__}}))
"""

PHASES = ("fair", "threshold", "witness")


def run(req: dict, tree: Path | None, timeout: float) -> dict:
    env = dict(os.environ)
    tree = ROOT if tree is None else tree
    env["PYTHONPATH"] = f"{tree}{os.pathsep}{env.get('PYTHONPATH', '')}"
    try:  # from benchmarks/: ``python -c`` puts the working directory first on sys.path
        out = subprocess.run([sys.executable, "-c", CHILD.format(here=str(HERE)), json.dumps(req)], env=env,
                             cwd=HERE, timeout=timeout, capture_output=True, text=True, check=True)
    except subprocess.TimeoutExpired:
        return {"status": f"over {timeout:g} s"}
    row = json.loads(out.stdout.strip().splitlines()[-1])
    if not row["tree"].startswith(str(tree)):
        raise SystemExit(f"the child imported {row['tree']}, not the tree {tree}")
    return row


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="64,256")
    ap.add_argument("--missions", default="A,D")
    ap.add_argument("--methods", default="pairs", help="pairs, seg, counter (comma-separated)")
    ap.add_argument("--trees", nargs="*", default=[], help="older symplan trees, run before this checkout")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--timeout", type=float, default=120)
    args = ap.parse_args()
    trees: list[Path | None] = [Path(t).resolve() for t in args.trees] + [None]
    print("| tree | N | mission | method | total s | " + " | ".join(f"{p} s (images)" for p in PHASES)
          + " | probes | C |")
    print("|---|---|---|---|---|" + "---|" * len(PHASES) + "---|---|")
    for n in (int(x) for x in args.sizes.split(",")):
        for mission in args.missions.split(","):
            for method in args.methods.split(","):
                for tree in trees:
                    req = {"family": "far-lots", "n": n, "mission": mission, "method": method,
                           "repeat": args.repeat}
                    row = run(req, tree, args.timeout)
                    name = "this checkout" if tree is None else tree.name
                    if "status" in row:
                        print(f"| {name} | {n} | {mission} | {method} | {row['status']} |" + " |" * len(PHASES)
                              + " | |", flush=True)
                        continue
                    cells = " | ".join(f"{row['seconds'].get(p, 0):.3f} ({row['images'].get(p, 0)})" for p in PHASES)
                    print(f"| {name} | {n} | {mission} | {row['method']} | {row['cpu_s']:.3f} | {cells} | "
                          f"{row['probes']} | {row['cost']} |", flush=True)


if __name__ == "__main__":
    main()
