"""Aperiodic road grids: the counter procedure's probes near the start in boxes or in balls, same run, several seeds.

    .venv/bin/python benchmarks/counter_regions.py [--sizes 128,256,512,1024] [--missions A,D]
        [--seeds 0,1,2,3] [--timeout 300]

Each probe of the counter procedure looks for a fair cycle near the initial states before it
looks among all fair states (``symplan.symbolic.counter``). On a road grid the regions are boxes
of intersections around the start (``GridEncoding.neighbourhood``); without them they are the
balls of the states the start reaches in 16, 64 and 256 steps, one image per step. Each row
times ``symplan.symbolic.solve`` (default method; CPU seconds, best of 3 while a run takes under
a second, the grid built outside the clock) both ways, each in its own child process, back to
back so they see the same load; the balls by a grid encoding that has no neighbourhood. The
optimum must agree (the script stops otherwise). Prints one Markdown table with the ratio
balls / boxes.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from auto_runner import run_in_tree

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

CHILD = r"""
import json, sys, time
sys.path.insert(0, {here!r})
from auto_runner import _instance
import symplan.symbolic as S
import symplan.symbolic.grid_encoding as ge
req = json.loads(sys.argv[1])
if req["regions"] == "balls":
    ge.GridEncoding.neighbourhood = lambda self, layout, radius: None
system, view, automaton, formula, pi = _instance(req)
best, spent = float("inf"), 0.0
for _ in range(3):
    t = time.process_time()
    lasso = S.solve(system, automaton, pi, "suffix")
    took = time.process_time() - t
    best, spent = min(best, took), spent + took
    if spent > 1.0:
        break
print(json.dumps({{"cpu_s": best, "cost": str(lasso.cost), "method": lasso.stats.get("method")}}))
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="128,256,512,1024")
    ap.add_argument("--missions", default="A,D")
    ap.add_argument("--seeds", default="0,1,2,3", help="grid seeds, one row each")
    ap.add_argument("--timeout", type=float, default=300)
    args = ap.parse_args()
    head = ["N", "seed", "mission", "balls s", "boxes s", "balls / boxes", "optimum"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for n, seed in ((int(x), int(s)) for x in args.sizes.split(",") for s in args.seeds.split(",")):
        for mission in args.missions.split(","):
            cells, runs = [], []
            for regions in ("balls", "boxes"):
                req = {"family": "grid", "n": n, "seed": seed, "mission": mission, "length_period": 0,
                       "regions": regions}
                r = run_in_tree(CHILD.format(here=str(HERE)), json.dumps(req), ROOT, args.timeout)
                runs.append(r)
                cells.append(f"{r['cpu_s']:.2f} ({r['method']})" if r["status"] == "ok" else r["status"])
            costs = {r["cost"] for r in runs if r["status"] == "ok"}
            if len(costs) > 1:
                raise SystemExit(f"the optima differ at {n}² seed {seed} mission {mission}: {runs}")
            first, last = runs
            ratio = f"{first['cpu_s'] / last['cpu_s']:.1f}×" if first["status"] == last["status"] == "ok" else "—"
            lines.append("| " + " | ".join([str(n), str(seed), mission, *cells, ratio, next(iter(costs), "—")]) + " |")
            print(lines[-1], flush=True)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
