"""One planner test suite, run against both engines (as dd's tests/common.py runs against its backends).

Every test takes the ``engine`` fixture: a ``solve(system, automaton, pi, cost, **options) -> Lasso``.
The symbolic engine runs with both BDD backends, and with its other decision procedures (``seg``, ``counter``).
"""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import pytest

from symplan.automata.buchi import Buchi
from symplan.engine_choice import solve as auto_solve
from symplan.errors import Infeasible, ModelError
from symplan.explicit import solve as explicit_solve
from symplan.ltl.parse import parse
from symplan.ltl.syntax import TRUE, Prop
from symplan.ltl.translate import translate
from symplan.symbolic import solve as symbolic_solve
from symplan.systems import load_system
from symplan.systems.ts import WeightedTS
from symplan.verify import check, specification

FIG2 = load_system(Path(__file__).resolve().parents[1] / "encodings" / "examples" / "fig2.json")
ENGINES = {
    "explicit": explicit_solve,
    "symbolic-cudd": lambda *a, **k: symbolic_solve(*a, backend="cudd", **k),
    "symbolic-autoref": lambda *a, **k: symbolic_solve(*a, backend="autoref", **k),
    "symbolic-seg": lambda *a, **k: symbolic_solve(*a, method="seg", **k),
    "symbolic-counter": lambda *a, **k: symbolic_solve(*a, method="counter", **k),
    "auto": auto_solve,
}


@pytest.fixture(params=sorted(ENGINES))
def engine(request):
    return ENGINES[request.param]


def mission(formula: str, pi: str) -> tuple[Buchi, Prop]:
    f, p = parse(formula), parse(pi)
    return translate(specification(f, p)), p


def assert_correct(system: WeightedTS, formula: str, pi: str, lasso) -> None:
    reasons = check(system, formula, pi, lasso)
    assert not reasons, reasons


@pytest.mark.parametrize("formula, mode, cost, cost_run", [
    ("GF gather", "suffix", 4, None),
    ("GF gather & GF recharge", "suffix", 7, None),
    ("GF gather & GF recharge", "run", 7, 7),
    ("GF gather & GF recharge", "lex", 7, 7),
    ("GF recharge", "suffix", 7, None),
])
def test_the_papers_fig2_optima(engine, formula, mode, cost, cost_run):
    automaton, pi = mission(formula, "upload")
    lasso = engine(FIG2, automaton, pi, mode)
    assert_correct(FIG2, formula, "upload", lasso)
    assert lasso.cost == cost
    if cost_run is not None:
        assert lasso.cost_run == cost_run
    assert lasso.product_states == FIG2.num_states * automaton.num_states


def test_sizes_agree_between_engines(engine):
    automaton, pi = mission("GF gather & GF recharge", "upload")
    # the explicit engine always builds the reachable product; the symbolic one counts it on request
    options = {} if engine in (explicit_solve, auto_solve) else {"count_reachable": True}
    mine = engine(FIG2, automaton, pi, **options)
    ref = explicit_solve(FIG2, automaton, pi)
    assert (mine.product_states, mine.reachable_states) == (ref.product_states, ref.reachable_states)
    if engine not in (explicit_solve, auto_solve):
        assert engine(FIG2, automaton, pi).reachable_states is None


def test_no_satisfying_run_is_infeasible(engine):
    for formula, pi in (("GF recharge & G !upload", "gather"), ("GF gather", "gather & upload")):
        automaton, p = mission(formula, pi)
        for mode in ("suffix", "run", "lex"):
            with pytest.raises(Infeasible):
                engine(FIG2, automaton, p, mode)


def test_an_automaton_without_initial_state_is_infeasible(engine):
    with pytest.raises(Infeasible):
        engine(FIG2, Buchi(("s",), set(), {0}, [(0, TRUE, 0)]), Prop("upload"))


def test_one_pi_visit_per_cycle_costs_the_whole_cycle(engine):
    ts = WeightedTS(("a", "b", "c"), 0, (frozenset({"p"}), frozenset(), frozenset()),
                    ((0, 1, Fraction(2)), (1, 2, Fraction(3)), (2, 0, Fraction(4))))
    lasso = engine(ts, Buchi(("s",), {0}, {0}, [(0, TRUE, 0)]), Prop("p"))
    assert (lasso.cost, lasso.cost_run) == (9, 9) and lasso.prefix == () and lasso.suffix == (0, 1, 2)


def test_decimal_weights_are_exact(engine):
    ts = WeightedTS(("a", "b"), 0, (frozenset({"p"}), frozenset({"p"})),
                    ((0, 0, Fraction("2.54")), (0, 1, Fraction("0.1")), (1, 0, Fraction("0.2"))))
    automaton, pi = mission("true", "p")
    lasso = engine(ts, automaton, pi)
    assert lasso.cost == Fraction("0.2") and str(lasso.cost) == "1/5"
    assert_correct(ts, "true", "p", lasso)


def test_the_transient_counts_only_for_run_and_lex(engine):
    # a(p) → b → c(p) ⇄ c: the first gap a → c is 10, the cycle's 1.
    ts = WeightedTS(("a", "b", "c"), 0, (frozenset({"p"}), frozenset(), frozenset({"p"})),
                    ((0, 1, Fraction(5)), (1, 2, Fraction(5)), (2, 2, Fraction(1))))
    automaton, pi = mission("true", "p")
    assert engine(ts, automaton, pi, "suffix").cost == 1
    assert engine(ts, automaton, pi, "run").cost_run == 10
    lex = engine(ts, automaton, pi, "lex")
    assert (lex.cost, lex.cost_run) == (1, 10)


def test_the_automaton_reads_the_source_label(engine):
    # X p from a: the letter of a is read first, so the run must be in b at position 1.
    ts = WeightedTS(("a", "b", "c"), 0, (frozenset(), frozenset({"p"}), frozenset({"p"})),
                    ((0, 1, Fraction(1)), (0, 2, Fraction(1)), (1, 1, Fraction(1)), (2, 2, Fraction(1))))
    nxt = Buchi(("s0", "s1", "ok"), {0}, {2}, [(0, TRUE, 1), (1, Prop("p"), 2), (2, TRUE, 2)])
    lasso = engine(ts, nxt, Prop("p"))
    assert lasso.cost == 1 and lasso.buchi_path[0] == 0
    assert len(lasso.buchi_path) == len(lasso.prefix) + len(lasso.suffix)


def test_unknown_cost_mode_is_rejected(engine):
    automaton, pi = mission("GF gather", "upload")
    with pytest.raises(ValueError, match="suffix"):
        engine(FIG2, automaton, pi, "mean")


def test_only_the_explicit_engine_plans_cost_average():
    automaton, pi = mission("GF gather", "upload")
    assert explicit_solve(FIG2, automaton, pi, "average").cost == 4
    with pytest.raises(ModelError, match="the symbolic engine does not plan cost average; use the explicit engine"):
        symbolic_solve(FIG2, automaton, pi, "average")


def test_a_temporal_pi_is_rejected(engine):
    automaton, _ = mission("GF gather", "upload")
    with pytest.raises(ValueError, match="propositional"):
        engine(FIG2, automaton, parse("F upload"))
