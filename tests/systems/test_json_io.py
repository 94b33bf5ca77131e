"""Reading and writing systems as JSON: exact numbers, round trips, and a message for every fault."""

from __future__ import annotations

import json
import re
from fractions import Fraction
from pathlib import Path

import pytest

from symplan.errors import FormatError, ModelError, SymplanError
from symplan.systems import DuplicateEdgeWarning, dumps_system, load_system, read_system, system_to_json

EXAMPLES = Path(__file__).resolve().parents[2] / "encodings" / "examples"


def doc(**over):
    """A small valid document, with some parts replaced."""
    base = {
        "initial": "q0",
        "states": {"q0": {"props": []}, "q1": {"props": ["upload"], "pos": [1.5, 0.0]}},
        "edges": [
            {"from": "q0", "to": "q1", "weight": 1},
            {"from": "q1", "to": "q0", "weight": 2},
        ],
    }
    base.update(over)
    return json.dumps(base)


def test_reads_the_contract_example_exactly():
    text = """{"initial": "q0",
      "states": {"q0": {"props": []}, "q1": {"props": ["upload"], "pos": [1.5, 0.0]},
                 "q2": {"props": ["gather"]}},
      "edges": [{"from": "q0", "to": "q1", "weight": 1}, {"from": "q1", "to": "q2", "weight": 2.54},
                {"from": "q2", "to": "q0", "weight": "1/3"}]}"""
    ts = read_system(text)
    assert ts.names == ("q0", "q1", "q2")
    assert ts.initial == 0
    assert ts.labels == (frozenset(), frozenset({"upload"}), frozenset({"gather"}))
    assert ts.pos == (None, (1.5, 0.0), None)
    assert ts.edges == ((0, 1, Fraction(1)), (1, 2, Fraction(127, 50)), (2, 0, Fraction(1, 3)))
    assert ts.weight(1, 2) == Fraction(254, 100)  # 2.54 stays 127/50, never a binary float


def test_round_trip_is_exact_and_deterministic():
    text = (EXAMPLES / "fig2.json").read_text()
    ts = read_system(text)
    again = read_system(dumps_system(ts))
    assert again == ts
    assert dumps_system(again) == dumps_system(ts)


def test_round_trip_keeps_decimals_and_rationals():
    ts = read_system(doc(edges=[
        {"from": "q0", "to": "q1", "weight": "0.1"},
        {"from": "q1", "to": "q0", "weight": "2/3"},
    ]))
    text = dumps_system(ts)
    assert '"weight": 0.1}' in text and '"weight": "2/3"}' in text
    assert read_system(text) == ts
    assert system_to_json(ts)["edges"][1]["weight"] == Fraction(2, 3)


def test_load_system_names_the_file(tmp_path):
    path = tmp_path / "broken.json"
    path.write_text('{"initial": "q0",\n "states": {,}}')
    with pytest.raises(FormatError) as err:
        load_system(path)
    assert str(err.value).startswith(f"{path}: not JSON")
    assert "line 2, column 13" in str(err.value)


def test_missing_file_is_a_format_error(tmp_path):
    with pytest.raises(FormatError, match="cannot read the file"):
        load_system(tmp_path / "nowhere.json")


