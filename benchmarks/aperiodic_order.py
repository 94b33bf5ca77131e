"""Aperiodic road grids: the symbolic engine with the coordinates interleaved or in blocks, with and without the glance.

    .venv/bin/python benchmarks/aperiodic_order.py [--sizes 128,256,512,1024] [--missions A,B,D,F]
        [--glance IMAGES] [--timeout 300]

Every road length of these grids is drawn on its own (``auto_grids.py --length-period 0``). Each
row times ``symplan.symbolic.solve`` (default method; CPU seconds, best of 3 while a run takes
under a second, the grid built outside the clock) four ways, each in its own child process,
back to back so they see the same load:

    interleaved       x and y interleaved, no glance (``GridEncoding.blocked`` off,
                      ``counter.GLANCE_IMAGES = 0``): the engine before both changes
    + glance          interleaved, with the glance at every fair state
    blocked           x's bits above y's, no glance
    blocked + glance  both: the default from ``BLOCKED_FROM`` on

The optimum must agree in all four (the script stops otherwise). Prints one Markdown table with
each cell's method and the ratio of the first column to the last.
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
import symplan.symbolic.counter as counter
import symplan.symbolic.grid_encoding as ge
req = json.loads(sys.argv[1])
ge.BLOCKED_FROM = 1 if req["blocked"] else 1 << 60
counter.GLANCE_IMAGES = req["glance"]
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
                  "relation_nodes": lasso.stats.get("relation_nodes")}}))
"""



def ways(glance: int) -> tuple[tuple[str, bool, int], ...]:
    """Return the four columns: (name, blocked, glance images)."""
    return (("interleaved", False, 0), ("+ glance", False, glance), ("blocked", True, 0),
            ("blocked + glance", True, glance))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="128,256,512,1024")
    ap.add_argument("--missions", default="A,B,D,F")
    ap.add_argument("--timeout", type=float, default=300)
    ap.add_argument("--glance", type=int, default=None, help="the glance's images (default: the engine's)")
    args = ap.parse_args()
    if args.glance is None:
        from symplan.symbolic.counter import GLANCE_IMAGES
        args.glance = GLANCE_IMAGES
    columns = ways(args.glance)
    head = ["N", "mission", *(w[0] + " s" for w in columns), "interleaved / blocked + glance", "optimum"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for n in (int(x) for x in args.sizes.split(",")):
        for mission in args.missions.split(","):
            cells, runs = [], []
            for _, blocked, glance in columns:
                req = {"family": "grid", "n": n, "mission": mission, "length_period": 0,
                       "blocked": blocked, "glance": glance}
                r = run_in_tree(CHILD.format(here=str(HERE)), json.dumps(req), ROOT, args.timeout)
                runs.append(r)
                cells.append(f"{r['cpu_s']:.2f} ({r['method']})" if r["status"] == "ok" else r["status"])
            costs = {r["cost"] for r in runs if r["status"] == "ok"}
            if len(costs) > 1:
                raise SystemExit(f"the optima differ at {n}² mission {mission}: {runs}")
            first, last = runs[0], runs[-1]
            ratio = f"{first['cpu_s'] / last['cpu_s']:.1f}×" if first["status"] == last["status"] == "ok" else "—"
            lines.append("| " + " | ".join([str(n), mission, *cells, ratio, next(iter(costs), "—")]) + " |")
            print(lines[-1], flush=True)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
