"""The episode a trajectory defines: its samples, then its last sample held (numpy only).

Robustness is computed on these episodes (``monitor.episode_steps``), render draws the hover phase from them,
training reads chunks and spliced episodes from them, and the diagnostics replay them.
"""

from __future__ import annotations

import numpy as np


def held(positions: np.ndarray, steps: int, start: int = 0) -> np.ndarray:
    """(steps, 3): samples ``start`` … ``start + steps − 1`` of the trajectory, its last sample held past its end."""
    return positions[np.minimum(np.arange(start, start + steps), len(positions) - 1)]
