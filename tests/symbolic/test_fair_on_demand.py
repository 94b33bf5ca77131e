"""The pair table's search computes the Emerson–Lei fair states only once its probes keep failing.

Its probes decide fairness themselves (a fixpoint over the segment graph), so the fair states
only prove "no run" early and cut the search. These systems hold the answer against the explicit
engine whether the fair states are computed at the first failing probe, at the default count, or
never (then only the complete table proves "no run").
"""

from __future__ import annotations

import importlib

import pytest

from symplan.errors import Infeasible
from symplan.explicit import solve as explicit_solve
from symplan.ltl.syntax import Prop
from symplan.symbolic import solve
from tests.explicit.test_hand_checked import gf_all
from tests.oracle import check_lasso
from tests.symbolic.test_reach_on_demand import chain, system

solve_module = importlib.import_module("symplan.symbolic.solve")
UPLOAD = Prop("upload")
MODES = ("suffix", "run", "lex")
NEVER = 10**9
AFTER = (1, solve_module.FAIR_AFTER_FAILURES, NEVER)


def looping_lot():
    """An upload lot u with cheap loops that miss the gather lot g, one loop of cost 16 through it,
    and a trap t ⇄ z of upload states that no gather follows (outside the fair states)."""
    states = {"i": (), "u": ("upload",), "a": (), "b": (), "c": (), "g": ("gather",), "d": (),
              "t": ("upload",), "z": ()}
    edges = [("i", "u", 1), ("u", "a", 1), ("a", "u", 1), ("u", "b", 3), ("b", "u", 2),
             ("u", "c", 4), ("c", "g", 4), ("g", "d", 4), ("d", "u", 4),
             ("u", "t", 1), ("t", "z", 1), ("z", "t", 1)]
    return system(states, edges, "i")


@pytest.mark.parametrize("after", AFTER)
@pytest.mark.parametrize("mode", MODES)
def test_the_optimum_does_not_depend_on_when_the_fair_states_are_computed(monkeypatch, mode, after):
    monkeypatch.setattr(solve_module, "FAIR_AFTER_FAILURES", after)
    ts, automaton = looping_lot(), gf_all("gather", "upload")
    lasso = solve(ts, automaton, UPLOAD, mode, method="pairs")
    ref = explicit_solve(ts, automaton, UPLOAD, mode)
    assert (lasso.cost, lasso.cost_run) == (ref.cost, ref.cost_run) == (16, 16)
    check_lasso(ts, automaton, UPLOAD, lasso)
    fair_images = lasso.stats["image_ops_per_phase"]["fair"]
    if after == NEVER:
        assert fair_images == 0  # the probes alone decided
    elif after == 1:
        # the loops of cost 2 and 5 miss g: the first probe fails, and the fair states follow
        assert fair_images > 0
    assert sum(lasso.stats["image_ops_per_phase"].values()) == lasso.stats["image_ops"]


@pytest.mark.parametrize("after", AFTER)
@pytest.mark.parametrize("mode", MODES)
def test_no_run_is_proved_with_or_without_the_fair_states(monkeypatch, mode, after):
    monkeypatch.setattr(solve_module, "FAIR_AFTER_FAILURES", after)
    # gather only on the way in, upload loops after it: every probe fails
    states, edges = chain(6)
    states |= {"g": ("gather",), "u": ("upload",), "v": ()}
    edges += [("c0", "g", 1), ("g", "u", 1), ("u", "v", 1), ("v", "u", 2), ("u", "u", 3)]
    ts = system(states, edges, "c0")
    automaton = gf_all("gather", "upload")
    with pytest.raises(Infeasible):
        solve(ts, automaton, UPLOAD, mode, method="pairs")
    with pytest.raises(Infeasible):
        explicit_solve(ts, automaton, UPLOAD, mode)


def test_a_mission_over_a_missing_proposition_is_no_run():
    # no π-state at all is told before any search; gather with a missing upload by the probes
    ts = looping_lot()
    for automaton, pi in ((gf_all("gather", "nowhere"), UPLOAD), (gf_all("gather", "upload"), Prop("nowhere"))):
        with pytest.raises(Infeasible):
            solve(ts, automaton, pi, method="pairs")
