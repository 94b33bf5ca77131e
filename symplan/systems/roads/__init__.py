"""Road networks — intersections, two-way roads, parking lots — and their weighted transition system.

A road network is written by hand as TOML (``load_roads``) and compiled to a ``WeightedTS`` the
way the paper models its testbed (section 5.1, Fig. 6):

- **Intersections** are four-way. Each arm (``N``, ``E``, ``S``, ``W``) holds at most one road
  end. An intersection is one state per arm that has a road: ``i1.N`` is "at i1, having arrived
  heading north" (so through the south arm). From there the car goes straight or turns left or
  right, through any other arm with a road — never back out of the arm it came in by (no U-turn).
- **Roads** join two arms (of two intersections, or two arms of one intersection: a loop) and
  are two-way with right-hand traffic: a lane in each direction, both of the road's length.
- **Parking lots** sit on one side of a road, so on one lane: a branching-point state ``b.g1``
  on that lane where the car may turn in, and the lot state ``g1``. The car leaves the lot onto
  the same lane and drives on in the same direction. Entering and leaving each cost ``depth``.
- **Labels**: an intersection's states carry its name (``i1``), a lot carries its name (``g1``),
  each plus its optional ``props``. Branching points carry nothing: passing a lot is not visiting
  it, and a road without lots has no state between its intersections, so ``i4 & X i2`` (the
  paper's case F) says exactly "the car drives the road from i4 to i2".
- **Weights** are distances along the lane, in the network's ``unit``: from an intersection
  state to the next state on the lane it turns into, from a branching point to the next, and
  into and out of lots. Turning is part of the road's length.

The TOML file (``encodings/testbed/roads.toml`` is a full example)::

    [network]
    unit = "in"            # m, cm, mm, in, ft
    initial = "u1"         # the state the car starts in
    lot_depth = 10         # default depth of a lot

    [intersections]
    i1 = { pos = [0, 45] }                    # optional props = [...]

    [[roads]]
    name = "north"
    from = "i1.E"          # leaves i1 through its east arm ...
    to = "i2.W"            # ... and enters i2 through its west arm
    length = 48.3          # exact decimal
    points = [[20, 47]]    # optional interior polyline points

    [[lots]]
    name = "g3"
    road = "north"
    at = 7                 # from the road's `from` end (or fraction = 0.15)
    side = "left"          # right (default) of a car driving from -> to, or left: the lane back
    props = ["gather"]     # optional; depth = ... overrides lot_depth

Geometry for pictures and the simulator: intersection positions, optional polyline ``points``
per road, ``Road.polyline``, ``RoadNetwork.point_along`` (a point on a lane at a distance) and
``RoadNetwork.legs`` (each edge of the compiled system as a stretch of one lane).

The package, one idea per module: ``vocabulary`` (arms, units, names), ``model`` (the values and
their geometry), ``validate`` (what a valid network is), ``compiler`` (``compile_network``),
``toml_io`` (``read_roads``, ``load_roads``).
"""

from .compiler import compile_network
from .model import Intersection, Leg, Lot, Road, RoadNetwork, StateInfo
from .toml_io import load_roads, read_roads
from .vocabulary import ARMS, UNITS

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
