"""Make ``tests.oracle`` and the explicit tests' generators importable however pytest is started."""

import sys
from pathlib import Path

_ROOT = Path(__file__).resolve().parents[2]
for p in (_ROOT, _ROOT / "tests" / "explicit"):
    if str(p) not in sys.path:
        sys.path.insert(0, str(p))
