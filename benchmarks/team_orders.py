"""Measure the symbolic team engine's variable orders and steps on one road-grid team, in one process.

    .venv/bin/python benchmarks/team_orders.py --grid 8 --robots 2
    .venv/bin/python benchmarks/team_orders.py --grid 3 --robots 3 --orders blocks,times-first
    .venv/bin/python benchmarks/team_orders.py --grid 8 --robots 2 --orders blocks --steps event,unit

Robots at distinct corners, mission T (every robot gathers infinitely often, π = upload by any
robot), cost C. For each order (``symplan.symbolic.team_encoding.ORDERS``) and each ``steps``
(``STEPS``: time units or one relation per team weight; default time units only) one plan; prints CPU
seconds of the plan, the team relation's BDD nodes (all weights together), the largest set and
the cost, which must be the same in every order. The numbers are recorded in benchmarks/team.md.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from symplan.ltl.parse import parse, parse_propositional
from symplan.ltl.translate import translate
from symplan.symbolic.team import ORDERS, solve_team
from symplan.symbolic.team_encoding import STEPS
from symplan.systems.grid import GridView, grid_spec
from symplan.team.model import team_of
from symplan.verify import specification


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grid", type=int, default=8)
    ap.add_argument("--robots", type=int, default=2)
    ap.add_argument("--orders", default=",".join(ORDERS))
    ap.add_argument("--steps", default="unit", help=f"comma-separated, of {', '.join(STEPS)}")
    args = ap.parse_args()
    spec = grid_spec(args.grid)
    team = team_of({f"r{i + 1}": GridView(spec.corner_start(i)) for i in range(args.robots)})
    pi = parse_propositional("upload")
    formula = parse(" & ".join(f"GF r{i + 1}.gather" for i in range(args.robots)))
    automaton = translate(specification(formula, pi))
    print(f"grid {args.grid}, {args.robots} robots, {automaton.num_states} Büchi states")
    print("| order | steps | CPU s | relation nodes | largest set nodes | cost | team states | images per phase |")
    print("|---|---|---|---|---|---|---|---|")
    for order in args.orders.split(","):
        for steps in args.steps.split(","):
            start = time.process_time()
            lasso = solve_team(team, automaton, pi, "suffix", order=order, steps=steps)
            cpu = time.process_time() - start
            s = lasso.stats
            print(f"| {order} | {steps} | {cpu:.2f} | {s['relation_nodes']} | {s['largest_set_nodes']} | "
                  f"{lasso.cost} | {lasso.team_states} | {s['image_ops_per_phase']} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
