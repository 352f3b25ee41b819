"""Selections of extreme values over many points without a selection pass over all of
them (the cylinder fit's candidate pool, the branch and bound's subsets): floats that pick
points, never a claim."""

from __future__ import annotations

import numpy as np


def _largest(key, k):
    """Indices of the ``k`` largest values of ``key`` (in no order; ties broken anyhow):
    the values at least a threshold taken from every 97th value (its ``2 k // 97 + 8``-th
    largest: about ``2 k + 776`` values expected above it), partially sorted; a full
    partial sort when fewer than ``k`` are.  When at least ``k`` are, the ``k`` largest are
    among them, so the set is that of a partial sort of all ``n`` values (one comparison
    pass instead of a selection over them).

    Examples
    --------
    >>> key = np.random.default_rng(1).normal(size=100000)
    >>> got = _largest(key, 50)
    >>> bool(np.array_equal(np.sort(key[got]), np.sort(key)[-50:]))
    True
    """
    n = key.size
    if n <= 64 * k:
        return np.argpartition(key, n - k)[n - k:] if k < n else np.arange(n)
    step = 97
    smp = key[::step]
    r = min(smp.size, 2 * (k // step) + 8)
    cand = np.flatnonzero(key >= np.partition(smp, smp.size - r)[smp.size - r])
    if cand.size < k:
        return np.argpartition(key, n - k)[n - k:]
    return cand[np.argpartition(key[cand], cand.size - k)[cand.size - k:]]


def _extreme_order(key, k):
    """Indices of the ``k`` least values of ``key``, in increasing order (:func:`_largest`
    of ``-key``: no full sort, and no selection over the ``N`` values)."""
    k = min(k, key.size)
    idx = _largest(-key, k) if k < key.size else np.arange(key.size)
    return idx[np.argsort(key[idx], kind="stable")]
