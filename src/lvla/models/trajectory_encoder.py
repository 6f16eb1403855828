"""The auxiliary networks of encoder pre-training: E_traj over a state trajectory and the regression head g_ψ.

Both exist only to pre-train E_STL on robust semantics and are discarded afterwards.

E_traj sees positions divided by a fixed room scale plus one extra input channel, the normalised
time t / (T - 1) ∈ [0, 1]. Robustness depends on *when* a trajectory is where (``F[a,b]`` looks at
one window only) and the global pools would otherwise discard every absolute time; with the time
channel the convolutions can build time-localised features that survive the pooling.
"""

from __future__ import annotations

import torch
from torch import nn


class TrajectoryEncoder(nn.Module):
    """E_traj: (B, T, n_channels) state trajectories → (B, out_dim).

    ``layers`` strided Conv1d (kernel ``kernel``, stride 2, GELU) over time — the first maps
    n_channels + 1 (the time channel) to ``width`` — then global average and max pooling over the
    remaining time steps, concatenated (B, 2·width), and a Linear to ``out_dim``.
    """

    def __init__(
        self,
        n_channels: int = 3,
        width: int = 64,
        out_dim: int = 64,
        layers: int = 3,
        kernel: int = 5,
        room_scale: float = 10.0,
    ) -> None:
        super().__init__()
        if room_scale <= 0 or layers < 1 or width < 1 or out_dim < 1:
            raise ValueError("room_scale, layers, width and out_dim must be positive")
        self.n_channels, self.room_scale = n_channels, float(room_scale)
        convs: list[nn.Module] = []
        for i in range(layers):
            convs += [nn.Conv1d(n_channels + 1 if i == 0 else width, width, kernel, stride=2, padding=kernel // 2)]
            convs += [nn.GELU()]
        self.convs = nn.Sequential(*convs)
        self.output = nn.Linear(2 * width, out_dim)

    def forward(self, states: torch.Tensor) -> torch.Tensor:
        """states (B, T, n_channels) in metres → (B, out_dim)."""
        if states.ndim != 3 or states.shape[2] != self.n_channels:
            raise ValueError(f"states must have shape (B, T, {self.n_channels}), got {tuple(states.shape)}")
        b, t, _ = states.shape
        clock = torch.linspace(0.0, 1.0, t, dtype=states.dtype, device=states.device).view(1, t, 1).expand(b, t, 1)
        h = torch.cat([states / self.room_scale, clock], dim=2).transpose(1, 2)  # (B, C + 1, T)
        h = self.convs(h)  # (B, width, T')
        return self.output(torch.cat([h.mean(dim=2), h.amax(dim=2)], dim=1))


class RobustnessHead(nn.Module):
    """g_ψ: concat(E_STL(φ) (B, stl_dim), E_traj(s) (B, traj_dim)) → r̂ (B,).

    A two-hidden-layer GELU MLP whose scalar output is squashed with tanh, so r̂ ∈ (-1, 1) like its
    target tanh(ρ / c); tanh keeps the sign, so sign(r̂) is the predicted satisfaction.
    """

    def __init__(self, stl_dim: int, traj_dim: int, width: int = 128) -> None:
        super().__init__()
        self.mlp = nn.Sequential(
            nn.Linear(stl_dim + traj_dim, width),
            nn.GELU(),
            nn.Linear(width, width),
            nn.GELU(),
            nn.Linear(width, 1),
        )

    def forward(self, stl: torch.Tensor, traj: torch.Tensor) -> torch.Tensor:
        """stl (B, stl_dim), traj (B, traj_dim) → r̂ (B,) in (-1, 1)."""
        return torch.tanh(self.mlp(torch.cat([stl, traj], dim=1)).squeeze(1))
