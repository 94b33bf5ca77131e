"""The reachable product (Def. 4.1, source-label convention), built every way, against a direct search."""

from __future__ import annotations

import random
from fractions import Fraction

import numpy as np
import pytest
from randomized import random_buchi, random_system

import symplan.explicit.product as product_module
from symplan.explicit.arrays import SortedSet, weight_classes
from symplan.explicit.product import Product, build_product
from symplan.ltl.syntax import Prop, evaluate
from symplan.systems.ts import WeightedTS

# (full_edges_max, dense_slots): one scipy BFS over the whole product; the frontier search with
# one flag per flat id and a dense target map; the frontier search with a sorted set of the flat
# ids met and targets numbered by binary search
WAYS = ((10**6, 1 << 27), (0, 1 << 27), (0, 0))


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


def check_against_reference(ts, aut, pi, prod, tag) -> None:
    states, edges = reference_product(ts, aut, pi)
    _, scale = ts.integer_weights
    pairs = list(zip(prod.system.tolist(), prod.buchi.tolist()))
    assert set(pairs) == states and len(pairs) == len(states), tag
    assert pairs == sorted(pairs), tag  # numbered by flat id q·|S| + s: deterministic
    got = {(pairs[u], pairs[v], int(w) * scale)
           for u, v, w in zip(prod.edge_sources().tolist(), prod.indices.tolist(), prod.weights.tolist())}
    assert got == edges and prod.num_edges == len(edges), tag
    assert prod.indptr[0] == 0 and np.all(np.diff(prod.indptr) >= 0), tag
    rows = [prod.indices[prod.indptr[v]:prod.indptr[v + 1]].tolist() for v in range(prod.num_vertices)]
    assert all(r == sorted(r) and len(set(r)) == len(r) for r in rows), tag  # targets sorted, distinct
    assert [pairs[v] for v in prod.initial] == [(ts.initial, s) for s in sorted(aut.initial)], tag
    for v, (q, s) in enumerate(pairs):
        assert prod.accepting[v] == (s in aut.accepting), tag
        assert prod.pi[v] == evaluate(pi, ts.labels[q]), tag
    assert prod.full_size == ts.num_states * aut.num_states, tag
    assert prod.weight_table.tolist() == sorted(set(prod.weight_table.tolist())), tag


def test_product_matches_a_direct_search_every_way():
    for seed in range(150):
        rng = random.Random(seed)
        ts, aut = random_system(rng, 2, 12, 4), random_buchi(rng)
        pi = Prop("p")
        for full_max, dense_slots in WAYS:
            prod = build_product(ts, aut, pi, full_edges_max=full_max, dense_slots=dense_slots)
            check_against_reference(ts, aut, pi, prod, (seed, full_max, dense_slots))


def test_the_ways_agree_array_for_array_across_chunk_boundaries(monkeypatch):
    """Chunks of a few edges split frontiers and rows between chunks, successor lists are padded or
    not; nothing may depend on where or how."""
    for seed in range(40):
        rng = random.Random(1000 + seed)
        ts, aut = random_system(rng, 8, 30, 4), random_buchi(rng, 4)
        pi = Prop("q")
        built = []
        # successor lists padded to their longest (a broadcast per chunk) or never (np.repeat joins)
        for pad in (-1.0, float("inf")):
            monkeypatch.setattr(product_module, "PAD_SLACK", pad)
            for chunk in (1, 3, 7, 1 << 18):
                monkeypatch.setattr(product_module, "CHUNK_EDGES", chunk)
                for full_max, dense_slots in WAYS:
                    built.append(build_product(ts, aut, pi, full_edges_max=full_max, dense_slots=dense_slots))
        check_against_reference(ts, aut, pi, built[-1], seed)
        for other in built[:-1]:
            for name in Product.__slots__:
                a, b = getattr(other, name), getattr(built[-1], name)
                assert np.array_equal(a, b) and np.asarray(a).dtype == np.asarray(b).dtype, (seed, name)


def test_compact_dtypes():
    rng = random.Random(7)
    ts, aut = random_system(rng, 10, 12, 3), random_buchi(rng)
    prod = build_product(ts, aut, Prop("p"))
    assert prod.indices.dtype == np.int32 and prod.system.dtype == np.int32 and prod.buchi.dtype == np.int32
    assert prod.indptr.dtype == np.int64 and prod.initial.dtype == np.int64
    assert prod.weight_index.dtype == np.uint8 and prod.weights.dtype == np.int64


def test_weights_of_wide_range_stay_exact_python_ints():
    big = [Fraction(1), Fraction(10**40), Fraction(3 * 10**18 + 1), Fraction(7, 2)]
    edges = tuple((u, v, big[(u + v) % 4]) for u in range(4) for v in range(4) if v != u)
    ts = WeightedTS(tuple(f"q{i}" for i in range(4)), 0, (frozenset({"p"}),) + (frozenset(),) * 3, edges)
    rng = random.Random(3)
    for _ in range(10):
        aut = random_buchi(rng)
        for full_max, dense_slots in WAYS:
            prod = build_product(ts, aut, Prop("p"), full_edges_max=full_max, dense_slots=dense_slots)
            check_against_reference(ts, aut, Prop("p"), prod, (full_max, dense_slots))
            assert prod.weight_table.dtype == object
            assert all(type(w) is int for w in prod.weights.tolist())


