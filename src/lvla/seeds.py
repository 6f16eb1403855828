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
