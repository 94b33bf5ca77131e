"""The symbolic engine's cost layers before and after, same run: aperiodic and periodic grids, far lots.

    .venv/bin/python benchmarks/sym_layers.py [--before DIR] [--after DIR]
        [--rows aperiodic:256,512 periodic:1024 far:64,128 uniform:1000] [--missions A,D] [--cost suffix]
        [--timeout 300]

``uniform`` and ``geometric`` rows are the unstructured systems of ``auto_unstructured.py`` (n states).

``DIR`` holds an older ``symplan`` package (e.g. ``git archive <commit> symplan | tar -x -C DIR``);
each row runs in a child process, first with ``DIR`` put first on ``PYTHONPATH`` ("before"), then
with this checkout or ``--after DIR`` ("after"), back to back, so both see the same machine load. A row times
``symplan.symbolic.solve`` (CPU seconds, best of 3 while a run takes under a second; the grid's
construction outside the clock) with its default method, and prints a Markdown table with the
method each side ran, the optimum (which must agree) and the ratio before / after. Without
``--before`` only the "after" side runs (sizes too large to run twice), its peak RSS beside it.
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
req = json.loads(sys.argv[1])
system, view, automaton, formula, pi = _instance(req)
best, spent = float("inf"), 0.0
for _ in range(3):
    t = time.process_time()
    lasso = S.solve(system, automaton, pi, req["cost"])
    took = time.process_time() - t
    best, spent = min(best, took), spent + took
    if spent > 1.0:
        break
import resource
print(json.dumps({{"cpu_s": best, "cost": str(lasso.cost), "cost_run": str(lasso.cost_run),
                  "method": lasso.stats.get("method"), "images": lasso.stats.get("image_ops"),
                  "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss // 1024}}))
"""


def run(req: dict, tree: Path | None, timeout: float) -> dict:
    """Run ``req`` in a child process importing ``symplan`` from ``tree`` (default: this checkout)."""
    return run_in_tree(CHILD.format(here=str(HERE)), json.dumps(req), ROOT if tree is None else tree, timeout)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", type=Path, default=None, help="default: run the after side only")
    ap.add_argument("--after", type=Path, default=None, help="default: this checkout")
    ap.add_argument("--rows", nargs="+", default=["aperiodic:256,512", "periodic:1024", "far:64,128,256,512"])
    ap.add_argument("--missions", default="A,D")
    ap.add_argument("--cost", default="suffix")
    ap.add_argument("--timeout", type=float, default=300)
    args = ap.parse_args()
    lines = ["| family | N | mission | cost | before s (method) | after s (method) | before / after | optimum |",
             "|---|---|---|---|---|---|---|---|"]
    for spec in args.rows:
        family, sizes = spec.split(":")
        for mission in args.missions.split(","):
            for n in (int(x) for x in sizes.split(",")):
                kind = {"far": "far-lots", "uniform": "uniform", "geometric": "geometric"}.get(family, "grid")
                req = {"family": kind, "n": n, "mission": mission,
                       "engine": "symbolic", "length_period": 0 if family == "aperiodic" else 8, "cost": args.cost}
                # before first, then after: back to back, under the same load
                old = {"status": "not run"} if args.before is None else run(req, args.before, args.timeout)
                new = run(req, args.after, args.timeout)
                rss = f" ({new['rss_mb']} MB)" if args.before is None and new["status"] == "ok" else ""
                keys = {"suffix": ("cost",), "run": ("cost_run",), "lex": ("cost", "cost_run")}[args.cost]
                if old["status"] == new["status"] == "ok" and any(old[k] != new[k] for k in keys):
                    raise SystemExit(f"the optima differ at {req}: {old} {new}")

                def cell(r: dict) -> str:
                    return f"{r['cpu_s']:.2f} ({r['method']})" if r["status"] == "ok" else r["status"]

                ratio = f"{old['cpu_s'] / new['cpu_s']:.1f}×" if old["status"] == new["status"] == "ok" else "—"
                c = new.get(keys[-1], old.get(keys[-1], "—"))
                row = [family, n, mission, args.cost, cell(old), cell(new) + rss, ratio, c]
                lines.append("| " + " | ".join(str(x) for x in row) + " |")
                print(lines[-1], flush=True)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
