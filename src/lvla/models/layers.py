"""Building blocks of the policy: norms, LoRA linear layers, the prefix/action-expert joint attention layer.

The joint layer follows π0: one attention over the sequence [prefix ; action expert tokens] with
separate weights per token type and a block mask, so prefix tokens attend only to the prefix
(bidirectionally) and expert tokens attend to the prefix and to each other. Because the prefix
never reads expert tokens, its keys and values can be computed once per observation and reused by
every denoising step (:meth:`JointLayer.prefix_step` then :meth:`JointLayer.expert_step`).
"""

from __future__ import annotations

import math

import torch
import torch.nn.functional as F  # noqa: N812
from torch import nn


class RMSNorm(nn.Module):
    """x / rms(x) * g."""

    def __init__(self, width: int, eps: float = 1e-6) -> None:
        super().__init__()
        self.weight = nn.Parameter(torch.ones(width))
        self.eps = eps

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return x * torch.rsqrt(x.pow(2).mean(-1, keepdim=True) + self.eps) * self.weight


class AdaRMSNorm(nn.Module):
    """RMSNorm whose scale and shift come from a condition (the flow time), as π0.5's adaRMS.

    The modulation starts at zero, so an untrained layer is a plain RMSNorm.
    """

    def __init__(self, width: int, cond_width: int) -> None:
        super().__init__()
        self.norm = RMSNorm(width)
        self.modulation = nn.Linear(cond_width, 2 * width)
        nn.init.zeros_(self.modulation.weight)
        nn.init.zeros_(self.modulation.bias)

    def forward(self, x: torch.Tensor, cond: torch.Tensor) -> torch.Tensor:
        """x (B, N, W), cond (B, C)."""
        scale, shift = self.modulation(cond).unsqueeze(1).chunk(2, dim=-1)
        return self.norm(x) * (1 + scale) + shift


class LoRALinear(nn.Module):
    """y = W x + b + (α / r) B A x. With rank 0 this is a plain linear layer.

    B starts at zero, so adding adapters to a trained layer leaves its output unchanged; the
    training code freezes W and b when the rank is positive (:func:`lvla.models.policy.set_trainable`).
    """

    def __init__(self, d_in: int, d_out: int, rank: int = 0, alpha: float = 1.0) -> None:
        super().__init__()
        self.base = nn.Linear(d_in, d_out)
        self.rank = rank
        if rank > 0:
            self.lora_a = nn.Parameter(torch.empty(rank, d_in))
            self.lora_b = nn.Parameter(torch.zeros(d_out, rank))
            nn.init.kaiming_uniform_(self.lora_a, a=math.sqrt(5))
            self.scale = alpha / rank

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        y = self.base(x)
        if self.rank > 0:
            y = y + (x @ self.lora_a.T @ self.lora_b.T) * self.scale
        return y


def sinusoidal(t: torch.Tensor, width: int, max_period: float = 1000.0) -> torch.Tensor:
    """Sinusoidal embedding (B, width) of scalars t (B,) in [0, 1]."""
    half = width // 2
    freqs = torch.exp(-math.log(max_period) * torch.arange(half, dtype=torch.float32, device=t.device) / half)
    angles = t[:, None].float() * 1000.0 * freqs[None]
    return torch.cat([torch.sin(angles), torch.cos(angles)], dim=-1)