def test_product_takes_weights_directly():
    weights = np.array([5, 2, 5, 9, 2], dtype=np.int64)
    p = Product(system=np.arange(3), buchi=np.zeros(3, dtype=np.int32), indptr=np.array([0, 2, 4, 5]),
                indices=np.array([1, 2, 0, 2, 0]), weights=weights, initial=np.array([0]),
                accepting=np.zeros(3, dtype=bool), pi=np.ones(3, dtype=bool), full_size=3)
    assert p.weights.tolist() == weights.tolist() and p.weight_table.tolist() == [2, 5, 9]
    with pytest.raises(TypeError):
        Product(system=p.system, buchi=p.buchi, indptr=p.indptr, indices=p.indices, initial=p.initial,
                accepting=p.accepting, pi=p.pi, full_size=3)


@pytest.mark.parametrize("values", [
    [], [4], [3, 1, 3, 1, 2], list(range(300)) * 2, [2**40, 1, 2**40], [-5, 7, -5], [10**30, 1, 10**30, 2],
])
def test_weight_classes(values):
    weights = np.empty(len(values), dtype=object) if any(abs(v) >= 2**62 for v in values) else np.array(
        values, dtype=np.int64)
    weights[:] = values
    table, index = weight_classes(weights)
    assert table[index].tolist() == values
    assert table.tolist() == sorted(set(values))
    assert index.dtype == (np.uint8 if len(set(values)) <= 256 else np.uint16)


def test_sorted_set_against_a_python_set():
    rng = random.Random(11)
    seen, reference = SortedSet(), set()
    for _ in range(200):
        keys = np.array([rng.randrange(500) for _ in range(rng.randrange(20))], dtype=np.int64)
        fresh = seen.fresh(keys)
        assert fresh.tolist() == sorted(set(keys.tolist()) - reference)
        reference |= set(keys.tolist())
    assert seen.sorted().tolist() == sorted(reference)


def _edges_of(prod):
    return list(zip(prod.edge_sources().tolist(), prod.indices.tolist(), prod.weights.tolist()))


def test_reverse_lists_every_edge_into_each_vertex(monkeypatch):
    for seed in range(60):
        rng = random.Random(2000 + seed)
        ts, aut = random_system(rng, 2, 20, 4), random_buchi(rng)
        monkeypatch.setattr(product_module, "CHUNK_EDGES", rng.choice((1, 2, 5, 1 << 18)))
        prod = build_product(ts, aut, Prop("p"))
        indptr, sources, weight_index = prod.reverse()
        assert sources.dtype == prod.indices.dtype and weight_index.dtype == prod.weight_index.dtype
        n = prod.num_vertices
        expected = [sorted((u, w) for u, v, w in _edges_of(prod) if v == t) for t in range(n)]
        got = [list(zip(sources[indptr[t]:indptr[t + 1]].tolist(),
                        prod.weight_table[weight_index[indptr[t]:indptr[t + 1]]].tolist())) for t in range(n)]
        assert got == expected, seed  # sources increasing within a row, weights carried along


def _reference_cyclic_components(prod):
    """Vertices on a cycle, by the definition: v reaches itself by a path of one edge or more."""
    succ = {v: set() for v in range(prod.num_vertices)}
    for u, v, _ in _edges_of(prod):
        succ[u].add(v)
    on_cycle = set()
    for v in succ:
        seen, stack = set(), list(succ[v])
        while stack:
            x = stack.pop()
            if x not in seen:
                seen.add(x)
                stack.extend(succ[x])
        if v in seen:
            on_cycle.add(v)
    reach = {}
    for v in succ:
        seen, stack = {v}, [v]
        while stack:
            for y in succ[stack.pop()]:
                if y not in seen:
                    seen.add(y)
                    stack.append(y)
        reach[v] = seen
    return on_cycle, reach


def test_strong_components_and_their_cycles(monkeypatch):
    for seed in range(80):
        rng = random.Random(3000 + seed)
        ts, aut = random_system(rng, 2, 14, 3), random_buchi(rng)
        monkeypatch.setattr(product_module, "CHUNK_EDGES", rng.choice((1, 3, 1 << 18)))
        prod = build_product(ts, aut, Prop("p"))
        comp, cyclic = prod.strong_components()
        on_cycle, reach = _reference_cyclic_components(prod)
        for u in range(prod.num_vertices):
            assert bool(cyclic[comp[u]]) == (u in on_cycle), seed
            for v in range(prod.num_vertices):
                assert (comp[u] == comp[v]) == (v in reach[u] and u in reach[v]), seed
