"""The symbolic engine's fair states before and after the staged search toward F, same run.

    .venv/bin/python benchmarks/fair_stages.py --before DIR [--rows team:3x4,3x8,2x8,2x64 grid:256a,1024 testbed:A,E]
        [--timeout 600]

``DIR`` holds an older ``symplan`` package (``git archive <commit> symplan | tar -x -C DIR``). Each
row runs in a child process, first with ``DIR`` first on ``PYTHONPATH`` ("before"), then with this
checkout ("after"), back to back. A row plans once with the symbolic engine and reports the CPU
seconds of the whole solve, and the wall seconds and images of its ``fair`` phase (the Emerson–Lei
fixpoint over {F, π}; the pair table computes it only after failing probes, so a row it plans
without one shows none there); the optimum must agree. Rows:

- ``team:KxN``: K robots at distinct corners of an N×N road grid, mission T (every robot gathers
  infinitely often, π = upload by any robot), cost C, the team's unit-step encoding;
- ``grid:N`` / ``grid:Na``: one robot on an N×N road grid (lengths repeating every 8 blocks, or
  ``a``: drawn independently), mission D;
- ``testbed:M``: one robot on the 26-state testbed, mission M of ``encodings/missions.toml``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from auto_runner import run_in_tree

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

CHILD = r"""
import json, sys, time
sys.path.insert(0, {here!r})
import symplan.symbolic as S
from symplan.ltl.parse import as_formulas
from symplan.ltl.translate import translate
from symplan.verify import specification
kind, arg = sys.argv[1].split(":")
if kind == "team":
    from symplan.symbolic.team import solve_team
    from symplan.systems.grid import GridView, grid_spec
    from symplan.team.model import team_of
    k, n = (int(x) for x in arg.split("x"))
    spec = grid_spec(n)
    team = team_of({{f"r{{i + 1}}": GridView(spec.corner_start(i)) for i in range(k)}})
    mission, pi = as_formulas(" & ".join(f"GF r{{i + 1}}.gather" for i in range(k)), "upload")
    automaton = translate(specification(mission, pi))
    run = lambda: solve_team(team, automaton, pi, "suffix", count_team_states=False)
elif kind == "grid":
    from auto_runner import _instance
    req = {{"family": "grid", "n": int(arg.rstrip("a")), "mission": "D", "engine": "symbolic",
            "length_period": 0 if arg.endswith("a") else 8}}
    system, view, automaton, formula, pi = _instance(req)
    run = lambda: S.solve(system, automaton, pi, "suffix")
else:
    from symplan.systems.json_io import read_system
    from symplan.workloads.cases import load_missions
    missions = load_missions({missions!r})
    m = next(c for c in missions.cases if c.case == arg)
    system = read_system(missions.system.read_text(encoding="utf-8"), str(missions.system))
    mission, pi = as_formulas(m.formula, m.pi)
    automaton = translate(specification(mission, pi))
    run = lambda: S.solve(system, automaton, pi, "suffix")
t = time.process_time()
lasso = run()
took = time.process_time() - t
st = lasso.stats
print(json.dumps({{"cpu_s": took, "cost": str(lasso.cost), "fair_s": st["seconds"].get("fair"),
                  "fair_images": st["image_ops_per_phase"].get("fair"), "images": st["image_ops"]}}))
"""


def run(row: str, tree: Path, timeout: float) -> dict:
    """Run ``row`` in a child process importing ``symplan`` from ``tree``."""
    code = CHILD.format(here=str(HERE), missions=str(ROOT / "encodings" / "missions.toml"))
    return run_in_tree(code, row, tree, timeout)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", type=Path, required=True)
    ap.add_argument("--rows", nargs="+", default=["team:3x4,3x8,2x8,2x64", "grid:256a,1024", "testbed:A,E"])
    ap.add_argument("--timeout", type=float, default=600)
    args = ap.parse_args()
    rows = [f"{kind}:{x}" for spec in args.rows for kind, xs in [spec.split(":")] for x in xs.split(",")]
    print("| row | C | before: solve CPU s (fair wall s, fair images) | after: solve CPU s (fair wall s, fair images) "
          "| fair before / after | solve before / after |")
    print("|---|---|---|---|---|---|")
    for row in rows:
        before, after = run(row, args.before.resolve(), args.timeout), run(row, ROOT, args.timeout)

        def cell(r: dict) -> str:
            return r["status"] if r["status"] != "ok" else f"{r['cpu_s']:.2f} ({r['fair_s']:.2f}, {r['fair_images']})"

        ok = before["status"] == after["status"] == "ok"
        if ok and before["cost"] != after["cost"]:
            raise SystemExit(f"{row}: the optima differ ({before['cost']} against {after['cost']})")
        fair = f"{before['fair_s'] / after['fair_s']:.1f}×" if ok and after["fair_s"] else "—"
        solve = f"{before['cpu_s'] / after['cpu_s']:.2f}×" if ok and after["cpu_s"] else "—"
        cost = after.get("cost") or before.get("cost") or "—"
        print(f"| {row} | {cost} | {cell(before)} | {cell(after)} | {fair} | {solve} |", flush=True)


if __name__ == "__main__":
    main()
