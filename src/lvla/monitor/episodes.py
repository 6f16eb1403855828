"""The episodes robustness is computed on: each flight held at its final rest state to ``steps`` samples."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def episode_signals(positions: Sequence[np.ndarray], steps: int) -> np.ndarray:
    """(N, steps, 3) signals: each (n_i, 3) trajectory held at its last sample up to ``steps``."""
    out = np.empty((len(positions), steps, 3))
    for i, pos in enumerate(positions):
        if len(pos) > steps:
            raise ValueError(f"trajectory {i} has {len(pos)} samples, more than the episode's {steps}")
        out[i, : len(pos)] = pos
        out[i, len(pos) :] = pos[-1]
    return out
