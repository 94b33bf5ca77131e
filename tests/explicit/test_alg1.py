"""Alg. 1 (Min-Bottleneck-Cycle) on plain graphs: segment costs d0/d1 and the bottleneck search.

The graphs are given directly with their F and S sets (no automaton), as in the paper's Fig. 5.
"""

from __future__ import annotations

import numpy as np

from symplan.explicit.bottleneck import min_bottleneck_cycle
from symplan.explicit.product import Product
from symplan.explicit.shortest_paths import SegmentGraph


def graph(n: int, edges, f=(), s=()) -> Product:
    """Return a ``Product`` standing for the plain graph ``edges`` = (u, v, w) on 0..n-1."""
    edges = sorted(edges)
    src = np.array([e[0] for e in edges], dtype=np.int64)
    indptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(src, minlength=n), out=indptr[1:])
    acc, pi = np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
    acc[list(f)] = True
    pi[list(s)] = True
    return Product(
        system=np.arange(n), buchi=np.zeros(n, dtype=np.int64), indptr=indptr,
        indices=np.array([e[1] for e in edges], dtype=np.int64),
        weights=np.array([e[2] for e in edges], dtype=np.int64),
        initial=np.array([0]), accepting=acc, pi=pi, full_size=n,
    )


def costs(prod: Product) -> tuple[dict, dict]:
    """Return d0 and d1 as dicts keyed by (S-vertex, S-vertex) product vertices."""
    g = SegmentGraph(prod)
    seg = g.segments()
    sv = g.s_vertices
    d0 = {(int(sv[a]), int(sv[b])): int(c) for a, b, c in zip(seg.a0, seg.b0, seg.c0)}
    d1 = {(int(sv[a]), int(sv[b])): int(c) for a, b, c in zip(seg.a1, seg.b1, seg.c1)}
    return d0, d1


def optimum(prod: Product):
    g = SegmentGraph(prod)
    plan = min_bottleneck_cycle(g.segments(), g.ns)
    return None if plan is None else (plan.value, tuple(int(g.s_vertices[i]) for i in plan.cycle))


# A Fig. 5-like instance: 12 vertices, F = {f}, S = {s1, s2, s3, s4}.
S1, S2, S3, S4, F, V1, V2, V3, V4, V5, V6, V7 = range(12)
FIG5 = [
    (S1, V1, 2), (V1, S2, 2),  # ring s1 → s2: 4
    (S2, V2, 3), (V2, S3, 3),  # s2 → s3: 6
    (S3, V3, 2), (V3, S4, 2),  # s3 → s4: 4
    (S4, V4, 3), (V4, S1, 2),  # s4 → s1: 5
    (S2, V5, 2), (V5, F, 2), (F, V6, 2), (V6, S3, 2),  # s2 → f → s3: 8, the cheap way through F
    (S1, V7, 4), (V7, F, 3),  # s1 → f → s3: 11
    (V6, V2, 1),  # f → v6 → v2 → s3 = 2+1+3 = 6 > 4: not better, a distractor
]


def test_fig5_segments():
    d0, d1 = costs(graph(12, FIG5, f=[F], s=[S1, S2, S3, S4]))
    # d0: the ring, and the F-detours where they are cheapest overall (s2→s3 ring 6 < 8)
    assert d0 == {(S1, S2): 4, (S2, S3): 6, (S3, S4): 4, (S4, S1): 5, (S1, S3): 11}
    # d1: only the segments whose interior meets f
    assert d1 == {(S2, S3): 8, (S1, S3): 11}


def test_fig5_optimum_is_the_segment_through_f():
    # Every cycle through F uses s2→f→s3 (8) or s1→f→s3 (11); the first closes with
    # s3→s4→s1→s2 (4, 5, 4): bottleneck 8, between the S-vertices just before and after F.
    value, cycle = optimum(graph(12, FIG5, f=[F], s=[S1, S2, S3, S4]))
    assert value == 8
    assert cycle == (S2, S3, S4, S1)


