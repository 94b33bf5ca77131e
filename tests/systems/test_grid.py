"""Road grids: the explicit form against the model's rules, a hand-checked 2×2 grid, bad input."""

from __future__ import annotations

from collections import deque
from fractions import Fraction

import pytest

from symplan.errors import ModelError
from symplan.systems.grid import (
    DIRECTIONS, FORBIDDEN_FROM, FORBIDDEN_TO, GATHER, UPLOAD, explicit_system, grid_spec, grid_system,
)

E, N, W, S = range(4)


def reachable(ts) -> set[int]:
    seen, todo = {ts.initial}, deque([ts.initial])
    while todo:
        for dst, _ in ts.successors[todo.popleft()]:
            if dst not in seen:
                seen.add(dst)
                todo.append(dst)
    return seen


def test_two_by_two_grid_has_exactly_the_hand_drawn_edges():
    spec = grid_spec(2, seed=3)
    ts = explicit_system(spec)
    # (x, y, h) -> targets, worked out by hand: straight, left or right, never back, never off the grid.
    hand = {
        (0, 0, E): {(1, 0, E), (0, 1, N)}, (0, 0, N): {(0, 1, N), (1, 0, E)},
        (0, 0, W): {(0, 1, N)}, (0, 0, S): {(1, 0, E)},
        (1, 0, E): {(1, 1, N)}, (1, 0, N): {(1, 1, N), (0, 0, W)},
        (1, 0, W): {(0, 0, W), (1, 1, N)}, (1, 0, S): {(0, 0, W)},
        (0, 1, E): {(1, 1, E), (0, 0, S)}, (0, 1, N): {(1, 1, E)},
        (0, 1, W): {(0, 0, S)}, (0, 1, S): {(0, 0, S), (1, 1, E)},
        (1, 1, E): {(1, 0, S)}, (1, 1, N): {(0, 1, W)},
        (1, 1, W): {(0, 1, W), (1, 0, S)}, (1, 1, S): {(1, 0, S), (0, 1, W)},
    }
    got = {}
    for src, dst, w in ts.edges:
        (x, y, h), (x2, y2, d) = spec.coords(src), spec.coords(dst)
        got.setdefault((x, y, h), set()).add((x2, y2, d))
        # Horizontal roads take their row's length, vertical ones their column's.
        assert w == (spec.row_lengths[y] if d in (E, W) else spec.col_lengths[x])
    assert got == hand
    assert ts.num_states == 16 and ts.initial == spec.index(0, 0, W)
    assert ts.names[spec.index(1, 0, N)] == "i1_0N"


@pytest.mark.parametrize("n,m,seed", [(3, 2, 0), (5, 4, 1), (8, 8, 7)])
def test_every_edge_follows_a_road_without_u_turn(n, m, seed):
    spec = grid_spec(n, m, seed=seed)
    ts = explicit_system(spec)
    assert ts.num_states == 4 * n * m
    for src, dst, w in ts.edges:
        (x, y, h), (x2, y2, d) = spec.coords(src), spec.coords(dst)
        assert (x2 - x, y2 - y) == DIRECTIONS[d], "arrive heading the way the road goes"
        assert d != (h + 2) % 4, f"U-turn {ts.names[src]} -> {ts.names[dst]}"
        assert spec.lengths[0] <= w <= spec.lengths[1] and w.denominator == 1
    # Only the arrivals from outside the grid (2 per boundary intersection side) are unreachable.
    assert len(reachable(ts)) == 4 * n * m - 2 * (n + m)


def test_lots_repeat_with_the_period_at_the_stated_density():
    spec = grid_spec(16, seed=5, density="0.25")
    ts = explicit_system(spec)
    lots = [i for i, lab in enumerate(ts.labels) if lab & {GATHER, UPLOAD}]
    assert Fraction(len(lots), ts.num_states) == Fraction(1, 4)
    uploads = sum(UPLOAD in ts.labels[i] for i in lots)
    assert uploads == len(lots) // 2
    for i in lots:
        x, y, h = spec.coords(i)
        twin = spec.index((x + spec.period) % spec.n, y, h)
        assert ts.labels[twin] & {GATHER, UPLOAD} == ts.labels[i] & {GATHER, UPLOAD}


def test_forbidden_road_marks_two_neighbouring_intersections():
    spec = grid_spec(6, 4)
    ts = explicit_system(spec)
    fa = {spec.coords(i)[:2] for i, lab in enumerate(ts.labels) if FORBIDDEN_FROM in lab}
    fb = {spec.coords(i)[:2] for i, lab in enumerate(ts.labels) if FORBIDDEN_TO in lab}
    assert fa == {(2, 2)} and fb == {(3, 2)}
    assert sum(FORBIDDEN_FROM in lab for lab in ts.labels) == 4


