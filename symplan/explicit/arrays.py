"""Small numpy idioms the explicit engine repeats: CSR row expansion, sort-based uniqueness, sorted sets.

(numpy 2.4's hash-based ``np.unique`` measured ~100× slower than a sort on 3M int64 keys here.)
"""

from __future__ import annotations

import numpy as np

__all__ = ["expand_rows", "unique_sorted", "first_of_each", "SortedSet", "weight_classes"]


def expand_rows(starts: np.ndarray, counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For CSR rows given by ``starts``/``counts``, return (row of each item, flat item index)."""
    total = int(counts.sum())
    rows = np.repeat(np.arange(len(counts), dtype=np.int64), counts)
    offsets = np.arange(total, dtype=np.int64) - np.repeat(np.cumsum(counts) - counts, counts)
    return rows, np.repeat(starts, counts) + offsets


def unique_sorted(a: np.ndarray) -> np.ndarray:
    """Return the sorted distinct values of ``a``."""
    a = np.sort(a)
    keep = np.ones(len(a), dtype=bool)
    np.not_equal(a[1:], a[:-1], out=keep[1:])
    return a[keep]


def first_of_each(keys: np.ndarray) -> np.ndarray:
    """Return the index of the first occurrence of each distinct key, ordered by key."""
    order = np.argsort(keys, kind="stable")
    k = keys[order]
    keep = np.ones(len(k), dtype=bool)
    np.not_equal(k[1:], k[:-1], out=keep[1:])
    return order[keep]


class SortedSet:
    """A set of integer keys as sorted runs merged like a binary counter (O(n log n) in all).

    For searches whose key space is too large for one flag per key: the memory is per key met.
    """

    def __init__(self) -> None:
        self.runs: list[np.ndarray] = []

    def fresh(self, keys: np.ndarray) -> np.ndarray:
        """Return the sorted distinct ``keys`` not met before, and remember them."""
        keys = unique_sorted(keys)
        new = np.ones(len(keys), dtype=bool)
        for run in self.runs:
            at = np.minimum(np.searchsorted(run, keys), len(run) - 1)
            new &= run[at] != keys
        keys = keys[new]
        if len(keys):
            self.runs.append(keys)
        while len(self.runs) > 1 and len(self.runs[-2]) <= 2 * len(self.runs[-1]):
            top = self.runs.pop()
            # timsort merges two sorted runs in linear time
            self.runs[-1] = np.sort(np.concatenate([self.runs[-1], top]), kind="stable")
        return keys

    def sorted(self) -> np.ndarray:
        """Return every key met, sorted (the runs are merged into one)."""
        if not self.runs:
            return np.zeros(0, dtype=np.int64)
        while len(self.runs) > 1:
            top = self.runs.pop()
            self.runs[-1] = np.sort(np.concatenate([self.runs[-1], top]), kind="stable")
        return self.runs[0]


def weight_classes(weights: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return ``(table, index)``: the sorted distinct weights and each weight's position in them.

    ``table[index]`` equals ``weights``. ``index`` has the narrowest unsigned dtype that numbers
    the table (one byte for up to 256 distinct weights); ``table`` keeps ``weights``' dtype (int64,
    or Python ints in an object array). Small non-negative integer weights are classed by a
    counting pass, others by a sort.
    """
    weights = np.asarray(weights)
    if not len(weights):
        return np.zeros(0, dtype=weights.dtype if weights.dtype == object else np.int64), np.zeros(0, dtype=np.uint8)
    if weights.dtype != object and weights.min() >= 0 and weights.max() < 1 << 20:
        present = np.bincount(weights) > 0
        table = np.flatnonzero(present).astype(weights.dtype)
        position = np.cumsum(present) - 1
        dtype = _index_dtype(len(table))
        return table, position.astype(dtype)[weights]
    table, index = np.unique(weights, return_inverse=True)
    return table, np.asarray(index).reshape(-1).astype(_index_dtype(len(table)))


def _index_dtype(count: int) -> type[np.unsignedinteger]:
    for dtype in (np.uint8, np.uint16, np.uint32):
        if count <= np.iinfo(dtype).max + 1:
            return dtype
    return np.uint64
