"""Memory and CPU of the product's graph accessors against the per-edge ways of writing them.

    .venv/bin/python benchmarks/product_accessors.py --size 512

Builds the road grid (mission A, lots density 1/4) and its product, then measures with
tracemalloc, per reachable product state: the bytes a result holds and the peak while it is
computed. Compared: the fair-cycle check of ``optimal_run`` (components of every edge's ends)
against ``Product.strong_components``; a reverse graph by an argsort of all edges with int32
weight copies against ``Product.reverse`` (a counting pass, one-byte weight classes).
"""

from __future__ import annotations

import argparse
import sys
import time
import tracemalloc
from collections.abc import Callable
from pathlib import Path
from typing import Any

if "symplan" not in sys.modules and not any(Path(p, "symplan").is_dir() for p in sys.path[1:] if p):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout without install

import numpy as np

from symplan.explicit.optimal_run import _has_fair_cycle
from symplan.explicit.product import Product, build_product
from symplan.ltl.translate import translate
from symplan.systems.grid import explicit_system, grid_spec
from symplan.workloads.grid_missions import mission


def fair_by_components(prod: Product) -> bool:
    comp, cyclic = prod.strong_components()
    k = len(cyclic)
    has_f = np.bincount(comp, weights=prod.accepting, minlength=k) > 0
    has_s = np.bincount(comp, weights=prod.pi, minlength=k) > 0
    return bool((cyclic & has_f & has_s).any())


def reverse_by_argsort(prod: Product) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    n = prod.num_vertices
    w = prod.weights.astype(np.int32)
    order = np.argsort(prod.indices, kind="stable")
    indptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(prod.indices, minlength=n), out=indptr[1:])
    src = np.repeat(np.arange(n, dtype=prod.indices.dtype), np.diff(prod.indptr))
    return indptr, src[order], w[order]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=512)
    args = ap.parse_args()
    m = mission("A")
    system = explicit_system(grid_spec(args.size, seed=0, density="0.25"))
    prod = build_product(system, translate(m.formula), m.pi)
    n = prod.num_vertices
    print(f"grid {args.size}², mission A, {n:,} reachable product states, {prod.num_edges:,} edges")
    print("| computation | CPU s | held bytes / state | peak bytes / state |")
    print("|---|---:|---:|---:|")
    ways: list[tuple[str, Callable[[Product], Any]]] = [
        ("fair-cycle check, per-edge components (`optimal_run`)", _has_fair_cycle),
        ("fair-cycle check, `Product.strong_components`", fair_by_components),
        ("reverse graph, argsort of all edges + int32 weights", reverse_by_argsort),
        ("reverse graph, `Product.reverse`", Product.reverse),
    ]
    answers = []
    for name, way in ways:
        tracemalloc.start()
        t = time.process_time()
        result = way(prod)
        cpu = time.process_time() - t
        held, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        print(f"| {name} | {cpu:.2f} | {held / n:.0f} | {peak / n:.0f} |")
        answers.append(result)
        del result
    assert answers[0] == answers[1]
    by_argsort, counted = answers[2], answers[3]
    assert np.array_equal(by_argsort[0], counted[0]) and np.array_equal(by_argsort[1], counted[1])
    assert np.array_equal(by_argsort[2], prod.weight_table[counted[2]])


if __name__ == "__main__":
    main()
