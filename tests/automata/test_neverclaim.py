"""SPIN never claims: the forms ltl2ba, spin -f and Spot emit, the writer, round trips, bad input."""

from __future__ import annotations

import random
import re
from pathlib import Path

import pytest
from buchi_gen import letters, mutations, random_buchi, random_lassos, same_guard, same_language_on

from symplan.automata.buchi import Buchi
from symplan.automata.neverclaim import load_never_claim, read_never_claim, to_never_claim
from symplan.errors import FormatError
from symplan.ltl.syntax import FALSE, TRUE, And, Equiv, Not, Prop, Xor

SAMPLES = Path(__file__).parent / "samples"
a, b = Prop("a"), Prop("b")
A, B, AB, NONE = frozenset({"a"}), frozenset({"b"}), frozenset({"a", "b"}), frozenset()


def edges_of(aut: Buchi) -> list[tuple[str, str, str]]:
    return [(aut.names[s], str(g), aut.names[d]) for s, g, d in aut.edges]


# ------------------------------------------------------------------------- reading samples
def test_ltl2ba_if_fi_claim():
    aut = load_never_claim(SAMPLES / "ltl2ba_FGa.never")
    assert aut.names == ("T0_init", "accept_S2")
    assert aut.initial == {0} and aut.accepting == {1}
    assert edges_of(aut) == [("T0_init", "true", "T0_init"), ("T0_init", "a", "accept_S2"),
                             ("accept_S2", "a", "accept_S2")]
    assert aut.accepts_lasso([NONE, B], [A]) and not aut.accepts_lasso([], [A, NONE])


@pytest.mark.parametrize("name", ["ltl2ba_aUb_accept_all.never", "spot_aUb_comments.never"])
def test_accept_all_skip_is_an_accepting_state_with_a_true_self_loop(name):
    aut = load_never_claim(SAMPLES / name)
    assert aut.names == ("T0_init", "accept_all") and aut.accepting == {1}
    assert ("accept_all", "true", "accept_all") in edges_of(aut)
    assert aut.accepts_lasso([A, A, B], [NONE]) and not aut.accepts_lasso([A], [A])
    assert not aut.accepts_lasso([NONE, B], [NONE])


def test_false_claim_has_one_state_and_no_move():
    aut = load_never_claim(SAMPLES / "ltl2ba_false.never")
    assert aut.names == ("T0_init",) and aut.edges == () and aut.accepting == set()


def test_true_claim_accepts_everything():
    aut = load_never_claim(SAMPLES / "ltl2ba_true.never")
    assert aut.names == ("accept_init",) and aut.accepting == {0}
    assert all(aut.accepts_lasso([], [x]) for x in letters(["a", "b"]))


def test_spin_do_od_with_atomic_assert_matches_when_the_assertion_fails():
    aut = load_never_claim(SAMPLES / "spin_Fa_do_atomic.never")
    # Reading `a` violates assert(!a): the claim matches, i.e. goes to accept_all.
    assert aut.names == ("T0_init", "accept_all") and aut.accepting == {1}
    assert aut.successors(0, A) == {0, 1} and aut.successors(0, NONE) == {0}
    assert aut.accepts_lasso([NONE, NONE, A], [NONE]) and not aut.accepts_lasso([], [NONE])


def test_spin_do_od_gotos():
    aut = load_never_claim(SAMPLES / "spin_GFa_do.never")
    assert aut.names == ("T0_init", "accept_S9") and aut.accepting == {1}
    assert aut.accepts_lasso([], [A, NONE]) and not aut.accepts_lasso([A], [NONE])


def test_two_labels_on_one_statement_make_one_state_accepting_if_either_label_says_so():
    aut = load_never_claim(SAMPLES / "spin_Ga_two_labels.never")
    assert aut.names == ("accept_init",) and aut.accepting == {0}
    assert edges_of(aut) == [("accept_init", "a", "accept_init")]
    aut = load_never_claim(SAMPLES / "two_labels_GFa.never")
    assert aut.names == ("T0_init", "T0_S2") and aut.accepting == {0}
    assert ("T0_S2", "a", "T0_init") in edges_of(aut)   # `goto accept_S1` is the start state
    assert aut.accepts_lasso([], [A, NONE]) and not aut.accepts_lasso([A], [NONE])


def test_ltl2ba_generalized_pattern():
    aut = load_never_claim(SAMPLES / "ltl2ba_GFa_and_GFb.never")
    assert aut.names == ("T0_init", "T1_S2", "accept_S1")
    assert aut.accepts_lasso([], [A, B]) and aut.accepts_lasso([], [AB])
    assert not aut.accepts_lasso([AB], [A]) and not aut.accepts_lasso([], [B, NONE])


