"""The manager's own renaming and pick (one AndAbstract against an equality chain; one walk down the BDD) agree with dd's."""

from __future__ import annotations

import random

import pytest

from symplan.symbolic.layout import Field, Layout
from symplan.symbolic.manager import Manager

pytest.importorskip("dd.cudd")


def _random_function(bdd, names, rng):
    u = bdd.false
    for _ in range(rng.randint(1, 6)):
        u |= bdd.cube({v: rng.random() < 0.5 for v in rng.sample(names, rng.randint(1, min(6, len(names))))})
    return ~u if rng.random() < 0.5 else u


@pytest.mark.parametrize("sources", ["interleaved", "bottom"])
def test_renamings_equal_dd_let_on_any_function(sources):
    mgr = Manager("cudd")
    lay = Layout(mgr.bdd, (Field("x", 3), Field("y", 2)), 3, sources=sources)
    rng = random.Random(7)
    everything = list(lay.cur_vars + lay.nxt_vars + lay.src_vars + (lay.flag,))
    renamings = [lay.cur_to_nxt, lay.nxt_to_cur, lay.cur_to_src, lay.src_to_cur]
    for _ in range(300):
        u = _random_function(mgr.bdd, everything, rng)  # over both sides of the renaming too
        for r in renamings:
            assert mgr.let(r, u) == mgr.bdd.let(r, u)
    # the chain is used beside the bits and never for sources at the bottom (it would be exponential)
    used = {key for key, eq in mgr._equalities.items() if eq is not None}
    assert tuple(lay.cur_to_nxt.items()) in used
    assert (tuple(lay.cur_to_src.items()) in used) == (sources == "interleaved")
    # a swap is no one-way renaming: dd's renaming stays
    swap = {**lay.cur_to_nxt, **lay.nxt_to_cur}
    u = _random_function(mgr.bdd, everything, rng)
    assert mgr.let(swap, u) == mgr.bdd.let(swap, u)
    assert mgr._equalities[tuple(swap.items())] is None


def test_pick_returns_a_satisfying_assignment_of_the_care_variables():
    mgr = Manager("cudd")
    bdd = mgr.bdd
    names = [f"v{i}" for i in range(10)]
    bdd.declare(*names)
    rng = random.Random(3)
    picked = 0
    for _ in range(500):
        u = _random_function(bdd, names, rng)
        if u == bdd.false:
            with pytest.raises(ValueError):
                mgr.pick(u, names[:2])
            continue
        care = names[: rng.randint(0, 10)]
        a = mgr.pick(u, care)
        assert set(care) <= set(a) and set(a) <= set(names)
        assert bdd.let({v: a.get(v, False) for v in names}, u) == bdd.true
        picked += 1
    assert picked > 400
