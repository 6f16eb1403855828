"""A small π0.5-shaped flow-matching VLA with an STL conditioning pathway.

Prefix (bidirectional): patch tokens of the egocentric and room-view frames, instruction tokens
(with the formula's text appended in the ``text`` variant), a state token when ``use_state``,
then the N_spec specification tokens Z_φ = reshape(W_p E_STL(φ) + b_p) in the ``graph`` variant
at the ``prefix`` location. The action expert (separate weights, adaRMS time conditioning)
denoises a K-step chunk of actions, attending to the prefix, which never attends to it; at the
``action_expert`` location the spec tokens join the expert's tokens instead. The chunk it models is
normalised offsets a_k − p_τ from the drone's position at the query (:mod:`lvla.models.processor`);
the executed actions are the absolute positions those offsets decode to.

Inputs and outputs are normalised (see :mod:`lvla.models.processor`, which lives beside the
model); actions are (B, K, 3). Contract as LeRobot / openpi:
``forward(batch, reduction="mean"|"none", noise=None, time=None) -> (loss, logs)`` and
``sample_actions(batch) -> (B, K, 3)``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields
from functools import partial
from typing import Any

import torch
from torch import nn

from lvla.models.flow import euler, noisy_actions, sample_time, velocity_target
from lvla.models.layers import JointLayer, LoRALinear, sinusoidal
from lvla.models.scene import BOX_DIM, MAX_MENTIONS
from lvla.models.stl_encoder import EncoderConfig, STLEncoder
from lvla.models.tokenizer import SEP
from lvla.models.vision import PatchEncoder

ACTION_DIM = 3
SPEC_MODULES = ("stl_encoder", "spec_projection")  # the STL pathway: fresh when loading an STL-blind base


@dataclass(frozen=True)
class PolicyConfig:
    """Every size and variant switch of the policy (params section ``policy``, built by :meth:`from_params`)."""

    resolution: int  # camera frames (px)
    width: int  # prefix transformer width
    expert_width: int  # action expert width
    layers: int  # joint layers (prefix and expert have the same depth, as in π0)
    heads: int
    head_dim: int
    mlp_ratio: int
    chunk: int  # K: actions per query (the paper executes 40 at 10 Hz)
    actions_per_token: int  # consecutive actions one expert token denoises (ours: 1 is π0's one token per action)
    inference_steps: int  # Euler steps from t = 1 to 0
    use_state: bool  # a state token in the prefix
    use_time: bool  # the episode time is part of the state (the task's progress, and STL's clock)
    scene_input: str  # referenced | assets: a token per asset of the scene description (lvla.models.scene) | none
    spec_input: str  # graph | text | none (STL-blind)
    spec_location: str  # prefix | action_expert
    n_spec: int  # N_spec specification tokens
    max_instruction_tokens: int
    max_formula_tokens: int  # extra text tokens in the text variant
    lora_prefix_rank: int  # 0: full fine-tuning of the prefix transformer
    lora_prefix_alpha: float
    lora_expert_rank: int  # 0: full fine-tuning of the action expert
    lora_expert_alpha: float
    encoder: EncoderConfig
    vocab_size: int = 128  # token embedding rows: an architecture constant the tokenizer must fit (not a param)

    @classmethod
    def from_params(cls, policy: Any, architecture: Any, resolution: int, n_signals: int) -> PolicyConfig:
        """From the ``policy`` and ``encoder.architecture`` sections, ``render.resolution`` and len(``stl.signals``)."""
        names = [f.name for f in fields(cls) if f.name not in ("resolution", "encoder", "vocab_size")]
        return cls(
            resolution=resolution,
            encoder=EncoderConfig.from_params(architecture, n_signals),
            **{n: getattr(policy, n) for n in names},
        )

    def __post_init__(self) -> None:
        if self.spec_input not in ("graph", "text", "none"):
            raise ValueError(f"spec_input must be graph, text or none, got {self.spec_input!r}")
        if self.spec_location not in ("prefix", "action_expert"):
            raise ValueError(f"spec_location must be prefix or action_expert, got {self.spec_location!r}")
        if self.scene_input not in ("referenced", "assets", "none"):
            raise ValueError(f"scene_input must be referenced, assets or none, got {self.scene_input!r}")
        if self.actions_per_token < 1 or self.chunk % self.actions_per_token:
            raise ValueError(f"actions_per_token must divide the chunk of {self.chunk}, got {self.actions_per_token}")

    @property
    def action_tokens(self) -> int:
        """Expert tokens per chunk: K / actions_per_token."""
        return self.chunk // self.actions_per_token

    @property
    def state_dim(self) -> int:
        """x, y, z, sin ψ, cos ψ, vx, vy, vz (and the time t in seconds with ``use_time``)."""
        return 8 + int(self.use_time)

    @property
    def text_tokens(self) -> int:
        return self.max_instruction_tokens + (self.max_formula_tokens if self.spec_input == "text" else 0)


class Policy(nn.Module):
    """π_θ(a_chunk | o, l, φ)."""

    def __init__(self, cfg: PolicyConfig) -> None:
        super().__init__()
        self.cfg = cfg
        self.vision = PatchEncoder(cfg.resolution, cfg.width)
        self.token_embedding = nn.Embedding(cfg.vocab_size, cfg.width)
        self.text_position = nn.Parameter(torch.randn(1, cfg.text_tokens, cfg.width) * 0.02)
        self.state_projection = nn.Linear(cfg.state_dim, cfg.width) if cfg.use_state else None
        if cfg.scene_input != "none":
            self.scene_projection = nn.Linear(BOX_DIM, cfg.width)
            self.scene_type = nn.Parameter(torch.randn(1, 1, cfg.width) * 0.02)
        if cfg.scene_input == "referenced":
            self.scene_mention = nn.Embedding(MAX_MENTIONS + 1, cfg.width)
        if cfg.spec_input == "graph":
            spec_width = cfg.width if cfg.spec_location == "prefix" else cfg.expert_width
            self.stl_encoder = STLEncoder(cfg.encoder)
            self.spec_projection = nn.Linear(cfg.encoder.out_dim, cfg.n_spec * spec_width)
        # An expert token carries actions_per_token consecutive actions: the expert's cost falls with its token
        # count, which dominates sampling (every Euler step reruns the expert, the prefix runs once).
        group = cfg.actions_per_token * ACTION_DIM
        self.action_in = nn.Linear(group, cfg.expert_width)
        self.action_position = nn.Parameter(torch.randn(1, cfg.action_tokens, cfg.expert_width) * 0.02)
        self.time_mlp = nn.Sequential(
            nn.Linear(cfg.expert_width, cfg.expert_width), nn.SiLU(), nn.Linear(cfg.expert_width, cfg.expert_width)
        )
        self.layers = nn.ModuleList(
            JointLayer(
                cfg.width,
                cfg.expert_width,
                cfg.heads,
                cfg.head_dim,
                cfg.mlp_ratio,
                cfg.lora_prefix_rank,
                cfg.lora_prefix_alpha,
                cfg.lora_expert_rank,
                cfg.lora_expert_alpha,
            )
            for _ in range(cfg.layers)
        )
        self.action_out = nn.Linear(cfg.expert_width, group)

    # -- conditioning -----------------------------------------------------------------------------
    def spec_tokens(self, batch: dict[str, Any]) -> torch.Tensor | None:
        """Z_φ (B, N_spec, width) in the graph variant, else None."""
        if self.cfg.spec_input != "graph":
            return None
        embedding = self.stl_encoder(batch["spec_graph"])
        return self.spec_projection(embedding).view(embedding.shape[0], self.cfg.n_spec, -1)

    def scene_tokens(self, batch: dict[str, Any]) -> torch.Tensor:
        """One token per asset (B, N, width): its colour and kind word embeddings, its box, a type embedding."""
        words = self.token_embedding(batch["scene_words"]).sum(dim=2)
        tokens = words + self.scene_projection(batch["scene_boxes"]) + self.scene_type
        if self.cfg.scene_input == "referenced":
            tokens = tokens + self.scene_mention(batch["scene_mentions"])
        return tokens

    def reads_spec(self, batch: dict[str, Any], blind: bool = False) -> torch.Tensor | None:
        """(B,) the rows whose φ the policy reads, or None for every row: none when ``blind``, else all but
        ``batch["spec_dropped"]`` (classifier-free guidance's training rows with φ left out)."""
        if blind:
            return torch.zeros(batch["text_ids"].shape[0], dtype=torch.bool, device=batch["text_ids"].device)
        dropped = batch.get("spec_dropped")
        return None if dropped is None else ~dropped

    def prefix(
        self, batch: dict[str, Any], spec: torch.Tensor | None, reads: torch.Tensor | None = None
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Prefix tokens (B, P, width) and their mask (B, P) of real tokens. A row not in ``reads`` (B,) has φ
        masked out: its Z_φ tokens, or in the ``text`` variant the formula's tokens from ``<sep>`` on; a masked
        token is one no other token attends to, so the row is exactly the STL-blind prefix."""
        text = self.token_embedding(batch["text_ids"]) + self.text_position[:, : batch["text_ids"].shape[1]]
        text_mask = batch["text_mask"]
        if reads is not None and self.cfg.spec_input == "text":
            text_mask = text_mask & (reads[:, None] | (torch.cumsum(batch["text_ids"] == SEP, dim=1) == 0))
        parts = [
            (self.vision(batch["ego"], 0), None),
            (self.vision(batch["room"], 1), None),
            (text, text_mask),
        ]
        if self.cfg.scene_input != "none":
            parts.append((self.scene_tokens(batch), batch["scene_mask"]))
        if self.state_projection is not None:
            parts.append((self.state_projection(batch["state"])[:, None], None))
        if spec is not None and self.cfg.spec_location == "prefix":
            parts.append((spec, None if reads is None else reads[:, None].expand(spec.shape[:2])))
        tokens = torch.cat([t for t, _ in parts], dim=1)
        masks = [torch.ones(t.shape[:2], dtype=torch.bool, device=t.device) if m is None else m for t, m in parts]
        return tokens, torch.cat(masks, dim=1)

    def encode_prefix(self, batch: dict[str, Any], blind: bool = False) -> dict[str, Any]:
        """Everything the denoiser needs from an observation: per-layer prefix keys/values and mask. ``blind``
        masks φ out of every row (its Z_φ tokens or formula text, :meth:`prefix`): the STL-blind conditional
        v(x_t, t | o, l) that classifier-free guidance sets the formula's against (:meth:`sample_actions`)."""
        spec = self.spec_tokens(batch)
        reads = self.reads_spec(batch, blind)
        p, mask = self.prefix(batch, spec, reads)
        kv = []
        for layer in self.layers:
            p, k, v = layer.prefix_step(p, mask)
            kv.append((k, v))
        expert_spec = spec if self.cfg.spec_location == "action_expert" else None
        expert_mask = None
        if expert_spec is not None and reads is not None:
            expert_mask = reads[:, None].expand(expert_spec.shape[:2])
        return {"kv": kv, "mask": mask, "expert_spec": expert_spec, "expert_mask": expert_mask}

    # -- denoiser ---------------------------------------------------------------------------------
    def velocity(self, cache: dict[str, Any], x_t: torch.Tensor, t: torch.Tensor) -> torch.Tensor:
        """v_θ(x_t, t | o, l, φ): (B, K, 3)."""
        b, n = x_t.shape[0], self.cfg.action_tokens
        a = self.action_in(x_t.reshape(b, n, -1)) + self.action_position
        extra, own_mask = cache["expert_spec"], None
        if extra is not None:
            a = torch.cat([extra, a], dim=1)
            if cache["expert_mask"] is not None:  # rows with φ left out: their spec tokens are masked
                own_mask = torch.cat([cache["expert_mask"], torch.ones(b, n, dtype=torch.bool, device=a.device)], 1)
        cond = self.time_mlp(sinusoidal(t, self.cfg.expert_width))
        for layer, (k, v) in zip(self.layers, cache["kv"], strict=True):
            a = layer.expert_step(a, cond, k, v, cache["mask"], own_mask)
        return self.action_out(a[:, -n:]).reshape(b, self.cfg.chunk, ACTION_DIM)

    def forward(
        self,
        batch: dict[str, Any],
        reduction: str = "mean",
        noise: torch.Tensor | None = None,
        time: torch.Tensor | None = None,
    ) -> tuple[torch.Tensor, dict[str, float]]:
        """Flow-matching loss on ``batch["actions"]`` (B, K, 3); per sample (B,) with reduction="none"."""
        actions = batch["actions"]
        noise = torch.randn_like(actions) if noise is None else noise
        time = sample_time(actions.shape[0], device=actions.device) if time is None else time
        (per_sample,) = self.flow_losses(batch, (actions,), noise, time)
        loss = per_sample.mean() if reduction == "mean" else per_sample
        return loss, {"flow_matching_loss": float(per_sample.mean().detach())}

    def flow_losses(
        self, batch: dict[str, Any], chunks: Sequence[torch.Tensor], noise: torch.Tensor, time: torch.Tensor
    ) -> list[torch.Tensor]:
        """Per-sample flow-matching losses (B,) of each of ``chunks`` (B, K, 3) in the same contexts, noise and
        times: the prefix is encoded once for all of them (IPO scores a⁺ and a⁻ in one context o⁺)."""
        cache = self.encode_prefix(batch)
        out = []
        for actions in chunks:
            v = self.velocity(cache, noisy_actions(actions, noise, time), time)
            out.append((v - velocity_target(actions, noise)).pow(2).mean(dim=(1, 2)))
        return out

    def flow_losses_drawn(
        self, batch: dict[str, Any], noise: torch.Tensor, time: torch.Tensor, draws: int
    ) -> torch.Tensor:
        """Per-draw flow-matching losses (B · draws,) of ``batch["actions"]`` (B, K, 3) under ``draws`` flow draws
        per context, row b · draws + j the j-th draw of context b; the prefix is encoded once per context and its
        keys and values repeated for the expert, so a draw costs only the expert's forward and backward."""
        cache = self.encode_prefix(batch)
        repeat = partial(torch.repeat_interleave, repeats=draws, dim=0)
        drawn = {
            "kv": [(repeat(k), repeat(v)) for k, v in cache["kv"]],
            "mask": repeat(cache["mask"]),
            "expert_spec": None if cache["expert_spec"] is None else repeat(cache["expert_spec"]),
            "expert_mask": None if cache["expert_mask"] is None else repeat(cache["expert_mask"]),
        }
        actions = repeat(batch["actions"])
        v = self.velocity(drawn, noisy_actions(actions, noise, time), time)
        return (v - velocity_target(actions, noise)).pow(2).mean(dim=(1, 2))

    @torch.no_grad()
    def sample_actions(
        self, batch: dict[str, Any], noise: torch.Tensor | None = None, guidance: float = 1.0
    ) -> torch.Tensor:
        """Chunks (B, K, 3) by Euler integration from noise, the prefix encoded once.

        ``guidance`` w (ours; 1: the paper) integrates classifier-free guidance's v_∅ + w (v_φ − v_∅), v_∅ the
        velocity with φ left out (:meth:`encode_prefix`), which training learns on the rows it drops φ from
        (``batch["spec_dropped"]``, the objectives' ``spec_dropout``): w > 1 moves each step further in the
        direction the formula moves it, at the cost of a second prefix and expert pass. An STL-blind policy
        ignores it.
        """
        cache = self.encode_prefix(batch)
        b = batch["ego"].shape[0]
        noise = torch.randn(b, self.cfg.chunk, ACTION_DIM, device=batch["ego"].device) if noise is None else noise
        if guidance == 1.0 or self.cfg.spec_input == "none":
            return euler(lambda x, t: self.velocity(cache, x, t), noise, self.cfg.inference_steps)
        blind = self.encode_prefix(batch, blind=True)

        def guided(x: torch.Tensor, t: torch.Tensor) -> torch.Tensor:
            v_blind = self.velocity(blind, x, t)
            return v_blind + guidance * (self.velocity(cache, x, t) - v_blind)

        return euler(guided, noise, self.cfg.inference_steps)


def set_trainable(policy: Policy) -> int:
    """LoRA: freeze the base weights of adapted layers; everything else trains. Returns trainable parameters."""
    for module in policy.modules():
        if isinstance(module, LoRALinear):
            for p in module.base.parameters():
                p.requires_grad_(module.rank == 0)
    return sum(p.numel() for p in policy.parameters() if p.requires_grad)


def parameter_count(policy: Policy) -> int:
    return sum(p.numel() for p in policy.parameters())
