"""The layout's bit vectors: every arithmetic predicate checked against integers, exhaustively."""

from __future__ import annotations

import itertools

import pytest

from symplan.symbolic.layout import Field, Layout, bits_for, from_sorted_keys
from symplan.symbolic.manager import Manager

WIDTH = 3


@pytest.fixture(params=["cudd", "autoref"])
def layout(request):
    mgr = Manager(request.param)
    return Layout(mgr.bdd, (Field("a", WIDTH), Field("b", WIDTH)), buchi_states=3)


def _models(lay: Layout, u) -> set[tuple[int, int, int, int]]:
    """Return the (a, b, a', b') of every assignment of the system's cur and nxt bits in ``u``."""
    care = [b for name in ("a", "b") for c in ("cur", "nxt") for b in lay.field_bits(name, c)]
    out = set()
    for m in lay.bdd.pick_iter(u, care_vars=set(care)):
        val = {}
        for name in ("a", "b"):
            for c in ("cur", "nxt"):
                v = 0
                for b in lay.field_bits(name, c):
                    v = (v << 1) | int(m[b])
                val[name, c] = v
        out.add((val["a", "cur"], val["b", "cur"], val["a", "nxt"], val["b", "nxt"]))
    return out


def _where(pred) -> set[tuple[int, int, int, int]]:
    return {t for t in itertools.product(range(1 << WIDTH), repeat=4) if pred(*t)}


def test_bits_for_counts_values():
    assert [bits_for(n) for n in (1, 2, 3, 4, 5, 8, 9)] == [1, 1, 2, 2, 3, 3, 4]


def test_order_interleaves_current_primed_and_source_bits(layout):
    levels = {v: layout.bdd.level_of_var(v) for v in layout.order}
    assert [levels[v] for v in layout.order] == sorted(levels.values())
    assert layout.order[:6] == ("a2", "a2'", "a2^", "b2", "b2'", "b2^")
    assert layout.state_bits == 2 * WIDTH + bits_for(3)


@pytest.mark.parametrize("c", range(-1, 10))
def test_comparisons_with_constants(layout, c):
    a = layout.cur("a")
    for name, pred, ref in (("eq", a.eq_const, lambda x: x == c), ("le", a.le_const, lambda x: x <= c),
                            ("lt", a.lt_const, lambda x: x < c), ("ge", a.ge_const, lambda x: x >= c),
                            ("gt", a.gt_const, lambda x: x > c)):
        if name == "eq" and c < 0:
            with pytest.raises(ValueError):
                pred(c)
            continue
        assert _models(layout, pred(c)) == _where(lambda x, y, x1, y1: ref(x)), name
    assert _models(layout, a.in_range(2, c)) == _where(lambda x, *_: 2 <= x <= c)


@pytest.mark.parametrize("k", range(-8, 9))
def test_successor_without_wrap_around(layout, k):
    u = layout.nxt("a").eq_plus(layout.cur("a"), k) & layout.nxt("b").eq(layout.cur("b"))
    assert _models(layout, u) == _where(lambda a, b, a1, b1: a1 == a + k and b1 == b)


@pytest.mark.parametrize("modulus", [1, 3, 4, 5, 8])
@pytest.mark.parametrize("k", [-5, -1, 0, 1, 2, 7])
def test_modular_successor_wraps(layout, modulus, k):
    """h' = h − 1 mod 4 must wrap 0 → 3 (docs/engines.md), for every modulus that fits the width."""
    u = layout.nxt("a").eq_plus(layout.cur("a"), k, modulus=modulus)
    want = _where(lambda a, b, a1, b1: a < modulus and a1 == (a + k) % modulus)
    assert {t[0::2] for t in _models(layout, u)} == {t[0::2] for t in want}


