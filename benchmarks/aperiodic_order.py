"""Aperiodic road grids: the symbolic engine with the coordinates interleaved or in blocks, same run, several seeds.

    .venv/bin/python benchmarks/aperiodic_order.py [--sizes 128,256,512,1024] [--missions A,B,D,F]
        [--seeds 0,1,2] [--timeout 300]

Every road length of these grids is drawn on its own (``auto_grids.py --length-period 0``), and
each seed draws another grid (its lengths and lots; 0 is the seed of every other table). The
rows compare x and y interleaved with x's bits above y's (``GridEncoding.blocked``, forced on or
off for the row by ``BLOCKED_FROM``). One Markdown table (``symbolic_variants``), with the ratio
interleaved / blocked.
"""

from __future__ import annotations

from symbolic_variants import compare

SETUP = """
import symplan.symbolic.grid_encoding as ge
ge.BLOCKED_FROM = 1 if req["variant"] == "blocked" else 1 << 60
"""

if __name__ == "__main__":
    compare(__doc__.splitlines()[0], SETUP, ("interleaved", "blocked"))
