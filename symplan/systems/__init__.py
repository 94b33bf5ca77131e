"""Weighted transition systems (paper, Def. 2.1): the value type, its builder, JSON and networkx I/O."""

from .builder import DuplicateEdgeWarning, SystemBuilder
from .json_io import dumps_system, load_system, read_system, save_system, system_to_json
from .networkx_io import from_networkx
from .ts import WeightedTS

__all__ = [
    "WeightedTS",
    "SystemBuilder",
    "DuplicateEdgeWarning",
    "read_system",
    "load_system",
    "save_system",
    "system_to_json",
    "dumps_system",
    "from_networkx",
]