def test_else_break_and_fall_through_follow_promela_control_flow():
    aut = load_never_claim(SAMPLES / "else_break_fallthrough.never")
    assert aut.names == ("T0_init", "accept_S1", "reject") and aut.accepting == {1}
    c = frozenset({"c"})
    assert aut.successors(0, B) == {1}           # b -> break: to the statement after od
    assert aut.successors(0, A) == {0}           # a && !b: the do loops
    assert aut.successors(0, NONE) == {2}        # else
    assert aut.accepts_lasso([A, A, B], [c]) and not aut.accepts_lasso([B, c], [NONE])
    assert aut.out_edges[2] == ()


# ------------------------------------------------------------------------------------ writer
def test_writer_uses_ltl2ba_names_skip_and_spin_connectives():
    aut = Buchi(("q0", "q1", "q2"), frozenset({0}), frozenset({1, 2}),
                ((0, And((a, Not(b))), 1), (0, TRUE, 0), (1, Xor(a, b), 2), (2, TRUE, 2), (1, FALSE, 0)))
    text = to_never_claim(aut, comment="demo */ end")
    assert text.startswith("never { /* demo * / end */\nT0_init:\n\tif\n")
    assert "\t:: (a && !b) -> goto accept_S1\n" in text
    assert "\t:: (1) -> goto T0_init\n" in text
    assert text.endswith("accept_all:\n\tskip\n}\n")
    assert "(0)" not in text and "^" not in text and "->" not in text.replace("-> goto", "")
    back = read_never_claim(text)
    assert same_guard(back.edges[2][1], Xor(a, b), {"a", "b"})


def test_writer_gives_a_claim_one_start_when_there_are_several_initial_states():
    aut = Buchi(("x", "y"), frozenset({0, 1}), frozenset({1}), ((0, a, 1), (1, b, 1)))
    text = to_never_claim(aut)
    assert text.splitlines()[1:3] == ["T0_init:", "\tif"]
    back = read_never_claim(text)
    assert back.names == ("T0_init", "T0_S0", "accept_S1")
    assert back.successors(0, AB) == {2}


def test_writer_with_no_initial_state_writes_an_empty_claim():
    aut = Buchi(("x",), frozenset(), frozenset({0}), ((0, TRUE, 0),))
    back = read_never_claim(to_never_claim(aut))
    assert not back.accepts_lasso([], [NONE])


def test_writer_refuses_propositions_spin_cannot_name():
    aut = Buchi(("x",), frozenset({0}), frozenset(), ((0, Prop("door open"), 0),))
    with pytest.raises(FormatError, match="proposition 'door open' cannot be written in a never claim"):
        to_never_claim(aut)


def test_accept_all_needs_a_valid_self_loop_and_is_never_the_start():
    loop_ab = Buchi(("i", "s"), frozenset({0}), frozenset({1}),
                    ((0, a, 1), (1, a, 1), (1, Not(a), 1)))
    assert "accept_all:\n\tskip" in to_never_claim(loop_ab)
    only_a = Buchi(("i", "s"), frozenset({0}), frozenset({1}), ((0, a, 1), (1, a, 1)))
    assert "skip" not in to_never_claim(only_a)
    start = Buchi(("i",), frozenset({0}), frozenset({0}), ((0, TRUE, 0),))
    assert to_never_claim(start) == "never {\naccept_init:\n\tif\n\t:: (1) -> goto accept_init\n\tfi;\n}\n"


# ------------------------------------------------------------------------------- round trips
def _writer_index(aut: Buchi, name: str) -> int:
    """Map a name the writer gave back to the state it stands for (T0_init, accept_all, *_S<i>)."""
    if name in ("T0_init", "accept_init"):
        return next(iter(aut.initial))
    m = re.fullmatch(r"(?:accept|T0)_S(\d+)", name)
    if m:
        return int(m.group(1))
    assert name == "accept_all"
    return next(s for s in range(aut.num_states) if s not in aut.initial and s in aut.accepting
                and all(d == s for _g, d in aut.out_edges[s]) and aut.out_edges[s])


@pytest.mark.parametrize("seed", range(150))
def test_round_trip_keeps_states_accepting_and_the_moves_on_every_letter(seed):
    rng = random.Random(seed)
    aut = random_buchi(rng, initial=1)
    back = read_never_claim(to_never_claim(aut))
    assert back.num_states == aut.num_states, f"seed {seed}"
    index = [_writer_index(aut, n) for n in back.names]
    assert sorted(index) == list(range(aut.num_states)), f"seed {seed}"
    assert {index[s] for s in back.initial} == aut.initial, f"seed {seed}"
    assert {index[s] for s in back.accepting} == aut.accepting, f"seed {seed}"
    for s in range(back.num_states):
        for x in letters(aut.ap):
            assert {index[d] for d in back.successors(s, x)} == aut.successors(index[s], x), \
                f"seed {seed}: state {back.names[s]} on {sorted(x)}"
    # Guards come back equivalent, edge by edge; the only edges that may vanish are those
    # no letter can take (the writer drops `false`, the reader folds e.g. `a && !a`).
    sink = next((s for s, n in enumerate(back.names) if n == "accept_all"), None)
    for s in range(back.num_states):
        if s == sink:
            continue
        mine = [(g, index[d]) for g, d in back.out_edges[s]]
        for g, d in aut.out_edges[index[s]]:
            if mine and mine[0][1] == d and same_guard(mine[0][0], g, aut.ap):
                mine.pop(0)
            else:
                assert same_guard(g, FALSE, aut.ap), f"seed {seed}: edge {g} -> {d} lost"
        assert mine == [], f"seed {seed}: extra edges {mine}"