def test_cycle_with_a_single_s_state_and_self_loop():
    # s = 0 in S and F with a self-loop of weight 3, and a 2-cycle 0 → 1 → 0 of weight 1 + 1
    prod = graph(2, [(0, 0, 3), (0, 1, 1), (1, 0, 1)], f=[0], s=[0])
    d0, d1 = costs(prod)
    assert d0 == {(0, 0): 2} and d1 == {(0, 0): 2}  # the endpoint in F makes every segment an F one
    assert optimum(prod) == (2, (0,))


def test_f_state_that_is_an_s_state_ends_a_segment():
    # 0 (S) → 1 (S, F) → 0: segments 0→1 and 1→0, both meeting F at an endpoint
    prod = graph(2, [(0, 1, 5), (1, 0, 7)], f=[1], s=[0, 1])
    d0, d1 = costs(prod)
    assert d0 == d1 == {(0, 1): 5, (1, 0): 7}
    assert optimum(prod) == (7, (0, 1))


def test_segment_stops_at_the_first_s_state():
    # 0 → 1 → 2 with 1 in S: no segment 0 → 2; F = {2} is only met on segment 1 → 2
    prod = graph(3, [(0, 1, 1), (1, 2, 1), (2, 0, 1)], f=[2], s=[0, 1])
    d0, d1 = costs(prod)
    assert d0 == {(0, 1): 1, (1, 0): 2}
    assert d1 == {(1, 0): 2}
    assert optimum(prod) == (2, (1, 0))


def test_f_outside_any_cycle_with_s_means_no_cycle():
    # 0 (S) ⇄ 1, and F = {2} only reachable, not on a cycle
    prod = graph(3, [(0, 1, 1), (1, 0, 1), (1, 2, 1), (2, 2, 1)], f=[2], s=[0])
    assert optimum(prod) is None


def test_f_on_a_cycle_without_s_means_no_cycle():
    prod = graph(3, [(0, 1, 1), (1, 0, 1), (1, 2, 1), (2, 2, 1)], f=[2], s=[0, 1])
    assert optimum(prod) is None


def test_bottleneck_not_total_weight():
    # Two cycles through F at s=0: one long with many S-visits (segments 3 each, total 9),
    # one short with one visit (total 5). The bottleneck prefers the long one.
    edges = [(0, 1, 3), (1, 2, 3), (2, 0, 3), (0, 3, 2), (3, 0, 3)]
    prod = graph(4, edges, f=[0], s=[0, 1, 2])
    assert optimum(prod) == (3, (0, 1, 2))


def test_paper_join_over_f_agrees_with_layered_segments():
    # Alg. 1 as the paper writes it (D_{S→F} + D_{F→S} minimized over F, both sides) against the
    # layered search, on random products, with and without a limit
    import random

    from randomized import random_buchi, random_system

    from symplan.explicit.product import build_product
    from symplan.explicit.shortest_paths import segments_by_join
    from symplan.ltl.syntax import Prop

    sides = set()
    for seed in range(60):
        rng = random.Random(900 + seed)
        ts, aut = random_system(rng, 3, 25, 4), random_buchi(rng)
        prod = build_product(ts, aut, Prop("p"))
        g = SegmentGraph(prod)
        sides.add(2 * int((prod.accepting & ~prod.pi).sum()) < g.ns)
        for limit in (np.inf, 6):
            a, b = segments_by_join(prod, limit), g.segments(limit)
            for name in ("0", "1"):
                got = sorted(zip(*(getattr(a, k + name).tolist() for k in "abc")))
                want = sorted(zip(*(getattr(b, k + name).tolist() for k in "abc")))
                assert got == want, f"seed {900 + seed} limit {limit} d{name}"
    assert sides == {True, False}  # both the per-S and the per-F side were exercised
