"""Time writing and reading a 64×64 road grid (16,384 states) as JSON: ``python benchmarks/systems_json.py``."""

from __future__ import annotations

import time

from symplan.systems import dumps_system, read_system
from symplan.systems.grid import grid_system


def main(n: int = 64, repeats: int = 3) -> None:
    ts = grid_system(n)
    best_dump = best_read = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        text = dumps_system(ts)
        t1 = time.perf_counter()
        back = read_system(text)
        t2 = time.perf_counter()
        best_dump, best_read = min(best_dump, t1 - t0), min(best_read, t2 - t1)
    if back != ts:
        raise SystemExit("round trip changed the system")
    print(f"grid {n}x{n}: {ts.num_states} states, {ts.num_edges} edges, {len(text) / 1e6:.1f} MB JSON; "
          f"dumps_system {best_dump:.2f} s, read_system {best_read:.2f} s (best of {repeats})")


if __name__ == "__main__":
    main()