def test_the_seed_decides_lengths_and_lots_and_nothing_else_does():
    assert grid_system(6, seed=4) == grid_system(6, seed=4)
    assert grid_spec(6, seed=4).pattern != grid_spec(6, seed=5).pattern
    # A larger grid keeps the smaller one's row and column lengths (prefix-stable draws).
    small, big = grid_spec(6, seed=2), grid_spec(12, seed=2)
    assert big.row_lengths[:6] == small.row_lengths and big.col_lengths[:6] == small.col_lengths


def test_road_lengths_repeat_with_their_period_unless_drawn_one_by_one():
    periodic = grid_spec(40, 24, seed=3, length_period=8)
    assert all(periodic.row_lengths[y] == periodic.row_lengths[y % 8] for y in range(24))
    assert all(periodic.col_lengths[x] == periodic.col_lengths[x % 8] for x in range(40))
    free = grid_spec(40, 24, seed=3, length_period=None)
    assert free.row_lengths[:8] == periodic.row_lengths[:8]
    assert free.col_lengths[8:] != periodic.col_lengths[8:]  # 32 more independent draws
    assert set(free.col_lengths) == {1, 2, 3, 4}


def test_low_density_enlarges_the_period_so_both_kinds_of_lot_exist():
    spec = grid_spec(16, density=0.01)
    assert spec.period == 8
    assert {p for *_, p in spec.pattern} == {GATHER, UPLOAD}


@pytest.mark.parametrize("kwargs,message", [
    (dict(n=1), "impossible"), (dict(n=0), "impossible"), (dict(n=-3), "impossible"),
    (dict(n=4, m=1), "impossible"), (dict(n=2.5), "not an integer"), (dict(n="8"), "not an integer"),
    (dict(n=True), "not an integer"),
    (dict(n=4, density=0), "outside"), (dict(n=4, density=1.5), "outside"), (dict(n=4, density="x"), "not a number"),
    (dict(n=4, lengths=(0, 3)), "positive"), (dict(n=4, lengths=(3, 1)), "exceeds"),
    (dict(n=4, period=3), "power of two"), (dict(n=4, length_period=6), "power of two"),
    (dict(n=4, length_period=0), "power of two"),
])
def test_bad_grids_are_rejected_with_the_reason(kwargs, message):
    with pytest.raises(ModelError, match=message):
        grid_spec(**kwargs)


# -- the structured symbolic form is the same system -------------------------------------------
def _decode(layout, encoding, u, copies):
    """Return the states (``copies == ("cur",)``) or edges (``("cur", "nxt")``) of the BDD ``u``."""
    names = [b for c in copies for f in layout.system_fields for b in layout.field_bits(f.name, c)]
    out = set()
    for a in layout.bdd.pick_iter(u, care_vars=names):
        idx = tuple(encoding.state_index(layout.system_values(layout.decode(a, c))) for c in copies)
        out.add(idx if len(idx) > 1 else idx[0])
    return out


@pytest.mark.parametrize("order", ["interleaved", "heading on top", "blocked"])
@pytest.mark.parametrize("n,m,seed,density,length_period", [
    (2, 2, 0, "0.25", 8), (3, 2, 1, "0.25", 2), (5, 3, 2, "0.5", None), (4, 7, 3, "0.1", 1),
    (8, 8, 4, "0.25", None), (9, 6, 5, "1", 4), (11, 13, 6, "0.3", None)])
