"""A road grid to its first explicit plan: the state-by-state build against the numpy one, same run.

    .venv/bin/python benchmarks/grid_build.py [--sizes 64,128,256] [--mission A]

For each size, in one process: build the aperiodic grid (every road length drawn) with
``symplan.systems.grid.explicit_system`` and plan it once with the explicit engine (cost
suffix), then the same with ``symplan.systems.grid_ts.grid_ts``; CPU seconds of the build, of
the first solve (which converts the system to the engine's arrays) and of both. Prints a
Markdown table; benchmarks/README.md ("Grid → explicit system") records a run.
"""

from __future__ import annotations

import argparse
import time

import symplan.explicit
from symplan.ltl.translate import translate
from symplan.systems.grid import explicit_system, grid_spec
from symplan.systems.grid_ts import grid_ts
from symplan.verify import specification
from symplan.workloads.grid_missions import mission


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="64,128,256")
    ap.add_argument("--mission", default="A")
    args = ap.parse_args()
    m = mission(args.mission)
    automaton = translate(specification(m.formula, m.pi))
    print("| N | state by state: build + first solve s | numpy: build + first solve s | speed-up |")
    print("|---|---|---|---|")
    for n in (int(x) for x in args.sizes.split(",")):
        spec = grid_spec(n, seed=0, length_period=None)
        cells, totals, costs = [], [], set()
        for build in (explicit_system, grid_ts):
            t = time.process_time()
            system = build(spec)
            built = time.process_time()
            costs.add(symplan.explicit.solve(system, automaton, m.pi, "suffix").cost)
            done = time.process_time()
            cells.append(f"{built - t:.3f} + {done - built:.3f} = {done - t:.2f}")
            totals.append(done - t)
        assert len(costs) == 1, costs  # the two builds are the same system
        print(f"| {n} | {cells[0]} | {cells[1]} | {totals[0] / totals[1]:.1f}× |", flush=True)


if __name__ == "__main__":
    main()
