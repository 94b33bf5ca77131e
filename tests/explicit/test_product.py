"""The reachable product (Def. 4.1, source-label convention), built both ways, against a direct search."""

from __future__ import annotations

import random

import numpy as np
from randomized import random_buchi, random_system

from symplan.explicit.product import build_product
from symplan.ltl.syntax import Prop, evaluate


def reference_product(ts, aut, pi):
    """The reachable product by a plain Python search over (q, s) pairs."""
    start = [(ts.initial, s) for s in sorted(aut.initial)]
    seen, stack, edges = set(start), list(start), set()
    while stack:
        q, s = stack.pop()
        for q2, w in ts.successors[q]:
            for s2 in aut.successors(s, ts.labels[q]):  # the automaton reads the source's label
                edges.add(((q, s), (q2, s2), w))
                if (q2, s2) not in seen:
                    seen.add((q2, s2))
                    stack.append((q2, s2))
    return seen, edges


def test_product_matches_a_direct_search_both_ways():
    for seed in range(150):
        rng = random.Random(seed)
        ts, aut = random_system(rng, 2, 12, 4), random_buchi(rng)
        pi = Prop("p")
        states, edges = reference_product(ts, aut, pi)
        _, scale = ts.integer_weights
        for full_max in (0, 10**6):  # level-by-level frontier, then one BFS over the whole product
            prod = build_product(ts, aut, pi, full_edges_max=full_max)
            pairs = list(zip(prod.system.tolist(), prod.buchi.tolist()))
            assert set(pairs) == states and len(pairs) == len(states), seed
            assert pairs == sorted(pairs)  # numbered by flat id q·|S| + s: deterministic
            got = {(pairs[u], pairs[v], int(w) * scale)
                   for u, v, w in zip(prod.edge_sources(), prod.indices, prod.weights)}
            assert got == edges and prod.num_edges == len(edges), seed
            assert np.all(np.diff(prod.indptr) >= 0)
            assert [pairs[v] for v in prod.initial] == [(ts.initial, s) for s in sorted(aut.initial)]
            for v, (q, s) in enumerate(pairs):
                assert prod.accepting[v] == (s in aut.accepting)
                assert prod.pi[v] == evaluate(pi, ts.labels[q])
            assert prod.full_size == ts.num_states * aut.num_states
