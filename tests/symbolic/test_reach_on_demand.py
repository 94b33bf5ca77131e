"""The symbolic engine's fixpoints run on the valid states and ask for reachability only as needed.

The fair states, the pair table and the probes cover states no run reaches; what keeps the
answer right is each probe's question "do the initial states reach W(τ)". These systems put a
better (or the only) accepting cycle where no run goes, or the only one behind a long prefix.
"""

from __future__ import annotations

import pytest

from symplan.errors import Infeasible
from symplan.explicit import solve as explicit_solve
from symplan.ltl.syntax import Prop
from symplan.symbolic import solve
from symplan.systems.builder import SystemBuilder
from symplan.systems.ts import WeightedTS
from tests.explicit.test_hand_checked import gf_all
from tests.oracle import check_lasso

UPLOAD = Prop("upload")
MODES = ("suffix", "run", "lex")
METHODS = ("pairs", "seg", "counter")


def system(states: dict[str, tuple[str, ...]], edges: list[tuple[str, str, int]], initial: str) -> WeightedTS:
    b = SystemBuilder()
    for name, props in states.items():
        b.add_state(name, props)
    for u, v, w in edges:
        b.add_edge(u, v, w)
    b.set_initial(initial)
    return b.build()


def chain(n: int, weight: int = 1) -> tuple[dict[str, tuple[str, ...]], list[tuple[str, str, int]]]:
    """States c0 … c{n-1} without propositions, c_i → c_{i+1}, and c{n-1} looping (no dead end)."""
    states = {f"c{i}": () for i in range(n)}
    return states, [(f"c{i}", f"c{i + 1}", weight) for i in range(n - 1)] + [(f"c{n - 1}", f"c{n - 1}", weight)]


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("mode", MODES)
def test_a_better_cycle_no_run_reaches_is_not_the_answer(mode, method):
    # a (upload) loops at 5; b (upload) loops at 1 and leads to a, but nothing leads to b
    ts = system({"a": ("upload",), "b": ("upload",)}, [("a", "a", 5), ("b", "b", 1), ("b", "a", 1)], "a")
    lasso = solve(ts, gf_all("upload"), UPLOAD, mode, method=method)
    assert (lasso.cost, lasso.cost_run) == (5, 5)
    assert set(lasso.prefix + lasso.suffix) == {0}  # a only (it may repeat: the product run projects to it)
    check_lasso(ts, gf_all("upload"), UPLOAD, lasso)


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("mode", MODES)
def test_the_only_accepting_cycle_unreachable_is_infeasible(mode, method):
    # the start walks a chain into a loop without upload; the only upload cycle lies where it never goes
    states, edges = chain(12)
    states |= {"u": ("upload",), "v": ()}
    edges += [("u", "v", 1), ("v", "u", 1), ("u", "c0", 1)]
    ts = system(states, edges, "c0")
    with pytest.raises(Infeasible):
        solve(ts, gf_all("upload"), UPLOAD, mode, method=method)
    with pytest.raises(Infeasible):
        explicit_solve(ts, gf_all("upload"), UPLOAD, mode)


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("mode", MODES)
def test_a_cycle_reached_only_through_a_long_prefix(mode, method):
    # near the start an upload cycle of cost 10; 60 steps down a chain a cycle of cost 2 (the
    # optimum, the prefix being free) — and, unreachable, a cycle of cost 1
    states, edges = chain(60)
    states |= {"n": ("upload",), "f": ("upload",), "g": (), "x": ("upload",)}
    edges += [("c0", "n", 1), ("n", "c0", 9), ("c59", "f", 1), ("f", "g", 1), ("g", "f", 1),
              ("x", "x", 1), ("x", "c30", 1)]
    ts = system(states, edges, "c0")
    automaton = gf_all("upload")
    lasso = solve(ts, automaton, UPLOAD, mode, method=method)
    ref = explicit_solve(ts, automaton, UPLOAD, mode)
    assert (lasso.cost, lasso.cost_run) == (ref.cost, ref.cost_run) == (2, 2)
    assert {ts.names[q] for q in lasso.suffix} == {"f", "g"}
    assert len(lasso.prefix) >= 60
    check_lasso(ts, automaton, UPLOAD, lasso)


@pytest.mark.parametrize("mode", MODES)
def test_the_reachable_set_is_explored_only_as_far_as_the_answer(mode):
    # the optimal cycle is one step from the start; a chain of 200 states lies beyond it
    states, edges = chain(200)
    states |= {"u": ("upload",)}
    edges += [("u", "u", 1), ("u", "c0", 1)]
    ts = system(states, edges, "u")
    automaton = gf_all("upload")
    lazy = solve(ts, automaton, UPLOAD, mode)
    full = solve(ts, automaton, UPLOAD, mode, count_reachable=True)
    assert (lazy.cost, lazy.cost_run, lazy.prefix, lazy.suffix) == (full.cost, full.cost_run, full.prefix, full.suffix)
    assert lazy.reachable_states is None
    assert full.reachable_states == explicit_solve(ts, automaton, UPLOAD, mode).reachable_states
    # the whole reachable set walks the chain (≥ 200 images); the plan itself needs a few
    assert full.stats["image_ops"] - lazy.stats["image_ops"] >= 200
