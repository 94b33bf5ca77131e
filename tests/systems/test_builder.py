"""The Python builder and networkx interop: the one road into a validated system."""

from __future__ import annotations

from decimal import Decimal
from fractions import Fraction

import pytest

from symplan.errors import ModelError
from symplan.systems import DuplicateEdgeWarning, SystemBuilder, from_networkx


def two_states() -> SystemBuilder:
    b = SystemBuilder()
    b.add_state("a", props=["p"])
    b.add_state("b", pos=(1, 2.5))
    b.set_initial("a")
    return b


def test_builds_sorted_exact_edges_from_any_number_type():
    b = two_states()
    b.add_edge("b", "a", 0.1)  # a float is read as the decimal it prints as
    b.add_edge("a", "b", Decimal("2.54"))
    b.add_edge("a", "a", "1/3")
    b.add_edge("b", "b", Fraction(7, 2))
    ts = b.build()
    assert ts.edges == (
        (0, 0, Fraction(1, 3)),
        (0, 1, Fraction(127, 50)),
        (1, 0, Fraction(1, 10)),
        (1, 1, Fraction(7, 2)),
    )
    assert ts.labels == (frozenset({"p"}), frozenset())
    assert ts.pos == (None, (1.0, 2.5))
    assert ts.propositions == frozenset({"p"})


def test_edges_may_name_states_added_later():
    b = SystemBuilder()
    b.add_edge("x", "y", 1)
    b.add_edge("y", "x", 1)
    b.add_state("y")
    b.add_state("x")
    b.set_initial("x")
    ts = b.build()
    assert ts.names == ("y", "x") and ts.initial == 1
    assert ts.edges == ((0, 1, 1), (1, 0, 1))


def test_duplicate_edges_keep_the_smallest_weight_whatever_the_order():
    b = two_states()
    b.add_edge("a", "b", 1)
    b.add_edge("a", "b", 5)
    b.add_edge("b", "a", 5)
    b.add_edge("b", "a", "0.5")
    with pytest.warns(DuplicateEdgeWarning) as caught:
        ts = b.build()
    assert ts.weight(0, 1) == 1 and ts.weight(1, 0) == Fraction(1, 2)
    assert sorted(str(w.message) for w in caught) == [
        "edge 'a' -> 'b' is given 2 times (weights 1, 5); keeping the smallest, 1",
        "edge 'b' -> 'a' is given 2 times (weights 5, 0.5); keeping the smallest, 0.5",
    ]


@pytest.mark.parametrize(
    "act, message",
    [
        (lambda b: b.add_state("a"), "state 'a': duplicate state"),
        (lambda b: b.add_state(""), "state '': a state name must be a non-empty string"),
        (lambda b: b.add_state("c", props="p"), "state 'c': props must be a collection"),
        (lambda b: b.add_state("c", props=[3]), "state 'c': proposition 3 is not a non-empty string"),
        (lambda b: b.add_state("c", pos=(1,)), "state 'c': pos (1,) is not two numbers"),
        (lambda b: b.add_edge("a", "b", -1), "edge 'a' -> 'b': weight -1 is not positive"),
        (lambda b: b.add_edge("a", "b", float("nan")), "edge 'a' -> 'b': weight nan is not a finite number"),
        (lambda b: b.add_edge("a", "b", None), "edge 'a' -> 'b': weight None is not a number"),
        (lambda b: (b.add_edge("b", "a", 1), b.add_edge("a", "b", True)), "edge 'a' -> 'b': weight True is not a number"),
    ],
)
def test_bad_items_are_rejected_when_added(act, message):
    with pytest.raises(ModelError, match="^" + message.replace("(", r"\(").replace(")", r"\)")):
        act(two_states())


