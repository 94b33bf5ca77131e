"""The source bits below everything (``sources="bottom"``) plan exactly like interleaved ones, and who gets them."""

from __future__ import annotations

import random
from fractions import Fraction

import pytest

from tests.oracle import check_lasso
from tests.symbolic.random_instances import PIS, random_buchi, random_system

from symplan.errors import Infeasible
from symplan.explicit import solve as explicit_solve
from symplan.symbolic import ExplicitEncoding, solve
from symplan.systems.ts import WeightedTS


KEY = {"suffix": lambda l: (l.cost,), "run": lambda l: (l.cost_run,), "lex": lambda l: (l.cost, l.cost_run)}


class SourcesBelow(ExplicitEncoding):
    """An explicit encoding forced to put the source bits at the bottom, whatever its size."""

    source_placement = "bottom"


def _or_none(fn, *args, **kw):
    try:
        return fn(*args, **kw)
    except Infeasible:
        return None


@pytest.mark.parametrize("method", ["pairs", "seg"])
def test_sources_at_the_bottom_give_the_explicit_optima(method):
    checked = 0
    for seed in range(60):
        rng = random.Random(10_000 + seed)
        system, automaton, pi = random_system(rng), random_buchi(rng), rng.choice(PIS)
        for mode in ("suffix", "run", "lex"):
            ref = _or_none(explicit_solve, system, automaton, pi, mode)
            got = _or_none(solve, SourcesBelow(system), automaton, pi, mode, method=method)
            where = f"seed {10_000 + seed}, {mode}, {method}"
            assert (got is None) == (ref is None), where
            if got is None:
                continue
            assert got.stats["sources"] == "bottom", where
            assert KEY[mode](got) == KEY[mode](ref), where
            check_lasso(system, automaton, pi, got)
            checked += 1
    assert checked > 50


def _random_graph(n: int, local: bool) -> WeightedTS:
    rng = random.Random(n)
    if local:  # a cycle with chords to near states, listed in shuffled order
        pairs = {(k, (k + d) % n) for k in range(n) for d in (1, 2, -1)}
    else:
        pairs = {(k, rng.randrange(n)) for k in range(n) for _ in range(3)} | {(k, (k + 1) % n) for k in range(n)}
    perm = list(range(n))
    rng.shuffle(perm)
    edges = tuple(sorted((perm[a], perm[b], Fraction(1 + (a * b) % 3)) for a, b in pairs))
    return WeightedTS(tuple(f"s{i}" for i in range(n)), perm[0], (frozenset(),) * n, edges)


def test_only_large_systems_without_locality_get_their_sources_at_the_bottom():
    big = ExplicitEncoding.LOCAL_MIN_STATES
    assert ExplicitEncoding(_random_graph(big, local=False)).source_placement == "bottom"
    assert ExplicitEncoding(_random_graph(big, local=True)).source_placement == "interleaved"
    # shuffled codes hide the cycle's locality; breadth-first codes find it again
    assert ExplicitEncoding(_random_graph(big, local=True), "given").source_placement == "bottom"
    assert ExplicitEncoding(_random_graph(big // 4, local=False)).source_placement == "interleaved"
