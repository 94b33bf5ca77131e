"""The numpy-built grid (``grid_ts``) is the state-by-state one (``explicit_system``), field by field."""

from __future__ import annotations

import pickle
import random
from dataclasses import replace

import numpy as np
import pytest

from symplan.systems.grid import GridSpec, explicit_system, grid_spec
from symplan.systems.grid_ts import GridTS, grid_ts
from symplan.systems.ts import WeightedTS


def _specs() -> list[GridSpec]:
    rng = random.Random(11)
    specs = []
    for k in range(40):
        n, m = rng.randint(2, 13), rng.randint(2, 13)
        lo = rng.randint(1, 6)
        spec = grid_spec(n, m, seed=k, density=rng.choice(["0.05", "0.25", "0.5", "1"]),
                         lengths=(lo, lo + rng.randint(0, 7)), length_period=rng.choice([None, 1, 2, 8]))
        x, y = rng.randrange(n), rng.randrange(m)
        specs.append(spec.with_start(x, y, rng.randrange(4)) if k % 3 else spec.corner_start(k % 4))
    # lengths sharing a factor (the weights scale by their gcd), far lots, lots on the forbidden road
    specs.append(grid_spec(6, 5, seed=1, lengths=(6, 6)))
    specs.append(grid_spec(9, seed=2, lengths=(2, 8), length_period=None))
    far = grid_spec(8, seed=0, length_period=None)
    specs.append(replace(far, period=8, pattern=((0, 0, 3, "gather"), (7, 7, 0, "upload"))))
    a = (2, 3)
    specs.append(replace(grid_spec(7, 8, seed=5, density="1"), forbidden=(a, (3, 3))))
    return specs


@pytest.mark.parametrize("spec", _specs(), ids=lambda s: f"{s.n}x{s.m}-seed{s.seed}-lp{s.length_period}")
def test_the_numpy_grid_equals_the_state_by_state_one(spec: GridSpec) -> None:
    ref, fast = explicit_system(spec), grid_ts(spec)
    assert tuple(fast.names) == ref.names
    assert fast.labels == ref.labels
    assert fast.initial == ref.initial
    assert tuple(fast.edges) == ref.edges  # targets and exact weights, in (source, target) order
    assert tuple(fast.pos or ()) == ref.pos
    assert tuple(fast.successors) == ref.successors
    assert fast.integer_weights == ref.integer_weights and fast.propositions == ref.propositions
    for mine, theirs in zip(fast.arrays, ref.arrays):
        assert mine.dtype == theirs.dtype and np.array_equal(mine, theirs)
    assert fast == ref and ref == fast and hash(fast) == hash(ref)
    # the fields pass WeightedTS's own validation and make the same value
    assert WeightedTS(tuple(fast.names), fast.initial, fast.labels, tuple(fast.edges), tuple(fast.pos or ())) == ref
    q = len(ref.names) // 2
    assert fast.index(ref.names[q]) == q and fast.weight(q, ref.edges[0][1]) == ref.weight(q, ref.edges[0][1])


def test_a_different_grid_is_not_equal_and_names_are_looked_up_from_the_grid() -> None:
    spec = grid_spec(5, seed=3, length_period=None)
    assert grid_ts(spec) != explicit_system(spec.with_start(1, 1, 0))
    assert grid_ts(spec) != grid_ts(grid_spec(5, seed=4, length_period=None))
    with pytest.raises(KeyError):
        grid_ts(spec).index("i9_0E")
    with pytest.raises(KeyError):
        grid_ts(spec).index("s1")


def test_weights_beyond_int64_keep_python_integers_as_the_state_by_state_grid_does() -> None:
    # (the state-by-state grid makes one Fraction per length in the range: ranges stay short)
    # all wide; some wide and some not; wide lengths whose gcd scales them down to 1 (int64 again)
    for lengths in ((2**63 + 5, 2**63 + 8), (2**62 - 2, 2**62 + 1), (2**62, 2**62)):
        spec = grid_spec(4, 3, seed=1, lengths=lengths, length_period=None)
        ref, fast = explicit_system(spec), grid_ts(spec)
        assert fast == ref and fast.integer_weights == ref.integer_weights
        assert fast.arrays[2].dtype == ref.arrays[2].dtype
        assert list(fast.arrays[2]) == list(ref.arrays[2])


def test_a_pickled_grid_is_rebuilt_from_its_spec() -> None:
    fast = grid_ts(grid_spec(6, seed=2, length_period=None))
    back = pickle.loads(pickle.dumps(fast))
    assert isinstance(back, GridTS) and back == fast and back.spec == fast.spec