@pytest.mark.parametrize(
    "edges, initial, message",
    [
        ([("a", "b"), ("b", "a")], None, "no initial state is given"),
        ([("a", "b"), ("b", "a")], "z", "initial state 'z' is not a state of the system"),
        ([("a", "b"), ("b", "zz")], "a", "edge 'b' -> 'zz': unknown target state 'zz'"),
        ([("a", "b"), ("zz", "a")], "a", "edge 'zz' -> 'a': unknown source state 'zz'"),
        ([("a", "b")], "a", "state 'b' has no outgoing edge"),
    ],
)
def test_bad_systems_are_rejected_when_built(edges, initial, message):
    b = SystemBuilder()
    b.add_state("a")
    b.add_state("b")
    for src, dst in edges:
        b.add_edge(src, dst, 1)
    if initial is not None:
        b.set_initial(initial)
    with pytest.raises(ModelError, match=message):
        b.build()


class FakeGraph:
    """Just enough of networkx's graph interface (nodes/edges with data, is_directed)."""

    def __init__(self, nodes, edges, directed=True):
        self._nodes, self._edges, self._directed = nodes, edges, directed

    def nodes(self, data=False):
        return list(self._nodes.items()) if data else list(self._nodes)

    def edges(self, data=False):
        return list(self._edges) if data else [(u, v) for u, v, _ in self._edges]

    def is_directed(self):
        return self._directed


def test_from_networkx_directed_with_attributes():
    g = FakeGraph(
        {0: {"props": {"home"}, "pos": (0, 0)}, 1: {"props": "gather"}, 2: {}},
        [(0, 1, {"weight": 2}), (1, 2, {"weight": "0.5"}), (2, 0, {"weight": 1})],
    )
    ts = from_networkx(g, initial=0)
    assert ts.names == ("0", "1", "2")
    assert ts.labels == (frozenset({"home"}), frozenset({"gather"}), frozenset())
    assert ts.edges == ((0, 1, 2), (1, 2, Fraction(1, 2)), (2, 0, 1))
    assert ts.pos == ((0.0, 0.0), None, None)


def test_from_networkx_undirected_gives_both_directions_and_callable_weight():
    g = FakeGraph({"a": {"labels": ["p"]}, "b": {}}, [("a", "b", {"len": 3}), ("b", "b", {"len": 1})], directed=False)
    ts = from_networkx(g, "a", weight=lambda u, v, d: d["len"] * 2, props="labels")
    assert ts.edges == ((0, 1, 6), (1, 0, 6), (1, 1, 2))
    assert ts.labels[0] == frozenset({"p"})


def test_from_networkx_weight_none_means_unit_weights():
    g = FakeGraph({"a": {}, "b": {}}, [("a", "b", {}), ("b", "a", {})])
    assert [w for _, _, w in from_networkx(g, "a", weight=None).edges] == [1, 1]


def test_from_networkx_multigraph_parallel_edges_keep_the_cheapest():
    g = FakeGraph({"a": {}, "b": {}}, [("a", "b", {"weight": 4}), ("a", "b", {"weight": 2}), ("b", "a", {"weight": 1})])
    with pytest.warns(DuplicateEdgeWarning, match="'a' -> 'b' is given 2 times"):
        ts = from_networkx(g, "a")
    assert ts.weight(0, 1) == 2


@pytest.mark.parametrize(
    "graph, initial, message",
    [
        (FakeGraph({"a": {}, "b": {}}, [("a", "b", {}), ("b", "a", {"weight": 1})]), "a",
         "edge 'a' -> 'b': no 'weight' attribute"),
        (FakeGraph({"a": {}}, [("a", "a", {"weight": 1})]), "x", "initial node 'x' is not a node"),
        (FakeGraph({1: {}, "1": {}}, [(1, 1, {"weight": 1})]), 1, "another node is also named '1'"),
        (FakeGraph({"a": {}, "b": {}}, [("a", "b", {"weight": 1})]), "a", "state 'b' has no outgoing edge"),
    ],
)
def test_from_networkx_rejects_bad_graphs(graph, initial, message):
    with pytest.raises(ModelError, match=message):
        from_networkx(graph, initial)
