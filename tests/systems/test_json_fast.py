"""The JSON reader's fast path builds what the item-by-item reader builds, and declines every fault."""

from __future__ import annotations

import json
import math
import random
import warnings

import pytest

from symplan.errors import SymplanError
from symplan.systems import json_fast, json_io
from symplan.systems.builder import DuplicateEdgeWarning


def parsed(text: str) -> tuple:
    doc = dict(json_io._parse(text, "t.json"))
    return doc["initial"], doc["states"], doc["edges"]


def careful(text: str):
    """The item-by-item reader alone (what read_system falls back to)."""
    return json_io._read_items(*parsed(text), "t.json")


def usual(rng: random.Random) -> str:
    """A random valid system in the usual spelling: keys in the order the format lists them."""
    n = rng.randint(1, 9)
    names = [rng.choice(["q", "état ", "a b"]) + str(i) for i in range(n)]
    states = {}
    placed = rng.random()
    for name in names:
        spec: dict = {"props": rng.sample(["a", "b", "c"], rng.randint(0, 3))}
        if rng.random() < placed:
            spec["pos"] = [rng.choice([0, -0.0, 0.0, 1, 1.5, -2.25, 10**20]) for _ in range(2)]
        states[name] = spec
    pairs = sorted({(i, rng.randrange(n)) for i in range(n) for _ in range(rng.randint(1, 3))})
    if rng.random() < 0.5:
        rng.shuffle(pairs)
    weights = [1, 1.0, 2, 2.50, "1/3", "0.25", " 7 ", 10**30, 1e-3]
    edges = [{"from": names[i], "to": names[j], "weight": rng.choice(weights)} for i, j in pairs]
    return json.dumps({"initial": rng.choice(names), "states": states, "edges": edges})


@pytest.mark.parametrize("seed", range(40))
def test_the_usual_spelling_is_read_fast_into_the_same_system(seed):
    text = usual(random.Random(seed))
    fast, slow = json_fast.build(*parsed(text)), careful(text)
    assert fast is not None
    assert fast == slow and fast.edges == slow.edges and fast.pos == slow.pos
    if fast.pos is not None:  # -0.0 == 0.0, but a picture may tell them apart: the same floats
        signs = [[math.copysign(1, c) for c in xy] if xy else None for xy in fast.pos]
        assert signs == [[math.copysign(1, c) for c in xy] if xy else None for xy in slow.pos]
    assert json_io.read_system(json_io.dumps_system(fast)) == fast


def system(states: str = '{"a": {"props": ["p"], "pos": [0, 1]}, "b": {"props": []}}',
           edges: str = '{"from": "a", "to": "b", "weight": 1}, {"from": "b", "to": "a", "weight": 2.5}',
           initial: str = '"a"') -> str:
    return f'{{"initial": {initial}, "states": {states}, "edges": [{edges}]}}'


def test_the_helper_system_is_read_fast():
    assert json_fast.build(*parsed(system())) == careful(system())


@pytest.mark.parametrize("text", [
    system(edges='{"from": "a", "to": "b", "weight": 1}, {"from": "b", "to": "a", "weight": true}'),
    system(edges='{"from": "a", "to": "b", "weight": 1}, {"from": "b", "to": "a", "weight": "fast"}'),
    system(edges='{"from": "a", "to": "b", "weight": 0}, {"from": "b", "to": "a", "weight": 1}'),
    system(edges='{"from": "a", "to": "b", "weight": -2.5}, {"from": "b", "to": "a", "weight": 1}'),
    system(edges='{"from": "a", "to": "b", "weight": "1/0"}, {"from": "b", "to": "a", "weight": 1}'),
    system(edges='{"from": "a", "to": "b", "weight": 1e5000}, {"from": "b", "to": "a", "weight": 1}'),
    system(edges='{"from": "a", "to": "b", "weight": null}, {"from": "b", "to": "a", "weight": 1}'),
    system(edges='{"from": "a", "to": "b", "weight": [1]}, {"from": "b", "to": "a", "weight": 1}'),
    system(edges='{"from": "a", "to": "c", "weight": 1}, {"from": "b", "to": "a", "weight": 1}'),
    system(edges='{"from": "a", "to": 1, "weight": 1}, {"from": "b", "to": "a", "weight": 1}'),
    system(edges='{"from": "a", "to": ["b"], "weight": 1}, {"from": "b", "to": "a", "weight": 1}'),
    system(edges='{"from": "a", "to": {"x": ["b"]}, "weight": 1}, {"from": "b", "to": "a", "weight": 1}'),
    system(edges='{"from": "a", "to": "b", "weight": 1}'),  # b blocks
    system(edges='{"from": "b", "to": "a", "weight": 1}, {"from": "a", "to": "b", "weight": 1}, '
                 '{"from": "a", "to": "b", "weight": 2}'),  # parallel edges, out of order
    system(edges='{"from": "a", "to": "b", "weight": 1}, {"from": "b", "to": "a", "weight": 1}, '
                 '{"from": "a", "to": "b", "weight": 1}'),  # the same edge twice
    system(edges='{"from": "a", "to": "b"}, {"from": "b", "to": "a", "weight": 1}'),
    system(edges='{"to": "b", "from": "a", "weight": 1}, {"from": "b", "to": "a", "weight": 1}'),
    system(edges='{"from": "a", "to": "b", "cost": 1}, {"from": "b", "to": "a", "weight": 1}'),
    system(edges='{"from": "a", "to": "b", "weight": 1, "comment": "x"}, {"from": "b", "to": "a", "weight": 1}'),
    system(edges='["a", "b", 1], {"from": "b", "to": "a", "weight": 1}'),
    system(edges='[["from", "a"], ["to", "b"], ["weight", 1]], {"from": "b", "to": "a", "weight": 1}'),
    system(edges=''),
    system(initial='"c"'),
    system(states='{"a": {"props": "p"}, "b": {"props": []}}'),
    system(states='{"a": {"props": [1]}, "b": {"props": []}}'),
    system(states='{"a": {"props": [""]}, "b": {"props": []}}'),
    system(states='{"a": {"props": [["p"]]}, "b": {"props": []}}'),
    system(states='{"a": {"props": [], "pos": [1]}, "b": {"props": []}}'),
    system(states='{"a": {"props": [], "pos": [1, 2, 3]}, "b": {"props": []}}'),
    system(states='{"a": {"props": [], "pos": ["1", 2]}, "b": {"props": []}}'),
    system(states='{"a": {"props": [], "pos": [true, 2]}, "b": {"props": []}}'),
    system(states='{"a": {"props": [], "pos": [1e999, 2]}, "b": {"props": []}}'),
    system(states='{"a": {"props": [], "pos": [1' + "0" * 400 + ', 2]}, "b": {"props": []}}'),
    system(states='{"a": {"props": [], "pos": {"x": 1}}, "b": {"props": []}}'),
    system(states='{"a": {"pos": [0, 1], "props": []}, "b": {"props": []}}'),
    system(states='{"a": {"pos": [0, 1]}, "b": {"props": []}}'),
    system(states='{"a": {}, "b": {"props": []}}'),
    system(states='{"a": {"props": [], "comment": "x"}, "b": {"props": []}}'),
    system(states='{"a": {"props": [], "pos": [0, 1], "comment": "x"}, "b": {"props": []}}'),
    system(states='{"a": [], "b": {"props": []}}'),
    system(states='{"a": {"props": []}, "": {"props": []}}', edges='{"from": "a", "to": "", "weight": 1}, '
                                                                 '{"from": "", "to": "a", "weight": 1}'),
])
def test_every_fault_or_unusual_spelling_is_left_to_the_careful_reader(text):
    assert json_fast.build(*parsed(text)) is None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DuplicateEdgeWarning)
        try:
            expected = careful(text)
        except SymplanError as err:  # a fault: read_system names it as the careful reader does
            with pytest.raises(type(err)) as caught:
                json_io.read_system(text, "t.json")
            assert str(caught.value) == str(err)
        else:  # another spelling of a valid system: the same system either way
            assert json_io.read_system(text, "t.json") == expected


