"""An exponential moving average of the weights, the copy a diffusion / flow policy is evaluated with.

θ̄ ← d_t θ̄ + (1 − d_t) θ after every optimiser step, with the warm-up d_t = min(d, (1 + t) / (10 + t)):
early on the average follows the weights closely, so a short run is not dominated by its random start
(Diffusion Policy and diffusers use the same schedule). Buffers are copied, not averaged.
"""

from __future__ import annotations

import torch


class Ema:
    """The moving average of ``model``'s trainable parameters."""

    def __init__(self, model: torch.nn.Module, decay: float) -> None:
        if not 0.0 < decay < 1.0:
            raise ValueError(f"the EMA decay must lie in (0, 1), got {decay}")
        self.decay = decay
        self.shadow = {n: p.detach().clone() for n, p in model.named_parameters() if p.requires_grad}

    def rate(self, step: int) -> float:
        """d_t at optimiser step ``step`` (0-based)."""
        return min(self.decay, (1.0 + step) / (10.0 + step))

    @torch.no_grad()
    def update(self, model: torch.nn.Module, step: int) -> None:
        d = self.rate(step)
        for name, p in model.named_parameters():
            if name in self.shadow:
                self.shadow[name].mul_(d).add_(p.detach(), alpha=1.0 - d)

    @torch.no_grad()
    def copy_to(self, model: torch.nn.Module) -> None:
        """Overwrite ``model``'s trainable parameters with the average."""
        for name, p in model.named_parameters():
            if name in self.shadow:
                p.copy_(self.shadow[name])

    def averaged(self, model: torch.nn.Module) -> dict[str, torch.Tensor]:
        """``model``'s state dict with the average in place of its trainable parameters (``model`` unchanged)."""
        return {k: self.shadow.get(k, v).detach().clone() for k, v in model.state_dict().items()}

    def state_dict(self) -> dict[str, torch.Tensor]:
        return dict(self.shadow)

    def load_state_dict(self, state: dict[str, torch.Tensor]) -> None:
        if set(state) != set(self.shadow):
            raise ValueError("the saved EMA does not cover this model's trainable parameters")
        for name, value in state.items():
            self.shadow[name].copy_(value)
