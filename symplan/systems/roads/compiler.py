"""Compile a road network to its weighted transition system (the package docstring; paper, Fig. 6)."""

from __future__ import annotations

from ..builder import SystemBuilder
from ..ts import WeightedTS
from .model import RoadNetwork


def compile_network(net: RoadNetwork) -> WeightedTS:
    """Return the weighted transition system of ``net`` (package docstring; paper, Fig. 6)."""
    builder = SystemBuilder()
    for st in net.states:
        builder.add_state(st.name, props=sorted(st.props), pos=st.pos)
    for leg in net.legs:
        builder.add_edge(leg.src, leg.dst, leg.length)
    builder.set_initial(net.initial)
    return builder.build()
