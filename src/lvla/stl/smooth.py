"""Smooth robust semantics ρ̃ in torch (Pant, Abbas & Mangharam 2017), differentiable.

Every max is replaced by the log-sum-exp soft maximum (1/β)·log Σ exp(β·x) and every min
by the soft minimum -(1/β)·log Σ exp(-β·x), over exactly the sets the exact semantics
reduce (window positions past the trajectory's end are left out, as in rtamt). The soft
maximum over n values lies in [max, max + log(n)/β], so ρ̃ → ρ as β → ∞.

The interval logic is the exact monitor's (:class:`lvla.stl.robustness.Evaluator`); only
the operations differ. A formula whose window lies entirely past the end has ρ̃ = ±inf
and no useful gradient, so callers keep the formula horizon inside the trajectory.
"""

from __future__ import annotations

from collections.abc import Sequence

import torch

from lvla.stl.robustness import Evaluator, as_formulas
from lvla.stl.syntax import Formula


class SmoothSemantics:
    """Log-sum-exp soft min/max with inverse temperature ``beta`` on (times, N) tensors."""

    def __init__(self, beta: float) -> None:
        if not beta > 0:
            raise ValueError(f"beta must be positive, got {beta}")
        self.beta = float(beta)

    neg = staticmethod(torch.neg)

    def min2(self, a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
        return -torch.logaddexp(-self.beta * a, -self.beta * b) / self.beta

    def max2(self, a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
        return torch.logaddexp(self.beta * a, self.beta * b) / self.beta

    @staticmethod
    def full(like: torch.Tensor, rows: int, fill: float) -> torch.Tensor:
        return torch.full((rows, like.shape[1]), fill, dtype=like.dtype, device=like.device)

    @staticmethod
    def pad(values: torch.Tensor, rows: int, fill: float) -> torch.Tensor:
        missing = rows - values.shape[0]
        if missing <= 0:
            return values
        tail = torch.full((missing, values.shape[1]), fill, dtype=values.dtype, device=values.device)
        return torch.cat([values, tail])

    def window(self, values: torch.Tensor, width: int, length: int, kind: str) -> torch.Tensor:
        sign = 1.0 if kind == "max" else -1.0
        windows = values.unfold(0, width, 1)[:length]  # (length, N, width)
        return sign * torch.logsumexp(sign * self.beta * windows, dim=-1) / self.beta

    def until(self, phi1: torch.Tensor, phi2: torch.Tensor, length: int, a: int, b: int) -> torch.Tensor:
        """soft-max over j in [a, b] of soft-min(ρ2(t+j), ρ1(t..t+j-1))."""
        beta = self.beta
        left = phi1.unfold(0, b + 1, 1)[:length]  # (length, N, b+1): ρ1(t+j)
        right = phi2.unfold(0, b + 1, 1)[:length]  # ρ2(t+j)
        prefix = torch.logcumsumexp(-beta * left, dim=-1)  # log Σ_{j' <= j} exp(-β ρ1(t+j'))
        empty = torch.full_like(prefix[..., :1], -torch.inf)
        before = torch.cat([empty, prefix[..., :-1]], dim=-1)  # over q in [t, t+j-1]
        terms = -torch.logaddexp(-beta * right, before) / beta
        return torch.logsumexp(beta * terms[..., a:], dim=-1) / beta


def smooth_robustness(
    formulas: Sequence[str | Formula] | str | Formula,
    traj: torch.Tensor,
    beta: float,
    signals: Sequence[str] = ("x", "y", "z"),
) -> torch.Tensor:
    """ρ̃^φ(s, 0) for every trajectory and formula, differentiable with respect to ``traj``.

    Args:
        formulas: formula texts or trees, length F.
        traj: (N, T, M) tensor; column m is signal ``signals[m]``.
        beta: inverse temperature (larger is closer to the exact robustness).

    Returns:
        (N, F) tensor.
    """
    trees = as_formulas(formulas, signals)
    if traj.ndim != 3 or traj.shape[2] != len(signals) or traj.shape[1] < 1:
        raise ValueError(f"trajectories must have shape (N, T>=1, {len(signals)}), got {tuple(traj.shape)}")
    columns = {name: traj[:, :, m].T for m, name in enumerate(signals)}
    evaluator = Evaluator(columns, SmoothSemantics(beta))
    return torch.stack([evaluator.root(f) for f in trees], dim=1)
