"""Too large for memory: a clean ``ResourceLimit`` naming the limit, never a hang or a crash."""

from __future__ import annotations

import pytest

from symplan.automata.buchi import Buchi
from symplan.errors import ResourceLimit
from symplan.ltl.syntax import TRUE, Prop
from symplan.symbolic import Field, SystemEncoding, solve


class Mirror(SystemEncoding):
    """a' = reverse(b'): exponential in the interleaved order (about 2^20 nodes at 40 bits)."""

    width = 40
    fields = property(lambda self: (Field("a", self.width), Field("b", self.width)))
    num_states = property(lambda self: 2 ** (2 * self.width))
    propositions = frozenset({"p"})

    def initial(self, layout):
        return layout.cur("a").eq_const(0) & layout.cur("b").eq_const(0)

    def label(self, layout, prop):
        return layout.bdd.true

    def relation(self, layout):
        bdd = layout.bdd
        r = bdd.true
        for x, y in zip(layout.field_bits("a", "nxt"), reversed(layout.field_bits("b", "nxt"))):
            r &= bdd.var(x).equiv(bdd.var(y))
        return {1: r}

    def state_index(self, values):
        return values["a"]


def test_cudd_memory_exhaustion_is_a_resource_limit():
    with pytest.raises(ResourceLimit, match=r"ran out of memory \(limit 16 MiB\)"):
        solve(Mirror(), Buchi(("s",), {0}, {0}, [(0, TRUE, 0)]), Prop("p"), backend="cudd", max_memory=16 * 1024**2)


def test_autoref_node_count_is_held_to_the_memory_limit():
    from symplan.ltl.syntax import Not
    from tests.symbolic.test_encoding import Ring

    gf_home = Buchi(("wait", "seen"), {0}, {1}, [(s, Prop("home"), 1) for s in (0, 1)] + [(s, Not(Prop("home")), 0) for s in (0, 1)])
    with pytest.raises(ResourceLimit, match=r"limit 40 KiB"):
        solve(Ring(64), gf_home, Prop("home"), backend="autoref", max_memory=40 * 1024)
    assert solve(Ring(64), gf_home, Prop("home"), backend="autoref").cost == 32