@pytest.mark.parametrize(
    "text, error, message",
    [
        ("[1, 2]", FormatError, "top level must be an object"),
        (doc(initial=None), FormatError, "'initial' must be a state name"),
        (json.dumps({"states": {}, "edges": []}), FormatError, "missing 'initial'"),
        (doc(initial="q9"), ModelError, "initial state 'q9' is not a state"),
        (doc(states=[]), FormatError, "'states' must be an object"),
        (doc(edges={}), FormatError, "'edges' must be a list"),
        (doc(states={"q0": {"props": "upload"}, "q1": {}}), FormatError, "state 'q0': props must be a list"),
        (doc(states={"q0": {"props": [1]}, "q1": {}}), FormatError, "state 'q0': props must be a list"),
        (doc(states={"q0": {"pos": [1]}, "q1": {}}), FormatError, "state 'q0': pos must be two numbers"),
        (doc(states={"q0": {"pos": ["a", 2]}, "q1": {}}), FormatError, "state 'q0': pos must be two numbers"),
        (doc(states={"q0": {"prop": ["a"]}, "q1": {}}), FormatError, "state 'q0': unknown key 'prop'"),
        (doc(states={"q0": [], "q1": {}}), FormatError, "state 'q0': expected an object"),
        (doc(extra=1), FormatError, "top level: unknown key 'extra'"),
        (doc(edges=[{"from": "q0", "to": "q1"}]), FormatError, "edges[0]: missing 'weight'"),
        (doc(edges=[{"from": "q0", "to": "q1", "weight": 1, "cost": 2}]), FormatError, "edges[0]: unknown key 'cost'"),
        (doc(edges=[{"from": "q0", "to": 1, "weight": 1}]), FormatError, "edges[0]: 'from' and 'to' must be state names"),
        (doc(edges=[{"from": "q0", "to": "q1", "weight": True}, {"from": "q1", "to": "q0", "weight": 1}]),
         FormatError, "edge 'q0' -> 'q1' (edges[0]): weight true is not a number"),
        (doc(edges=[{"from": "q0", "to": "q1", "weight": "fast"}, {"from": "q1", "to": "q0", "weight": 1}]),
         ModelError, "edge 'q0' -> 'q1': weight 'fast' is not a number"),
        (doc(edges=[{"from": "q0", "to": "q1", "weight": 0}, {"from": "q1", "to": "q0", "weight": 1}]),
         ModelError, "edge 'q0' -> 'q1': weight 0 is not positive"),
        (doc(edges=[{"from": "q0", "to": "q1", "weight": -2.5}, {"from": "q1", "to": "q0", "weight": 1}]),
         ModelError, "edge 'q0' -> 'q1': weight -2.5 is not positive"),
        (doc(edges=[{"from": "q0", "to": "q7", "weight": 1}, {"from": "q1", "to": "q0", "weight": 1}]),
         ModelError, "edge 'q0' -> 'q7': unknown target state 'q7'"),
        (doc(edges=[{"from": "q0", "to": "q1", "weight": 1}]), ModelError, "state 'q1' has no outgoing edge"),
        ('{"initial": "q0", "states": {"q0": {}, "q0": {}}, "edges": []}', ModelError, "state 'q0': duplicate state"),
        ('{"initial": "q0", "initial": "q1", "states": {}, "edges": []}', FormatError, "key 'initial' is given twice"),
        ('{"initial": "q0", "states": {"q0": {}}, "edges": [{"from": "q0", "to": "q0", "weight": NaN}]}',
         FormatError, "NaN is not a JSON number"),
        (json.dumps({"initial": "q0", "states": {}, "edges": []}), ModelError, "the system has no states"),
    ],
)
def test_each_fault_is_rejected_with_a_message_naming_it(text, error, message):
    with pytest.raises(error) as err:
        read_system(text, where="sys.json")
    assert isinstance(err.value, SymplanError)
    assert str(err.value).startswith("sys.json: ")
    assert message in str(err.value)


def test_comments_are_allowed_and_ignored():
    text = doc(comment="Fig. 2", states={"q0": {"comment": "start"}, "q1": {"props": ["u"]}})
    assert read_system(text).labels == (frozenset(), frozenset({"u"}))


def test_duplicate_edges_keep_the_cheapest_and_warn():
    text = doc(edges=[
        {"from": "q0", "to": "q1", "weight": 3},
        {"from": "q1", "to": "q0", "weight": 1},
        {"from": "q0", "to": "q1", "weight": "1.5"},
    ])
    with pytest.warns(DuplicateEdgeWarning) as caught:
        ts = read_system(text, where="dup.json")
    assert ts.weight(0, 1) == Fraction(3, 2)
    assert len(caught) == 1
    assert str(caught[0].message) == (
        "dup.json: edge 'q0' -> 'q1' is given 2 times (weights 3, 1.5); keeping the smallest, 1.5"
    )


@pytest.mark.parametrize(
    "weight, message",
    [
        ("1e5000", "weight 1E+5000 is out of range"),
        ('"1e999999999"', "weight '1e999999999' is out of range"),  # would build a 10^1e9 integer
        ('"1/0"', "weight '1/0' divides by zero"),
    ],
)
def test_weights_that_cannot_be_exact_numbers_are_rejected_by_name(weight, message):
    text = '{"initial": "a", "states": {"a": {"props": []}}, "edges": [{"from": "a", "to": "a", "weight": %s}]}'
    with pytest.raises(ModelError, match=re.escape(message)):
        read_system(text % weight, "w.json")


def test_json_nested_beyond_the_parser_is_a_format_error():
    with pytest.raises(FormatError, match="nested too deeply"):
        read_system("[" * 100_000, "deep.json")
