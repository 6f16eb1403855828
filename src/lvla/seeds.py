"""Seeds derived from (global seed, stage, item id), never from execution order.

A task's random stream depends only on what it is, so results do not change with the
worker count, the task runner or the order in which items happen to run.
"""

from __future__ import annotations

import hashlib

import numpy as np


def derive_seed(seed: int, stage: str, *item: object) -> int:
    """A 64-bit seed for one item of one stage: a hash of its identity, stable across runs and machines."""
    key = "/".join([str(int(seed)), stage, *(str(part) for part in item)])
    return int.from_bytes(hashlib.blake2b(key.encode(), digest_size=8).digest(), "little")


def rng_for(seed: int, stage: str, *item: object) -> np.random.Generator:
    """A numpy Generator seeded by :func:`derive_seed`."""
    return np.random.default_rng(derive_seed(seed, stage, *item))


_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_M1, _M2 = np.uint64(0xBF58476D1CE4E5B9), np.uint64(0x94D049BB133111EB)


def _mix64(z: np.ndarray) -> np.ndarray:
    """SplitMix64's finalizer on uint64 arrays (multiplications wrap mod 2^64, as the algorithm intends)."""
    z = (z ^ (z >> np.uint64(30))) * _M1
    z = (z ^ (z >> np.uint64(27))) * _M2
    return z ^ (z >> np.uint64(31))


def row_keys(seed: int, stage: str, *ids: np.ndarray) -> np.ndarray:
    """A uniform 64-bit key per row from (seed, stage) and that row's own integer ids.

    A row's key does not depend on which other rows exist, so choosing "the k rows with the smallest
    keys" changes by at most one pick when one row is admitted or removed, where a permutation over
    the rows would reshuffle the whole choice.
    """
    columns = [np.asarray(column).astype(np.int64).astype(np.uint64) for column in ids]
    z = np.full(len(columns[0]) if columns else 0, derive_seed(seed, stage), dtype=np.uint64)
    for column in columns:
        z = _mix64(z ^ _mix64(column + _GOLDEN))
    return z


def row_uniforms(seed: int, stage: str, *ids: np.ndarray) -> np.ndarray:
    """:func:`row_keys` as floats in [0, 1): a per-row coin that other rows cannot move."""
    return (row_keys(seed, stage, *ids) >> np.uint64(11)).astype(np.float64) / float(1 << 53)
