"""DOT output (Spot's conventions) and the JSON form of an automaton."""

from __future__ import annotations

import json
import random
import re

import pytest
from buchi_gen import random_buchi, same_guard

from symplan.automata.buchi import Buchi
from symplan.automata.dot import to_dot
from symplan.automata.json_form import from_json_form, to_json_form
from symplan.errors import FormatError
from symplan.ltl.syntax import TRUE, And, Not, Prop

a, b = Prop("a"), Prop("b")
AUT = Buchi(("init", 'say "hi"\\now'), frozenset({0}), frozenset({1}),
            ((0, And((a, Not(b))), 1), (1, TRUE, 1)), frozenset({"a", "b"}))


def test_dot_marks_accepting_states_with_two_peripheries_and_only_those():
    text = to_dot(AUT)
    assert re.search(r"^  1 \[label=.*, peripheries=2\];$", text, re.M)
    assert re.search(r"^  0 \[label=\"init\"\];$", text, re.M)
    assert text.count("peripheries=2") == 1


def test_dot_draws_each_initial_state_an_arrow_from_an_invisible_node():
    two = Buchi(("p", "q"), frozenset({0, 1}), frozenset(), ())
    text = to_dot(two)
    for s in (0, 1):
        assert f'  I{s} [label="", style=invis, width=0];' in text
        assert f"  I{s} -> {s};" in text


def test_dot_labels_edges_with_spot_guards_and_escapes_names():
    text = to_dot(AUT, name='my "aut"')
    assert text.startswith('digraph "my \\"aut\\"" {')
    assert '  0 -> 1 [label="a & !b"];' in text
    assert '  1 -> 1 [label="true"];' in text
    assert '[label="say \\"hi\\"\\\\now", peripheries=2]' in text
    assert text.rstrip().endswith("}")


def test_json_form_lists_states_edges_and_sorted_ap():
    doc = to_json_form(AUT)
    assert doc["ap"] == ["a", "b"]
    assert doc["states"][0] == {"name": "init", "initial": True, "accepting": False}
    assert doc["states"][1]["accepting"] is True
    assert doc["edges"] == [{"from": 0, "to": 1, "guard": "a & !b"}, {"from": 1, "to": 1, "guard": "true"}]
    json.dumps(doc)  # plain JSON types only


@pytest.mark.parametrize("seed", range(40))
def test_json_form_round_trips(seed):
    aut = random_buchi(random.Random(seed), initial=None)
    back = from_json_form(json.loads(json.dumps(to_json_form(aut))))
    assert (back.names, back.initial, back.accepting, back.ap) == (aut.names, aut.initial, aut.accepting, aut.ap)
    for (s, g, d), (s2, g2, d2) in zip(aut.edges, back.edges, strict=True):
        assert (s, d) == (s2, d2) and same_guard(g, g2, aut.ap), f"seed {seed}"


@pytest.mark.parametrize("doc, message", [
    ([], "an automaton is a JSON object"),
    ({"states": [{"name": 1}]}, "states[0]: a state needs a string 'name'"),
    ({"states": [{"name": "x"}], "edges": [{"from": 0, "to": 3, "guard": "a"}]}, "edges[0]: state index 3"),
    ({"states": [{"name": "x"}], "edges": [{"from": 0, "to": 0, "guard": "a &"}]}, "edges[0]: guard 'a &'"),
    ({"states": [{"name": "x"}], "edges": [{"from": 0, "to": 0, "guard": "F a"}]}, "is not propositional"),
    ({"states": [{"name": "x"}, {"name": "x"}]}, "two states share a name"),
])
def test_json_form_rejects_bad_documents(doc, message):
    with pytest.raises(FormatError, match=re.escape(message)):
        from_json_form(doc)
