"""The post-training objectives, as pure functions of model outputs (unit-tested by hand).

* flow matching: the policy's own loss (:meth:`lvla.models.policy.Policy.forward`).
* smooth robust semantics: L = L_FM + λ_ρ · (−ρ̃(ŝ, φ)). Reconstruction of ŝ: the one-step denoised
  chunk â = x_t − t·v̂ (exact when v̂ is the true velocity ε − a, since x_t = tε + (1 − t)a), in
  metres, spliced into the demonstration's episode at its window (samples τ+1 .. τ+K replace the
  demonstrated ones); ρ̃ is the log-sum-exp smooth robustness of φ on that episode.
* trajectory-level IPO with the preferred-rollout anchor (Stage 2), see :func:`ipo_objective`.
"""

from __future__ import annotations

from collections.abc import Sequence

import torch

from lvla.stl.parser import parse
from lvla.stl.robustness import Evaluator
from lvla.stl.smooth import SmoothSemantics
from lvla.stl.syntax import Formula
from lvla.train.huber import huber


def one_step_actions(x_t: torch.Tensor, v: torch.Tensor, t: torch.Tensor) -> torch.Tensor:
    """â = x_t − t·v: the chunk the current velocity points at from (x_t, t); (B, K, D)."""
    return x_t - t[:, None, None] * v


def spliced_episodes(episodes: torch.Tensor, chunks: torch.Tensor, steps: Sequence[int]) -> torch.Tensor:
    """Episodes (B, E, 3) with chunk b (K, 3) written over samples steps[b]+1 .. steps[b]+K (clipped to E)."""
    out = []
    for episode, chunk, step in zip(episodes, chunks, steps, strict=True):
        end = min(int(step) + 1 + chunk.shape[0], episode.shape[0])
        used = end - int(step) - 1
        out.append(torch.cat([episode[: int(step) + 1], chunk[:used], episode[end:]]))
    return torch.stack(out)


def smooth_robustness_pairs(
    texts: Sequence[str], episodes: torch.Tensor, beta: float, signals: Sequence[str] = ("x", "y", "z")
) -> torch.Tensor:
    """ρ̃ of formula b on episode b, (B,): one pair per sample, not the full formulas × episodes grid."""
    semantics, values = SmoothSemantics(beta), []
    for text, episode in zip(texts, episodes, strict=True):
        columns = {name: episode[:, m : m + 1] for m, name in enumerate(signals)}
        values.append(Evaluator(columns, semantics).root(_tree(text, tuple(signals)))[0])
    return torch.stack(values)


_TREES: dict[tuple[str, tuple[str, ...]], Formula] = {}


def _tree(text: str, signals: tuple[str, ...]) -> Formula:
    key = (text, signals)
    if key not in _TREES:
        _TREES[key] = parse(text, signals)
    return _TREES[key]


def ipo_objective(
    cur_pos: torch.Tensor,
    cur_neg: torch.Tensor,
    ref_pos: torch.Tensor,
    ref_neg: torch.Tensor,
    beta: float,
    margin: float,
    delta: float,
    anchor_weight: float,
) -> tuple[torch.Tensor, dict[str, torch.Tensor]]:
    """L_pref = E_i[H_δ'(Δ_i − c) + λ A_i] from trajectory-level flow-matching losses ℓ̄ (P,) each.

    q^± = ℓ̄^±_ref − ℓ̄^±_cur (how much better than the reference the current policy fits each rollout),
    Δ_i = β(q⁺ − q⁻), A_i = [ℓ̄⁺_cur − sg(ℓ̄⁺_ref)]_+ (active only when the satisfying rollout got
    worse than under the reference). The reference losses carry no gradient.
    """
    ref_pos, ref_neg = ref_pos.detach(), ref_neg.detach()
    gap = beta * ((ref_pos - cur_pos) - (ref_neg - cur_neg))
    ipo = huber(gap - margin, torch.zeros_like(gap), delta)
    anchor = torch.relu(cur_pos - ref_pos)
    loss = (ipo + anchor_weight * anchor).mean()
    return loss, {
        "ipo": ipo.mean(),
        "anchor": anchor.mean(),
        "delta": gap.mean(),
        "delta_positive": (gap > 0).float().mean(),
    }