@pytest.mark.parametrize("seed", range(60))
def test_round_trip_keeps_the_language_with_any_number_of_initial_states(seed):
    rng = random.Random(1000 + seed)
    aut = random_buchi(rng, initial=None)
    back = read_never_claim(to_never_claim(aut))
    assert same_language_on(aut, back, random_lassos(rng, sorted(aut.ap), 25)) == [], f"seed {seed}"


@pytest.mark.parametrize("name", sorted(p.name for p in SAMPLES.glob("*.never")))
def test_every_sample_survives_write_then_read(name):
    aut = load_never_claim(SAMPLES / name)
    back = read_never_claim(to_never_claim(aut))
    assert back.num_states == aut.num_states
    assert same_language_on(aut, back, random_lassos(random.Random(name), sorted(aut.ap | {"a"}), 60)) == []


def test_guards_of_equivalence_survive():
    aut = Buchi(("q",), frozenset({0}), frozenset({0}), ((0, Equiv(a, b), 0),))
    g = read_never_claim(to_never_claim(aut)).edges[0][1]
    assert same_guard(g, Equiv(a, b), {"a", "b"})


# ---------------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("text, message, line", [
    ("", "expected 'never {' (a never claim), found the end of the input", 1),
    ("never {\n}", "expected a statement, found '}'", 2),
    ("never {\nT0_init:\n\tif\n\t:: (a) -> goto nowhere\n\tfi;\n}", "'goto nowhere': no such label", 4),
    ("never {\nL:\n\tskip;\nL:\n\tskip\n}", "label 'L' is defined twice", 4),
    ("never {\nT0_init:\n\tif\n\t:: (a) -> goto T0_init\n}", "expected '::' or 'fi', found '}'", 5),
    ("never {\nT0_init:\n\tif\n\tfi;\n}", "'if' needs at least one ':: option'", 3),
    ("never {\n\tassert(!a)\n}", "'assert' outside 'atomic { … }' is not supported", 2),
    ("never {\nL:\tgoto M;\nM:\tgoto L\n}", "'goto'/'break' loop that reads no letter", 2),
    ("never {\n\t(a & b)\n}", "unexpected character '&'", 2),
    ("never {\n\t(a &&)\n}", "expected a proposition, 0, 1, true, false, '!' or '(', found ')'", 2),
    ("never {\n\t(a\n}", "expected ')', found '}'", 3),
    ("never {\n\tskip\n}\nnever {\n", "text after the never claim's closing '}'", 4),
    ("never {\n\tbreak\n}", "'break' outside 'do … od'", 2),
    ("never {\n\tdo\n\t:: else\n\t:: else\n\tod\n}", "two ':: else' options", 2),
    ("never {\n\tatomic { if :: (a) fi }\n}", "'if' is not supported inside 'atomic { … }'", 2),
    ("never {\n/* open\n", "unterminated comment", 2),
    ("never {\n\tx = 1\n}", "unexpected character '='", 2),
])
def test_malformed_never_claims_name_the_problem_and_the_line(text, message, line):
    with pytest.raises(FormatError) as err:
        read_never_claim(text, where="claim.pml")
    assert err.value.where == f"claim.pml:{line}"
    assert message in err.value.message
    assert "\n" not in str(err.value)


def test_missing_file_is_a_format_error_naming_the_path(tmp_path):
    with pytest.raises(FormatError, match="cannot read the file"):
        load_never_claim(tmp_path / "nope.never")


@pytest.mark.parametrize("name", sorted(p.name for p in SAMPLES.glob("*.never")))
def test_damaged_samples_raise_format_errors_and_nothing_else(name):
    text = (SAMPLES / name).read_text()
    for damaged in mutations(random.Random(name), text, 300):
        try:
            read_never_claim(damaged)
        except FormatError as err:
            assert "\n" not in str(err), repr(damaged)


def test_deeply_nested_guards_are_a_format_error():
    with pytest.raises(FormatError, match="nested too deeply"):
        read_never_claim("never {\n\t" + "(" * 5000 + "a" + ")" * 5000 + "\n}")


@pytest.mark.parametrize("formula", ["G F a & F b", "a U (b R c)", "G (a -> X (b | c))", "F G a | G F b"])
def test_translator_automata_survive_the_round_trip(formula):
    from symplan.ltl.translate import translate

    aut = translate(formula)
    back = read_never_claim(to_never_claim(aut, comment=formula))
    # A never claim has one initial state: several initial states cost one extra init state.
    assert back.num_states == aut.num_states + (len(aut.initial) > 1)
    assert same_language_on(aut, back, random_lassos(random.Random(formula), sorted(aut.ap), 150)) == []
