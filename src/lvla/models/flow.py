"""Conditional flow matching exactly as openpi's π0: noise at t = 1, actions at t = 0.

t ~ Beta(1.5, 1) · 0.999 + 0.001 (more weight near the noisy end), x_t = t ε + (1 - t) a, target
u = ε - a, squared error; sampling integrates dx/dt = v with ``steps`` Euler steps from t = 1 to 0.
"""

from __future__ import annotations

from collections.abc import Callable

import torch


def sample_time(
    batch: int, generator: torch.Generator | None = None, device: torch.device | None = None
) -> torch.Tensor:
    """(batch,) flow times. Beta(1.5, 1) has CDF x^1.5, so it is U^(2/3) for U uniform (exact).

    Drawn on the CPU (a CPU generator gives the same stream on every machine), then moved to ``device``."""
    u = torch.rand(batch, generator=generator)
    return (u.pow(2.0 / 3.0) * 0.999 + 0.001).to(device or "cpu")


def noisy_actions(actions: torch.Tensor, noise: torch.Tensor, t: torch.Tensor) -> torch.Tensor:
    """x_t = t ε + (1 - t) a; actions, noise (B, K, D), t (B,)."""
    t = t[:, None, None]
    return t * noise + (1 - t) * actions


def velocity_target(actions: torch.Tensor, noise: torch.Tensor) -> torch.Tensor:
    """u = ε - a."""
    return noise - actions


Velocity = Callable[[torch.Tensor, torch.Tensor], torch.Tensor]


def euler(velocity: Velocity, noise: torch.Tensor, steps: int) -> torch.Tensor:
    """x_0 from x_1 = ``noise`` by ``steps`` Euler steps of dx/dt = velocity(x, t), t from 1 to 0."""
    x, dt = noise, -1.0 / steps
    t = torch.ones(noise.shape[0], device=noise.device)
    for _ in range(steps):
        x = x + dt * velocity(x, t)
        t = t + dt
    return x
