"""Aperiodic road grids: the counter procedure's probes near the start in balls or in boxes, same run, several seeds.

    .venv/bin/python benchmarks/counter_regions.py [--sizes 128,256,512,1024] [--missions A,D]
        [--seeds 0,1,2,3] [--timeout 300]

Each probe of the counter procedure looks for a fair cycle near the initial states before it
looks among all fair states (``symplan.symbolic.counter``). On a road grid the regions are boxes
of intersections around the start (``GridEncoding.neighbourhood``); without them they are the
balls of the states the start reaches in 16, 64 and 256 steps, one image per step. The balls
run on a grid encoding without a neighbourhood. One Markdown table (``symbolic_variants``), with
the ratio balls / boxes.
"""

from __future__ import annotations

from symbolic_variants import compare

SETUP = """
import symplan.symbolic.grid_encoding as ge
if req["variant"] == "balls":
    ge.GridEncoding.neighbourhood = lambda self, layout, radius: None
"""

if __name__ == "__main__":
    compare(__doc__.splitlines()[0], SETUP, ("balls", "boxes"), missions="A,D", seeds="0,1,2,3")