def test_the_writer_spells_positions_and_labels_as_json_does():
    from fractions import Fraction

    from symplan.systems.ts import WeightedTS

    pos = ((-0.0, 1e-300), (1e20, 2.5), None, (1, 0.5))  # the last as code may give it: an int
    ts = WeightedTS(names=("a", "b", "c", "d"), initial=0,
                    labels=(frozenset(), frozenset({"z", "y"}), frozenset({"z", "y"}), frozenset({"é"})),
                    edges=((0, 1, Fraction(1)), (1, 2, Fraction(1, 3)), (2, 3, Fraction(5, 2)), (3, 0, Fraction(1))),
                    pos=pos)  # type: ignore[arg-type]
    lines = json_io.dumps_system(ts).splitlines()
    assert lines[3:7] == ['    "a": {"props": [], "pos": [-0.0, 1e-300]},',
                          '    "b": {"props": ["y", "z"], "pos": [1e+20, 2.5]},',
                          '    "c": {"props": ["y", "z"]},',
                          '    "d": {"props": ["é"], "pos": [1, 0.5]}']
    assert lines[9:11] == ['    {"from": "a", "to": "b", "weight": 1},',
                           '    {"from": "b", "to": "c", "weight": "1/3"},']
    assert json_io.read_system(json_io.dumps_system(ts)) == ts


def test_what_symplan_writes_and_ships_takes_the_fast_path():
    from symplan.systems.grid import grid_system
    from symplan.workloads.data import shipped_file

    for text in (json_io.dumps_system(grid_system(4)), shipped_file("testbed/ts.json").read_text(encoding="utf-8"),
                 shipped_file("fig2.json").read_text(encoding="utf-8")):
        assert json_fast.build(*parsed(text)) == careful(text)
        assert json_fast.build(*parsed(text)) is not None


ODD_VALUES = [True, False, None, "", "x", "-1", "1/0", "0.0", 0, -1, 0.0, -0.0, 1e300, 10**400, [], [1], [1, 2, 3],
              ["a", ""], {}, {"x": 1}, [[0, 1]], ["p"], [0, 1], 2.5, "2.5", " 3 ", "1/3"]


@pytest.mark.parametrize("seed", range(150))
def test_a_mutated_file_is_read_fast_only_into_what_the_careful_reader_reads(seed):
    rng = random.Random(seed)
    doc = json.loads(usual(rng))
    for _ in range(rng.randint(1, 2)):  # replace one value somewhere with an odd one
        where = rng.choice(["state", "edge"])
        if where == "state":
            spec = doc["states"][rng.choice(list(doc["states"]))]
            spec[rng.choice(["props", "pos"])] = rng.choice(ODD_VALUES)
        else:
            edge = rng.choice(doc["edges"])
            edge[rng.choice(["from", "to", "weight"])] = rng.choice(ODD_VALUES + list(doc["states"]))
    text = json.dumps(doc)
    fast = json_fast.build(*parsed(text))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DuplicateEdgeWarning)
        try:
            slow = careful(text)
        except SymplanError:
            assert fast is None
            return
    assert fast is None or (fast == slow and fast.pos == slow.pos)
