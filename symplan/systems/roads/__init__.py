"""Road networks — intersections, two-way roads, parking lots — and their weighted transition system.

Everything lives in ``model`` for now; this package re-exports its public names.
"""

from .model import (ARMS, UNITS, Intersection, Leg, Lot, Road, RoadNetwork, StateInfo, compile_network,
                    load_roads, read_roads)

__all__ = [
    "ARMS",
    "UNITS",
    "Intersection",
    "Road",
    "Lot",
    "Leg",
    "StateInfo",
    "RoadNetwork",
    "read_roads",
    "load_roads",
    "compile_network",
]