def test_structured_encoding_has_the_explicit_states_edges_weights_and_labels(n, m, seed, density, length_period,
                                                                             order, monkeypatch):
    import dd.cudd

    import symplan.symbolic.grid_encoding as ge
    from symplan.symbolic.layout import Layout

    if order == "blocked":  # x's bits above y's wherever the lengths do not repeat, at any size
        monkeypatch.setattr(ge, "BLOCKED_FROM", 1)
    spec = grid_spec(n, m, seed=seed, density=density, length_period=length_period)
    ts = explicit_system(spec)
    enc = ge.grid_encoding(spec, heading_on_top=order == "heading on top")
    layout = Layout(dd.cudd.BDD(), enc.fields, 0, bit_order=enc.bit_order)
    if order == "heading on top":
        assert layout.order[:4] == ("h1", "h1'", "h1^", "h0")
    assert enc.blocked == (order == "blocked" and not spec.lengths_repeat)
    if enc.blocked:  # every x bit (and its copies) above every y bit, the heading last
        names = [v for v in layout.order if v[0] in "xyh"]
        assert names == sorted(names, key=lambda v: "xyh".index(v[0]))
    valid = enc.valid(layout)
    valid_nxt = layout.bdd.let(layout.cur_to_nxt, valid)
    assert _decode(layout, enc, valid, ("cur",)) == set(range(ts.num_states))
    assert _decode(layout, enc, enc.initial(layout), ("cur",)) == {ts.initial}
    edges = 0
    for w, r in enc.relation(layout).items():
        got = _decode(layout, enc, r & valid & valid_nxt, ("cur", "nxt"))
        assert got == {(s, t) for s, t, v in ts.edges if v == w}, f"weight {w}, seed {seed}"
        edges += len(got)
    assert edges == ts.num_edges
    for prop in enc.propositions:
        want = {i for i, lab in enumerate(ts.labels) if prop in lab}
        assert _decode(layout, enc, enc.label(layout, prop), ("cur",)) == want, prop
    assert [enc.state_name(i) for i in range(ts.num_states)] == list(ts.names)


def test_grid_view_answers_like_the_explicit_system():
    from symplan.systems.grid import GridView

    spec = grid_spec(5, 4, seed=9)
    ts, view = explicit_system(spec), GridView(spec)
    assert (view.num_states, view.initial) == (ts.num_states, ts.initial)
    assert list(view.names) == list(ts.names) and list(view.labels) == list(ts.labels)
    assert all(view.index(name) == i for i, name in enumerate(ts.names))
    for name in ("i5_0E", "i0_4N", "x0_0E", "i0_0Q", "i1_2", ""):
        with pytest.raises(KeyError):
            view.index(name)
    for a in range(ts.num_states):
        for b in range(ts.num_states):
            assert view.weight(a, b) == ts.weight(a, b)


def test_grid_view_lists_successors_and_propositions_like_the_explicit_system():
    from symplan.systems.grid import GridView

    spec = grid_spec(5, 4, seed=9)
    ts, view = explicit_system(spec), GridView(spec)
    assert list(view.successors) == list(ts.successors)
    assert view.propositions == ts.propositions and view.weight_scale == ts.integer_weights[1]


@pytest.mark.parametrize("corner", range(4))
def test_a_grid_started_at_a_corner_is_the_same_grid_from_there(corner):
    from symplan.systems.grid import GridView

    spec = grid_spec(5, 4, seed=3)
    moved = spec.corner_start(corner)
    x, y, h = moved.initial
    assert x in (0, 4) and y in (0, 3) and (corner == 0) == (moved == spec)
    ts, other = explicit_system(spec), explicit_system(moved)
    assert (other.names, other.labels, other.edges) == (ts.names, ts.labels, ts.edges)
    assert other.initial == moved.index(x, y, h) == GridView(moved).initial
    assert ts.successors[other.initial]  # a start the car can leave
    import dd.cudd

    from symplan.symbolic.grid_encoding import GridEncoding
    from symplan.symbolic.layout import Layout

    enc = GridEncoding(moved)
    layout = Layout(dd.cudd.BDD(), enc.fields, 0)
    assert _decode(layout, enc, enc.initial(layout), ("cur",)) == {other.initial}


@pytest.mark.parametrize("start", [(5, 0, 0), (0, 4, 0), (0, 0, 4), (-1, 0, 0), (True, 0, 0)])
def test_a_start_outside_the_grid_is_refused(start):
    with pytest.raises(ModelError, match="grid start"):
        grid_spec(5, 4).with_start(*start)


@pytest.mark.parametrize("spec", [grid_spec(6, m=5, seed=2, length_period=None), grid_spec(8, seed=4, density="0.5"),
                                  grid_spec(16, seed=1, period=16, density="0.002")])
def test_the_explicit_system_is_the_grid_state_by_state(spec):
    ts = explicit_system(spec)
    want = []
    for i in range(spec.num_states):
        x, y, h = spec.coords(i)
        assert ts.names[i] == spec.name(x, y, h) and ts.labels[i] == spec.labels_of(x, y, h)
        want.extend(sorted((i, spec.index(nx, ny, d), w) for nx, ny, d, w in spec.moves(x, y, h)))
    assert [(s, d, int(w)) for s, d, w in ts.edges] == want
    assert ts.initial == spec.index(*spec.initial)