def test_vector_equality_and_sets_from_sorted_lists(layout):
    assert _models(layout, layout.cur("a").eq(layout.nxt("b"))) == _where(lambda a, b, a1, b1: a == b1)
    chosen = [0, 2, 3, 4, 5, 7]
    u = layout.set_from_indices("a", chosen)
    assert _models(layout, u) == _where(lambda a, *_: a in chosen)
    assert _models(layout, layout.set_from_indices("a", [])) == set()
    pairs = [(0, 1), (1, 1), (3, 0), (7, 7), (5, 2)]
    r = layout.relation_from_pairs("b", pairs)
    assert _models(layout, r) == _where(lambda a, b, a1, b1: (b, b1) in pairs)


def test_from_sorted_keys_is_the_set_of_keys(layout):
    bits = layout.field_bits("a")
    for keys in ([], [0], [7], [0, 1, 2, 3], [1, 6], list(range(8))):
        u = from_sorted_keys(layout.bdd, bits, keys)
        assert _models(layout, u) == _where(lambda a, *_: a in keys)


def test_cube_and_decode_round_trip(layout):
    state = (5, 2, 1)
    pick = next(layout.bdd.pick_iter(layout.cube(state), care_vars=set(layout.cur_vars)))
    assert layout.decode(pick) == state
    assert layout.system_values(state) == {"a": 5, "b": 2} and layout.buchi_value(state) == 1


def test_bad_field_names_are_rejected():
    mgr = Manager("cudd")
    with pytest.raises(ValueError, match="identifier"):
        Layout(mgr.bdd, (Field("_x", 2),), 1)
    with pytest.raises(ValueError, match="share"):
        Layout(mgr.bdd, (Field("x", 2), Field("x", 1)), 1)
    with pytest.raises(ValueError, match="width"):
        Layout(mgr.bdd, (Field("x", 0),), 1)


def test_an_encoding_may_choose_its_bit_order():
    mgr = Manager("cudd")
    lay = Layout(mgr.bdd, (Field("x", 2), Field("h", 1)), 2, bit_order=[("h", 0), ("x", 0), ("x", 1)])
    assert lay.order[:9] == ("h0", "h0'", "h0^", "x0", "x0'", "x0^", "x1", "x1'", "x1^")
    assert [mgr.bdd.level_of_var(v) for v in lay.order] == list(range(len(lay.order)))
    with pytest.raises(ValueError, match="exactly once"):
        Layout(Manager("cudd").bdd, (Field("x", 2),), 1, bit_order=[("x", 0)])


def test_source_bits_may_go_below_everything():
    mgr = Manager("cudd")
    lay = Layout(mgr.bdd, (Field("x", 2),), 2, sources="bottom")
    assert lay.order == ("x1", "x1'", "x0", "x0'", "_buchi0", "_buchi0'", "_flag", "x1^", "x0^", "_buchi0^")
    assert lay.sources == "bottom" and Layout(Manager("cudd").bdd, (Field("x", 2),), 2).sources == "interleaved"
    with pytest.raises(ValueError, match="interleaved"):
        Layout(Manager("cudd").bdd, (Field("x", 2),), 1, sources="top")


def test_counter_bits_go_on_top_most_significant_first_and_sets_survive(layout):
    bdd = layout.bdd
    state = layout.cur("a").eq_const(5) & layout.cur("b").eq_const(2)
    before = sorted(bdd.vars, key=bdd.level_of_var)
    k, _ = layout.counter(2)
    pinned = state & k.eq_const(3)
    k, _ = layout.counter(4)  # widened later: the new, more significant bits go above the old ones
    order = sorted(bdd.vars, key=bdd.level_of_var)
    assert order[:8] == ["_k3", "_k3'", "_k2", "_k2'", "_k1", "_k1'", "_k0", "_k0'"]
    assert order[8:] == before and k.bits == ("_k3", "_k2", "_k1", "_k0")
    # sets built before a widening keep their meaning: the new bits are free in them
    assert _models(layout, state) == {(5, 2, a1, b1) for a1 in range(8) for b1 in range(8)}
    values = {sum(int(m[b]) << (3 - i) for i, b in enumerate(k.bits))
              for m in bdd.pick_iter(pinned, care_vars=set(k.bits))}
    assert values == {3, 7, 11, 15}
