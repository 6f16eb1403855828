"""One optimisation step of each post-training method: sample a batch, return (loss, logs, samples).

Every random draw (batch rows, flow noise ε, flow time, IPO windows) comes from the step's
``torch.Generator``, which the loop seeds and checkpoints, so a run is reproducible and a
resumed run continues the same stream.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial
from typing import Any

import numpy as np
import torch

from lvla.models.flow import noisy_actions, sample_time, velocity_target
from lvla.models.policy import Policy
from lvla.models.processor import Processor
from lvla.train.data import Demonstrations, pair_windows
from lvla.train.huber import huber
from lvla.train.losses import ipo_objective, one_step_actions, smooth_robustness_pairs, spliced_episodes
from lvla.train.settings import objective_settings, optimisation


@dataclass(frozen=True)
class ObjectiveConfig:
    """Batch sizes and the loss weights of the methods (an objective's own fields are None for the others)."""

    batch_size: int
    state_noise: float  # m: std of the displacement of observed positions in flow matching (recoveries)
    smooth_weight: float  # λ_ρ (smooth methods)
    smooth_beta: float | None  # inverse temperature of ρ̃
    ipo_beta: float | None  # β
    ipo_margin: float | None  # c
    ipo_delta: float | None  # δ'
    anchor_weight: float | None  # λ
    windows: int | None  # |W_i|
    pairs_per_step: int | None
    window_gap: float | None  # m: W_i only where ‖p⁻_τ − p⁺_τ‖ ≤ this (None: any flight step)
    noise_draws: int = 1  # flow draws (ε, t) per context in flow matching, on one prefix encoding
    window_horizon: int | None = None  # ours: W_i only at steps <= this (None: any flight step)
    shared_starts: int = 0  # ours: shared-start samples per D⁺ row in flow matching (the smooth objective: none)
    shared_weight: int = 1  # ours: how many times each shared-start sample enters the draw
    shared_gap: float | None = None  # ours: shared windows past the start where the rollouts are this close (m)
    shared_merge: int | None = None  # ours: actions over which a shared label merges onto its rollout's path
    reversed_windows: int = 0  # ours: IPO windows per pair judged in the violating rollout's context o⁻
    reversed_gap: float | None = None  # ours: m: reversed windows only where ‖p⁺_τ − p⁻_τ‖ ≤ this (None: window_gap)
    flight_weight: float = 0.0  # ours: weight of flow matching on the satisfying rollouts' whole flights in Stage 2
    spec_dropout: float = 0.0  # ours: share of flow-matching rows trained with φ left out (classifier-free guidance)
    formula_weight: float = 0.0  # ours: weight of the formula-swap IPO term in Stage 2 (:func:`formula_swap_loss`)
    swap_weight: float = 0.0  # ours: weight of the formula-swap margin in flow matching (:func:`swap_margin_loss`)
    swap_margin: float = 0.0  # ours: the margin m of that term, in flow-matching loss units

    @property
    def swaps_formulas(self) -> bool:
        """Whether a formula-swap term (ours) is on: the Stage-2 one or the flow-matching margin."""
        return bool(self.formula_weight or self.swap_weight)

    @property
    def windows_per_pair(self) -> int:
        """|W_i| in o⁺ plus the reversed windows in o⁻ (IPO)."""
        return (self.windows or 0) + self.reversed_windows

    @classmethod
    def from_params(cls, train: Any, name: str) -> ObjectiveConfig:
        """For method ``name``: its ``train.common`` values and its own ``train.objectives.<objective>`` section
        (the only one its stage depends on), each with its ``optim`` overrides, and its ``train.methods`` entry."""
        method = train.methods[name]
        common = optimisation(train.common, method)
        smooth = objective_settings(train.objectives.smooth, method) if method.objective == "smooth" else None
        beta = smooth.beta if smooth else None
        ipo = objective_settings(train.objectives.ipo, method) if method.objective == "ipo" else None
        fields = (
            (ipo.beta, ipo.margin, ipo.delta, ipo.anchor_weight, ipo.windows, ipo.pairs_per_step, ipo.window_gap)
            if ipo
            else (None,) * 7
        )
        fm = objective_settings(train.objectives.flow_matching, method) if method.objective == "flow_matching" else None
        draws = fm.noise_draws if fm else 1
        horizon = ipo.window_horizon if ipo else None
        reversed_windows = ipo.reversed_windows if ipo else 0
        reversed_gap = ipo.reversed_gap if ipo else None
        flight_weight = ipo.flight_weight if ipo else 0.0
        formula_weight = ipo.formula_weight if ipo else 0.0
        return cls(
            common.batch_size,
            common.state_noise,
            method.smooth_weight,
            beta,
            *fields,
            noise_draws=draws,
            window_horizon=horizon,
            shared_starts=fm.shared_starts if fm else 0,
            shared_weight=fm.shared_weight if fm else 1,
            shared_gap=fm.shared_gap if fm else None,
            shared_merge=fm.shared_merge if fm else None,
            reversed_windows=reversed_windows,
            reversed_gap=reversed_gap,
            flight_weight=flight_weight,
            spec_dropout=fm.spec_dropout if fm else 0.0,
            formula_weight=formula_weight,
            swap_weight=fm.swap_weight if fm else 0.0,
            swap_margin=fm.swap_margin if fm else 0.0,
        )


def _batch(
    processor: Processor,
    demos: Demonstrations,
    traj: np.ndarray,
    steps: np.ndarray,
    formulas: list[str] | None,
    device: torch.device,
    shift: np.ndarray | None = None,
    labels: np.ndarray | None = None,
    merge: int | None = None,
) -> dict[str, Any]:
    """The batch of (traj, step) samples; ``shift`` (B, 3) displaces each observed position (the chunk stays the
    demonstration's, so its offsets lead back to the demonstrated path: a recovery to learn). ``labels`` (B,): the
    trajectories whose chunks label the observations of ``traj`` (default: theirs), as offsets from the label's own
    p_τ ("fly as that rollout flew", the shared starts); with ``merge`` (ours) a label from another rollout closes
    its offset linearly over its first ``merge`` actions, so it ends on that rollout's own path."""
    batch = demos.observed(processor, traj, steps, formulas, shift)
    merge = None if labels is None else merge  # a rollout's own chunk starts at its context: nothing to merge
    label = traj if labels is None else labels
    start = origins(demos, label, steps)
    offset = None if merge is None else origins(demos, traj, steps) - start
    origin = start + (0.0 if shift is None else shift)
    batch["actions"] = label_actions(processor, demos, label, steps, origin, offset, merge)
    return _on(batch, device)


def _on(batch: dict[str, torch.Tensor], device: torch.device) -> dict[str, torch.Tensor]:
    return {k: v.to(device) for k, v in batch.items()}


def label_actions(
    processor: Processor,
    demos: Demonstrations,
    labels: Sequence[int],
    steps: np.ndarray,
    origin: np.ndarray,
    offset: np.ndarray | None = None,
    merge: int | None = None,
) -> torch.Tensor:
    """(B, K, 3) normalised: the chunks of the ``labels`` trajectories at ``steps`` as offsets from ``origin``
    (B, 3), the context's p_τ for IPO's a⁺ and a⁻ ("fly to where that rollout flew"); with ``merge`` each chunk
    first closes ``offset`` (B, 3) over its first ``merge`` actions (:func:`merged_chunks`)."""
    chunks = np.stack([demos.chunk_at(int(t), int(s)) for t, s in zip(labels, steps, strict=True)])
    if merge is not None:
        chunks = merged_chunks(chunks, offset, merge)
    return processor.normalizer.actions(chunks, origin)


def merged_chunks(chunks: np.ndarray, offset: np.ndarray, merge: int) -> np.ndarray:
    """(B, K, 3): a label rollout's chunks, still to be taken as offsets from its own start, for contexts ``offset``
    (B, 3) away (context − label start). Action k is moved by −min(1, (k + 1) / merge)·offset, so from the context's
    start the flight closes the offset linearly over ``merge`` actions and then runs on the labelling rollout's own
    path, whose later contexts the policy has seen (without it the flight runs beside that path all along)."""
    closed = np.minimum(1.0, np.arange(1, chunks.shape[1] + 1) / merge)
    return chunks - closed[None, :, None] * offset[:, None, :]


def _shift(s: ObjectiveConfig, rows: int, generator: torch.Generator) -> np.ndarray | None:
    """(rows, 3) position noise N(0, state_noise²) per axis, or None (no draw: the stream is unchanged)."""
    if not s.state_noise:
        return None
    return (torch.randn(rows, 3, generator=generator) * s.state_noise).double().numpy()


def origins(demos: Demonstrations, traj: np.ndarray, steps: np.ndarray) -> np.ndarray:
    """(B, 3): the positions p_τ the chunks are offsets from."""
    return np.stack([demos.position_at(int(t), int(s)) for t, s in zip(traj, steps, strict=True)])


def _noise(shape: tuple[int, ...], generator: torch.Generator) -> torch.Tensor:
    return torch.randn(shape, generator=generator)


def flow_matching_step(
    policy: Policy,
    processor: Processor,
    demos: Demonstrations,
    samples: np.ndarray,
    s: ObjectiveConfig,
    generator: torch.Generator,
    device: torch.device,
    swaps: dict[int, np.ndarray] | None = None,
):
    """Conditional flow matching on sampled (traj, step[, formula[, label traj]]) rows; with ``swap_weight``
    (ours) also the formula-swap margin (:func:`swap_margin_loss`), φ̃ drawn from ``swaps``."""
    rows = samples[torch.randint(len(samples), (s.batch_size,), generator=generator).numpy()]
    formulas = [demos.formulas[int(f)] for f in rows[:, 2]] if rows.shape[1] > 2 else None
    labels = rows[:, 3] if rows.shape[1] > 3 else None
    shift = _shift(s, len(rows), generator)
    batch = _batch(processor, demos, rows[:, 0], rows[:, 1], formulas, device, shift, labels, merge=s.shared_merge)
    if s.spec_dropout and policy.cfg.spec_input != "none":  # drawn only then: other runs keep their stream
        batch["spec_dropped"] = (torch.rand(len(rows), generator=generator) < s.spec_dropout).to(device)
    if s.swap_weight:
        return swap_margin_loss(policy, processor, demos, rows, batch, shift, s, generator, device, swaps or {})
    if s.noise_draws == 1:
        noise = _noise(tuple(batch["actions"].shape), generator).to(device)
        loss, logs = policy(batch, noise=noise, time=sample_time(len(rows), generator).to(device))
        return loss, logs, len(rows)
    m = s.noise_draws
    noise = _noise((len(rows) * m, *batch["actions"].shape[1:]), generator).to(device)
    per_sample = policy.flow_losses_drawn(batch, noise, sample_time(len(rows) * m, generator).to(device), m)
    loss = per_sample.mean()
    return loss, {"flow_matching_loss": float(loss.detach())}, len(rows)


def swap_margin_loss(
    policy: Policy,
    processor: Processor,
    demos: Demonstrations,
    rows: np.ndarray,
    batch: dict[str, Any],
    shift: np.ndarray | None,
    s: ObjectiveConfig,
    generator: torch.Generator,
    device: torch.device,
    swaps: dict[int, np.ndarray],
):
    """Ours: L_FM(a | o, φ) + λ_swap · [m − (ℓ(a | o, φ̃) − ℓ(a | o, φ))]_+, φ̃ a formula of the chunk's group that its
    rollout does not satisfy, under the same noise and time. In D⁺ the context o already decides the chunk a, so
    flow matching alone fits D⁺ without reading φ; the margin asks that a be fitted worse under a formula its
    rollout fails, which context and chunk, being the same on both sides, cannot supply: only φ can."""
    noise = _noise(tuple(batch["actions"].shape), generator).to(device)
    time = sample_time(len(rows), generator).to(device)
    chunk_of = rows[:, 3] if rows.shape[1] > 3 else rows[:, 0]  # the rollout whose chunk labels the row
    other = swapped_formulas(chunk_of, swaps, generator)
    keep = torch.tensor([f is not None for f in other], device=device)
    texts = [demos.formulas[int(f if f is not None else r)] for f, r in zip(other, rows[:, 2], strict=True)]
    swapped = _on(demos.prompt(processor, rows[:, 0], texts), device)
    (own,) = policy.flow_losses(batch, (batch["actions"],), noise, time)
    (fails,) = policy.flow_losses(batch | swapped, (batch["actions"],), noise, time)
    fm = own.mean()
    margin = torch.relu(s.swap_margin - (fails - own))
    term = margin[keep].mean() if bool(keep.any()) else fm * 0.0
    logs = {"flow_matching_loss": float(fm.detach()), "swap_margin": float(term.detach())}
    return fm + s.swap_weight * term, logs, 2 * len(rows)


def smooth_step(
    policy: Policy,
    processor: Processor,
    demos: Demonstrations,
    samples: np.ndarray,
    s: ObjectiveConfig,
    generator: torch.Generator,
    device: torch.device,
):
    """L_FM + λ_ρ·(−ρ̃(ŝ, φ)), ŝ the one-step denoised chunk spliced into the demonstration."""
    rows = samples[torch.randint(len(samples), (s.batch_size,), generator=generator).numpy()]
    formulas = [demos.formulas[int(f)] for f in rows[:, 2]]
    batch = _batch(processor, demos, rows[:, 0], rows[:, 1], formulas, device)
    actions = batch["actions"]
    noise, time = _noise(tuple(actions.shape), generator).to(device), sample_time(len(rows), generator).to(device)
    x_t = noisy_actions(actions, noise, time)
    v = policy.velocity(policy.encode_prefix(batch), x_t, time)
    fm = (v - velocity_target(actions, noise)).pow(2).mean()
    metres = processor.normalizer.positions(one_step_actions(x_t, v, time), origins(demos, rows[:, 0], rows[:, 1]))
    episodes = torch.as_tensor(
        np.stack([demos.episode(int(t)) for t in rows[:, 0]]), dtype=torch.float32, device=device
    )
    rho = smooth_robustness_pairs(formulas, spliced_episodes(episodes, metres, rows[:, 1]), s.smooth_beta)
    loss = fm + s.smooth_weight * (-rho.mean())
    return loss, {"flow_matching_loss": float(fm.detach()), "smooth_rho": float(rho.mean().detach())}, len(rows)


def trajectory_losses(
    policy: Policy,
    batch: dict[str, Any],
    a_pos: torch.Tensor,
    a_neg: torch.Tensor,
    noise: torch.Tensor,
    time: torch.Tensor,
    pairs: int,
    windows: int,
) -> tuple[torch.Tensor, torch.Tensor]:
    """(ℓ̄⁺, ℓ̄⁻) per pair (P,): the flow-matching losses of a⁺ and a⁻ averaged over each pair's windows, both in the
    contexts of ``batch`` (o⁺, or o⁻ in reversed windows), whose prefix is encoded once."""
    pos, neg = policy.flow_losses(batch, (a_pos, a_neg), noise, time)
    return pos.view(pairs, windows).mean(dim=1), neg.view(pairs, windows).mean(dim=1)


@dataclass(frozen=True)
class PairRows:
    """The windows of a draw of pairs: per window its context rollout and step, the pair's φ, p⁺ and p⁻."""

    contexts: np.ndarray
    steps: np.ndarray
    formulas: list[str]
    pos: list[int]
    neg: list[int]


def pair_rows(demos: Demonstrations, pairs: np.ndarray, s: ObjectiveConfig, generator: torch.Generator) -> PairRows:
    """Each pair's |W_i| windows in o⁺ and its ``reversed_windows`` (ours) in o⁻, in pair order."""
    contexts, steps, formulas, pos_traj, neg_traj = [], [], [], [], []
    for pos, neg, formula in pairs:
        pos, neg = int(pos), int(neg)
        # W_i: steps of the satisfying rollout's flight, where the two rollouts of a pair can still differ.
        near = demos.comparable_steps(pos, neg, s.window_gap, s.window_horizon)
        drawn = [(pos, step) for step in pair_windows(near, s.windows, generator)]
        if s.reversed_windows:
            gap = s.window_gap if s.reversed_gap is None else s.reversed_gap
            back = demos.comparable_steps(neg, pos, gap, s.window_horizon)
            drawn += [(neg, step) for step in pair_windows(back, s.reversed_windows, generator)]
        for context, step in drawn:
            contexts.append(context), steps.append(step), pos_traj.append(pos), neg_traj.append(neg)
            formulas.append(demos.formulas[int(formula)])
    return PairRows(np.array(contexts), np.array(steps), formulas, pos_traj, neg_traj)


def pair_batch(
    processor: Processor,
    demos: Demonstrations,
    pairs: np.ndarray,
    s: ObjectiveConfig,
    generator: torch.Generator,
    device: torch.device,
    rows: PairRows | None = None,
):
    """Contexts ξ_{i,τ} = (o_{i,τ}, l_i, φ_i), chunks a⁺ and a⁻, and one (γ_i, ε_i) per pair, windows repeated
    (the windows of ``rows`` where given, else drawn here by :func:`pair_rows`).

    o is o⁺ in the pair's |W_i| windows and o⁻ in its ``reversed_windows`` (ours). Both chunks are offsets from the
    context's own p_τ, so each is "fly to where that rollout flew". In o⁺ the context already favours a⁺ (it is
    that rollout's own chunk), so Stage 2 can widen the margin without reading φ; in o⁻ the context favours a⁻,
    and a pair (p⁻ ≻ p⁺ | ψ) of the same group asks the opposite there: only φ tells the two apart."""
    rows = pair_rows(demos, pairs, s, generator) if rows is None else rows
    batch = demos.observed(processor, rows.contexts, rows.steps, rows.formulas, None)
    origin = origins(demos, rows.contexts, rows.steps)  # both chunks from the context's own p_τ
    batch["actions"] = label_actions(processor, demos, rows.pos, rows.steps, origin)
    batch = _on(batch, device)
    a_neg = label_actions(processor, demos, rows.neg, rows.steps, origin).to(device)
    w = s.windows_per_pair
    eps = _noise((len(pairs), *batch["actions"].shape[1:]), generator).repeat_interleave(w, dim=0).to(device)
    gamma = sample_time(len(pairs), generator).repeat_interleave(w).to(device)
    return batch, batch["actions"], a_neg, eps, gamma


def swapped_formulas(
    rollouts: np.ndarray, swaps: dict[int, np.ndarray], generator: torch.Generator
) -> list[int | None]:
    """Per rollout id, one formula φ̃ of ``swaps`` (:func:`lvla.train.data.formula_swaps`) drawn uniformly, None
    where the rollout has none."""
    out: list[int | None] = []
    for rollout in rollouts:
        options = swaps.get(int(rollout))
        if options is None:
            out.append(None)
            continue
        out.append(int(options[int(torch.randint(len(options), (1,), generator=generator))]))
    return out


def formula_swap_loss(
    policy: Policy,
    reference: Policy,
    processor: Processor,
    demos: Demonstrations,
    rows: PairRows,
    batch: dict[str, Any],
    swapped: list[int | None],
    a_pos: torch.Tensor,
    eps: torch.Tensor,
    gamma: torch.Tensor,
    cur_pos: torch.Tensor,
    ref_pos: torch.Tensor,
    s: ObjectiveConfig,
    device: torch.device,
) -> torch.Tensor:
    """Ours: IPO on the same context and chunk under two formulas, (a⁺ | o, φ) ≻ (a⁺ | o, φ̃), φ̃ one that p⁺
    violates. A pair (p⁺ ≻ p⁻ | φ) can be won by the context alone (o⁺ favours its own chunk a⁺); here context,
    chunk, noise and time are shared, so only φ can make the margin, on every window rather than at the few steps
    where φ alone decides the demonstrated chunk. Pairs whose p⁺ violates no formula of P are left out. ``batch``
    is the pairs' own (:func:`pair_batch`); only its formula entries are swapped."""
    w = s.windows_per_pair
    keep = torch.tensor([f is not None for f in swapped], device=device)
    if not bool(keep.any()):
        return cur_pos.sum() * 0.0
    other = [demos.formulas[f if f is not None else 0] for f in swapped for _ in range(w)]
    batch = batch | _on(demos.prompt(processor, rows.contexts, other), device)
    (cur_swap,) = policy.flow_losses(batch, (a_pos,), eps, gamma)
    with torch.no_grad():
        (ref_swap,) = reference.flow_losses(batch, (a_pos,), eps, gamma)
    cur_swap, ref_swap = cur_swap.view(-1, w).mean(dim=1), ref_swap.view(-1, w).mean(dim=1)
    gap = s.ipo_beta * ((ref_pos.detach() - cur_pos) - (ref_swap - cur_swap))
    terms = huber(gap - s.ipo_margin, torch.zeros_like(gap), s.ipo_delta)
    return terms[keep].mean()


def ipo_step(
    policy: Policy,
    reference: Policy,
    processor: Processor,
    demos: Demonstrations,
    pairs: np.ndarray,
    s: ObjectiveConfig,
    generator: torch.Generator,
    device: torch.device,
    swaps: dict[int, np.ndarray] | None = None,
):
    """Trajectory-level IPO with the preferred-rollout anchor on ``pairs_per_step`` sampled pairs; with
    ``formula_weight`` (ours) also the formula-swap term, φ̃ drawn from ``swaps``
    (:func:`lvla.train.data.formula_swaps`)."""
    picked = pairs[torch.randint(len(pairs), (s.pairs_per_step,), generator=generator).numpy()]
    rows = pair_rows(demos, picked, s, generator)
    batch, a_pos, a_neg, eps, gamma = pair_batch(processor, demos, picked, s, generator, device, rows)
    p, w = len(picked), s.windows_per_pair
    cur_pos, cur_neg = trajectory_losses(policy, batch, a_pos, a_neg, eps, gamma, p, w)
    with torch.no_grad():
        ref_pos, ref_neg = trajectory_losses(reference, batch, a_pos, a_neg, eps, gamma, p, w)
    loss, terms = ipo_objective(
        cur_pos, cur_neg, ref_pos, ref_neg, s.ipo_beta, s.ipo_margin, s.ipo_delta, s.anchor_weight
    )
    logs = {k: float(v.detach()) for k, v in terms.items()} | {"flow_matching_loss": float(cur_pos.mean().detach())}
    samples = 2 * p * w
    if s.formula_weight:
        swapped = swapped_formulas(picked[:, 0], swaps or {}, generator)  # one φ̃ per pair, from its p⁺
        swap = formula_swap_loss(
            policy, reference, processor, demos, rows, batch, swapped, a_pos, eps, gamma, cur_pos, ref_pos, s, device
        )
        loss, logs, samples = (
            loss + s.formula_weight * swap,
            logs | {"formula_swap": float(swap.detach())},
            samples + p * w,
        )
    if not s.flight_weight:
        return loss, logs, samples
    flight = flight_loss(policy, processor, demos, picked, s, generator, device)
    return loss + s.flight_weight * flight, logs | {"flight_loss": float(flight.detach())}, samples + p * w


def flight_loss(
    policy: Policy,
    processor: Processor,
    demos: Demonstrations,
    pairs: np.ndarray,
    s: ObjectiveConfig,
    generator: torch.Generator,
    device: torch.device,
) -> torch.Tensor:
    """Ours: flow matching on each pair's satisfying rollout under its φ, at ``windows_per_pair`` steps drawn over
    its whole flight. The anchor guards a⁺ only in the pair's windows; this keeps the rest of the flight while IPO
    (with reversed windows, far from the reference) moves the policy."""
    traj, steps, formulas = [], [], []
    for pos, _, formula in pairs:
        flight = demos.flight_steps_of(int(pos))
        for i in torch.randint(len(flight), (s.windows_per_pair,), generator=generator).tolist():
            traj.append(int(pos)), steps.append(flight[i]), formulas.append(demos.formulas[int(formula)])
    shift = _shift(s, len(traj), generator)
    batch = _batch(processor, demos, np.array(traj), np.array(steps), formulas, device, shift)
    noise = _noise(tuple(batch["actions"].shape), generator).to(device)
    loss, _ = policy(batch, noise=noise, time=sample_time(len(traj), generator).to(device))
    return loss


@torch.no_grad()
def preference_fractions(
    policy: Policy,
    reference: Policy,
    processor: Processor,
    demos: Demonstrations,
    pairs: np.ndarray,
    s: ObjectiveConfig,
    seed: int,
    device: torch.device,
) -> dict[str, float]:
    """On ``pairs``, under fixed windows and noise (the same draws for every call with this seed):

    * ``delta_positive``: fraction with Δ_i > 0 (the current policy moved towards p⁺ relative to the reference);
    * ``prefers_satisfying`` / ``reference_prefers_satisfying``: fraction with ℓ̄⁺ < ℓ̄⁻, the policy (or the
      reference) fitting the satisfying rollout better than the violating one. Before Stage 2 the current
      policy is the reference, so Δ is 0 and the two preference fractions agree.
    """
    if len(pairs) == 0:
        return {}
    generator = torch.Generator().manual_seed(seed)
    gaps, cur, ref = [], [], []
    for start in range(0, len(pairs), s.pairs_per_step):
        chunk = pairs[start : start + s.pairs_per_step]
        batch, a_pos, a_neg, eps, gamma = pair_batch(processor, demos, chunk, s, generator, device)
        cp, cn = trajectory_losses(policy, batch, a_pos, a_neg, eps, gamma, len(chunk), s.windows_per_pair)
        rp, rn = trajectory_losses(reference, batch, a_pos, a_neg, eps, gamma, len(chunk), s.windows_per_pair)
        gaps.append(s.ipo_beta * ((rp - cp) - (rn - cn)) > 0)
        cur.append(cp < cn)
        ref.append(rp < rn)
    frac = lambda xs: float(torch.cat(xs).float().mean())  # noqa: E731
    return {"delta_positive": frac(gaps), "prefers_satisfying": frac(cur), "reference_prefers_satisfying": frac(ref)}


def step_for(
    objective: str,
    policy: Policy,
    reference: Policy | None,
    processor: Processor,
    demos: Demonstrations,
    data: np.ndarray,
    s: ObjectiveConfig,
    device: torch.device,
    swaps: dict[int, np.ndarray] | None = None,
) -> Callable:
    """The loop's step function of ``objective`` on ``data``: samples (traj, step[, formula]) or pairs for IPO;
    ``swaps`` the formulas φ̃ of the formula-swap terms (ours), where ``s`` has one on."""
    if objective == "ipo":
        return partial(ipo_step, policy, reference, processor, demos, data, s, device=device, swaps=swaps)
    if objective == "smooth":
        return partial(smooth_step, policy, processor, demos, data, s, device=device)
    return partial(flow_matching_step, policy, processor, demos, data, s, device=device, swaps=swaps)