class _Stream(nn.Module):
    """The weights of one token type in one layer: attention projections and an MLP."""

    def __init__(
        self, width: int, heads: int, head_dim: int, mlp_ratio: int, rank: int, alpha: float, cond_width: int | None
    ) -> None:
        super().__init__()
        inner = heads * head_dim
        self.qkv = LoRALinear(width, 3 * inner, rank, alpha)
        self.out = LoRALinear(inner, width, rank, alpha)
        self.up = LoRALinear(width, mlp_ratio * width, rank, alpha)
        self.down = LoRALinear(mlp_ratio * width, width, rank, alpha)
        adaptive = cond_width is not None
        self.norm1 = AdaRMSNorm(width, cond_width) if adaptive else RMSNorm(width)
        self.norm2 = AdaRMSNorm(width, cond_width) if adaptive else RMSNorm(width)
        self.heads, self.head_dim = heads, head_dim

    def normed(self, norm: nn.Module, x: torch.Tensor, cond: torch.Tensor | None) -> torch.Tensor:
        return norm(x, cond) if isinstance(norm, AdaRMSNorm) else norm(x)

    def project(self, x: torch.Tensor, cond: torch.Tensor | None) -> tuple[torch.Tensor, ...]:
        """q, k, v of shape (B, heads, N, head_dim)."""
        b, n, _ = x.shape
        qkv = self.qkv(self.normed(self.norm1, x, cond)).view(b, n, 3, self.heads, self.head_dim)
        return tuple(qkv.permute(2, 0, 3, 1, 4))

    def finish(self, x: torch.Tensor, attended: torch.Tensor, cond: torch.Tensor | None) -> torch.Tensor:
        """Residual attention output, then the residual MLP."""
        b, _, n, _ = attended.shape
        x = x + self.out(attended.transpose(1, 2).reshape(b, n, -1))
        return x + self.down(F.gelu(self.up(self.normed(self.norm2, x, cond))))


class JointLayer(nn.Module):
    """One layer of the prefix transformer and the action expert, sharing one block-masked attention."""

    def __init__(
        self,
        prefix_width: int,
        expert_width: int,
        heads: int,
        head_dim: int,
        mlp_ratio: int,
        prefix_rank: int,
        prefix_alpha: float,
        expert_rank: int,
        expert_alpha: float,
    ) -> None:
        super().__init__()
        self.prefix = _Stream(prefix_width, heads, head_dim, mlp_ratio, prefix_rank, prefix_alpha, None)
        self.expert = _Stream(expert_width, heads, head_dim, mlp_ratio, expert_rank, expert_alpha, expert_width)

    def prefix_step(self, p: torch.Tensor, p_mask: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Prefix tokens (B, P, W) -> (new prefix tokens, k, v); ``p_mask`` (B, P) marks real tokens."""
        q, k, v = self.prefix.project(p, None)
        attended = F.scaled_dot_product_attention(q, k, v, attn_mask=p_mask[:, None, None, :])
        return self.prefix.finish(p, attended, None), k, v

    def expert_step(
        self,
        a: torch.Tensor,
        cond: torch.Tensor,
        k_prefix: torch.Tensor,
        v_prefix: torch.Tensor,
        p_mask: torch.Tensor,
        a_mask: torch.Tensor | None = None,
    ) -> torch.Tensor:
        """Expert tokens (B, A, W') attend to the prefix keys/values and to each other (those ``a_mask`` (B, A)
        marks real; default all)."""
        q, k, v = self.expert.project(a, cond)
        keys, values = torch.cat([k_prefix, k], dim=2), torch.cat([v_prefix, v], dim=2)
        own = torch.ones(a.shape[:2], dtype=torch.bool, device=a.device) if a_mask is None else a_mask
        mask = torch.cat([p_mask, own], dim=1)
        attended = F.scaled_dot_product_attention(q, keys, values, attn_mask=mask[:, None, None, :])
        return self.expert.finish(a, attended, cond)


def block_mask(prefix_mask: torch.Tensor, n_expert: int) -> torch.Tensor:
    """The joint attention's (B, P+A, P+A) boolean mask: row i may attend to column j.

    Prefix rows see real prefix columns only; expert rows see real prefix columns and every expert column.
    """
    b, p = prefix_mask.shape
    total = p + n_expert
    device = prefix_mask.device
    real = torch.cat([prefix_mask, torch.ones(b, n_expert, dtype=torch.bool, device=device)], dim=1)
    cols = real[:, None, :].expand(b, total, total)
    rows_prefix = torch.arange(total, device=device)[:, None] < p
    cols_expert = torch.arange(total, device=device)[None, :] >= p
    return cols & ~(rows_prefix & cols_expert)[None]
