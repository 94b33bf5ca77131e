"""Two variants of the symbolic engine on aperiodic road grids, same run, several seeds: one Markdown table.

``aperiodic_order.py`` (the coordinates interleaved or in blocks) and ``counter_regions.py``
(the counter's probes near the start in balls or in boxes) differ only in the variant a child
process sets up before it plans. Each row times ``symplan.symbolic.solve`` (default method,
cost C; CPU seconds, best of 3 while a run takes under a second, the grid built outside the
clock) once per variant, each in its own child process, back to back so they see the same load.
The optimum must agree (the script stops otherwise); the ratio is the first variant's time over
the second's.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from auto_runner import run_in_tree

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

#: the child: ``{setup}`` reads the request ``req`` and sets the variant up
CHILD = r"""
import json, sys, time
sys.path.insert(0, {here!r})
from auto_runner import _instance
import symplan.symbolic as S
req = json.loads(sys.argv[1])
{setup}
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


def compare(description: str, setup: str, variants: tuple[str, str], missions: str = "A,B,D,F",
            seeds: str = "0") -> None:
    """Parse the command line (sizes, missions, seeds, timeout) and print the table of ``variants``.

    ``setup`` is the child's code that sets the variant ``req["variant"]`` up (one of ``variants``).
    """
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--sizes", default="128,256,512,1024")
    ap.add_argument("--missions", default=missions)
    ap.add_argument("--seeds", default=seeds, help="grid seeds, one row each")
    ap.add_argument("--timeout", type=float, default=300)
    args = ap.parse_args()
    code = CHILD.format(here=str(HERE), setup=setup)
    first, second = variants
    head = ["N", "seed", "mission", f"{first} s", f"{second} s", f"{first} / {second}", "optimum"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for n, seed in ((int(x), int(s)) for x in args.sizes.split(",") for s in args.seeds.split(",")):
        for mission in args.missions.split(","):
            cells, runs = [], []
            for variant in variants:
                req = {"family": "grid", "n": n, "seed": seed, "mission": mission, "length_period": 0,
                       "variant": variant}
                r = run_in_tree(code, json.dumps(req), ROOT, args.timeout)
                runs.append(r)
                cells.append(f"{r['cpu_s']:.2f} ({r['method']})" if r["status"] == "ok" else r["status"])
            costs = {r["cost"] for r in runs if r["status"] == "ok"}
            if len(costs) > 1:
                raise SystemExit(f"the optima differ at {n}² seed {seed} mission {mission}: {runs}")
            a, b = runs
            ratio = f"{a['cpu_s'] / b['cpu_s']:.1f}×" if a["status"] == b["status"] == "ok" else "—"
            lines.append("| " + " | ".join([str(n), str(seed), mission, *cells, ratio, next(iter(costs), "—")]) + " |")
            print(lines[-1], flush=True)
    print("\n".join(lines))
