"""Aperiodic road grids: the symbolic engine with the coordinates interleaved or in blocks, same run, several seeds.

    .venv/bin/python benchmarks/aperiodic_order.py [--sizes 128,256,512,1024] [--missions A,B,D,F]
        [--seeds 0,1,2] [--timeout 300]

Every road length of these grids is drawn on its own (``auto_grids.py --length-period 0``), and
each seed draws another grid (its lengths and lots; 0 is the seed of every other table). Each row
times ``symplan.symbolic.solve`` (default method; CPU seconds, best of 3 while a run takes under
a second, the grid built outside the clock) with x and y interleaved and with x's bits above y's
(``GridEncoding.blocked``, forced on or off for the row by ``BLOCKED_FROM``), each in its own child
process, back to back so they see the same load. The optimum must agree (the script stops
otherwise). Prints one Markdown table with each cell's method and the ratio interleaved / blocked.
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
ge.BLOCKED_FROM = 1 if req["blocked"] else 1 << 60
system, view, automaton, formula, pi = _instance(req)
best, spent = float("inf"), 0.0
for _ in range(3):
    t = time.process_time()
    lasso = S.solve(system, automaton, pi, "suffix")
    took = time.process_time() - t
    best, spent = min(best, took), spent + took
    if spent > 1.0:
        break
print(json.dumps({{"cpu_s": best, "cost": str(lasso.cost), "method": lasso.stats.get("method"),
                  "coordinates": lasso.stats.get("coordinates")}}))
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="128,256,512,1024")
    ap.add_argument("--missions", default="A,B,D,F")
    ap.add_argument("--seeds", default="0", help="grid seeds, one row each")
    ap.add_argument("--timeout", type=float, default=300)
    args = ap.parse_args()
    head = ["N", "seed", "mission", "interleaved s", "blocked s", "interleaved / blocked", "optimum"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for n, seed in ((int(x), int(s)) for x in args.sizes.split(",") for s in args.seeds.split(",")):
        for mission in args.missions.split(","):
            cells, runs = [], []
            for blocked in (False, True):
                req = {"family": "grid", "n": n, "seed": seed, "mission": mission, "length_period": 0,
                       "blocked": blocked}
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
