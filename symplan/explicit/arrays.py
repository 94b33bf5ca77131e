"""Small numpy idioms the explicit engine repeats: CSR row expansion and sort-based uniqueness.

(numpy 2.4's hash-based ``np.unique`` measured ~100× slower than a sort on 3M int64 keys here.)
"""

from __future__ import annotations

import numpy as np

__all__ = ["expand_rows", "unique_sorted", "first_of_each"]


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
