"""``symplan.automata.lasso.accepts_lasso`` (every plan's acceptance check) against a direct search."""

from __future__ import annotations

import random

import pytest

from symplan.automata.buchi import Buchi
from tests.symbolic.random_instances import random_buchi

LETTERS = (frozenset(), frozenset({"p"}), frozenset({"q"}), frozenset({"p", "q"}))


def _accepts_by_cycle_search(aut: Buchi, prefix: list[frozenset[str]], cycle: list[frozenset[str]]) -> bool:
    """Accept iff some reachable accepting node at a loop position reaches itself (one search per such node)."""
    word, p = prefix + cycle, len(prefix)

    def succ(v: tuple[int, int]) -> list[tuple[int, int]]:
        s, i = v
        j = i + 1 if i + 1 < len(word) else p
        return [(t, j) for t in aut.successors(s, word[i])]

    seen, stack = set(), [(s, 0) for s in aut.initial]
    while stack:
        v = stack.pop()
        if v not in seen:
            seen.add(v)
            stack.extend(succ(v))
    for v in seen:
        if v[1] < p or v[0] not in aut.accepting:
            continue
        reach, stack = set(), succ(v)
        while stack:
            u = stack.pop()
            if u == v:
                return True
            if u not in reach:
                reach.add(u)
                stack.extend(succ(u))
    return False


@pytest.mark.parametrize("block", range(4))
def test_accepts_lasso_agrees_with_a_search_per_accepting_node(block):
    accepted = rejected = 0
    for seed in range(500 * block, 500 * block + 500):
        rng = random.Random(seed)
        aut = random_buchi(rng, k_max=6)
        prefix = [rng.choice(LETTERS) for _ in range(rng.randint(0, 4))]
        cycle = [rng.choice(LETTERS) for _ in range(rng.randint(1, 5))]
        want = _accepts_by_cycle_search(aut, prefix, cycle)
        assert aut.accepts_lasso(prefix, cycle) == want, seed
        accepted, rejected = accepted + want, rejected + (not want)
    assert accepted > 50 and rejected > 50


def test_a_self_loop_is_a_cycle_and_a_lone_accepting_node_is_not():
    a, none = frozenset({"p"}), frozenset()
    loop = Buchi(("s",), {0}, {0}, ((0, _guard("p"), 0),), frozenset({"p"}))
    assert loop.accepts_lasso([], [a]) and not loop.accepts_lasso([], [none])
    # accepting state 1 is entered once, then the run stays in the non-accepting state 2
    once = Buchi(("s", "f", "t"), {0}, {1}, ((0, _guard("p"), 1), (1, _guard(None), 2), (2, _guard(None), 2)),
                 frozenset({"p"}))
    assert not once.accepts_lasso([a], [none]) and not once.accepts_lasso([], [a])


def test_a_large_automaton_against_a_long_cycle_is_checked_in_one_pass():
    # a chain of 3,000 accepting states into a rejecting sink, read against a 2,000-letter cycle:
    # no accepting node lies on a cycle, so a search per accepting node walks the rest of the
    # chain from each (~10⁷ steps); one Tarjan pass visits the ~5,000 reachable nodes once
    k = 3000
    edges = tuple((i, _guard(None), i + 1) for i in range(k)) + ((k, _guard(None), k),)
    chain = Buchi(tuple(f"c{i}" for i in range(k + 1)), {0}, set(range(k)), edges, frozenset({"p"}))
    assert not chain.accepts_lasso([], [frozenset()] * 2000)


def _guard(prop: str | None):
    from symplan.ltl.syntax import TRUE, Prop

    return TRUE if prop is None else Prop(prop)
