"""Matplotlib for the report: the headless Agg backend, set before pyplot loads, and atomic PNG writes."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend)

from lvla.artifacts import atomic_path  # noqa: E402

__all__ = ["plt", "save_png"]


def save_png(fig: plt.Figure, path: Path) -> Path:
    """Write ``fig`` as a PNG atomically and close it."""
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png")
    plt.close(fig)
    return Path(path)
