"""The Huber loss H_δ, shared by encoder pre-training (L_pre) and the IPO objective (H_δ'(Δ − c))."""

from __future__ import annotations

import torch


def huber(pred: torch.Tensor, target: torch.Tensor, delta: float) -> torch.Tensor:
    """Elementwise Huber loss H_δ(pred − target): ½r² for |r| ≤ δ, δ(|r| − ½δ) beyond (same shape as the inputs)."""
    if delta <= 0:
        raise ValueError(f"huber delta must be positive, got {delta}")
    r = (pred - target).abs()
    return torch.where(r <= delta, 0.5 * r * r, delta * (r - 0.5 * delta))
