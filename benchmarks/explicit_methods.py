"""The explicit engine's two decision procedures side by side: the pair table and the fixpoint, same run.

    .venv/bin/python benchmarks/explicit_methods.py [--families testbed,grid,uniform,geometric]
        [--grids 32,64,128] [--sizes 10000,100000] [--modes suffix,run,lex]

For every instance and cost mode, ``symplan.explicit.solve`` with ``procedure="pairs"`` and with
``procedure="fixpoint"`` (CPU seconds of the solve, building the system outside the clock), the two
optima (they must agree: the script stops otherwise), and what ``procedure="auto"`` chose. Families:
the testbed's cases A–G (26 states, exact weights), road grids with dense lots (density 1/4,
missions A, D) and sparse lots (1/64, mission A), and the unstructured systems of
``symbolic_unstructured.py`` (missions A and D). Prints a Markdown table; the numbers are recorded
in benchmarks/README.md ("Explicit engine: the bottleneck without a table of segments").
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

from symbolic_unstructured import random_system

from symplan.explicit import solve
from symplan.explicit.optimal_run import prefer_fixpoint
from symplan.explicit.product import build_product
from symplan.ltl.parse import parse, parse_propositional
from symplan.ltl.translate import translate
from symplan.systems.grid import explicit_system, grid_spec
from symplan.systems.json_io import load_system
from symplan.verify import specification
from symplan.workloads.cases import load_missions
from symplan.workloads.grid_missions import mission


def instances(args: argparse.Namespace) -> Iterator[tuple[str, Any, Any, Any]]:
    """Yield (name, system, automaton, pi)."""
    families = args.families.split(",")
    missions = load_missions()
    if "testbed" in families:
        ts = load_system(missions.system)
        for case in "ABCDEFG":
            m = missions.case(case)
            pi = parse_propositional(m.pi) if isinstance(m.pi, str) else m.pi
            f = parse(m.formula) if isinstance(m.formula, str) else m.formula
            yield f"testbed {case}", ts, translate(specification(f, pi)), pi
    if "grid" in families:
        for n in (int(x) for x in args.grids.split(",")):
            for density, keys in (("0.25", "AD"), ("0.015625", "A")):
                system = explicit_system(grid_spec(n, seed=0, density=density))
                for key in keys:
                    m = mission(key)
                    yield f"grid {n}² d {density} {key}", system, translate(m.formula), m.pi
    for family in ("uniform", "geometric"):
        if family not in families:
            continue
        for n in (int(x) for x in args.sizes.split(",")):
            ts = random_system(n, 1 + n, 3, 5, 0.1, family)
            for case in "AD":
                m = missions.case(case)
                pi = parse_propositional(m.pi) if isinstance(m.pi, str) else m.pi
                f = parse(m.formula) if isinstance(m.formula, str) else m.formula
                yield f"{family} {n} {case}", ts, translate(specification(f, pi)), pi


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--families", default="testbed,grid,uniform,geometric")
    ap.add_argument("--grids", default="32,64,128")
    ap.add_argument("--sizes", default="10000,100000")
    ap.add_argument("--modes", default="suffix,run,lex")
    args = ap.parse_args()
    print(f"machine: {platform.machine()}, python {platform.python_version()}; CPU s of solve")
    print("| instance | product states | π-states | mode | optimum | pairs s | fixpoint s | pairs / fixpoint | auto |")
    print("|---|---:|---:|---|---:|---:|---:|---:|---|")
    for name, system, automaton, pi in instances(args):
        prod = build_product(system, automaton, pi)
        auto = "fixpoint" if prefer_fixpoint(prod) else "pairs"
        for mode in args.modes.split(","):
            got: dict[str, tuple[Any, float]] = {}
            for method in ("pairs", "fixpoint"):
                t = time.process_time()
                lasso = solve(system, automaton, pi, mode, procedure=method)
                value = lasso.cost if mode == "suffix" else lasso.cost_run if mode == "run" else (lasso.cost,
                                                                                                   lasso.cost_run)
                got[method] = (value, time.process_time() - t)
            if got["pairs"][0] != got["fixpoint"][0]:
                raise SystemExit(f"{name} {mode}: the methods disagree: {got}")
            p, f = got["pairs"][1], got["fixpoint"][1]
            value = got["pairs"][0]
            shown = "/".join(str(x) for x in value) if isinstance(value, tuple) else str(value)
            print(f"| {name} | {prod.num_vertices:,} | {int(prod.pi.sum()):,} | {mode} | {shown} | {p:.3f} | {f:.3f} "
                  f"| {p / max(f, 1e-9):.2f} | {auto} |", flush=True)


if __name__ == "__main__":
    main()
