"""The compared methods and their ablations, and how each one's policy is initialised.

* ``base``: STL-blind (spec input none), trained from scratch on all demonstrations D by flow matching
  (our stand-in for the paper's π0.5 fine-tuned on D); it fits the normalisation every method inherits.
  It trains all weights (LoRA ranks apply to post-training only: adapters on random weights are moot).
* STL-SFT family (``stl_sft``, ``sft_random_encoder``, ``prompt_sft``, ``action_expert_sft``): from
  ``base``, with the pre-trained STL encoder (or a random one, or the formula as text), a fresh spec
  projection, flow matching on D⁺; encoder and policy are trained jointly.
* smooth robust semantics (``smooth_1x``, ``smooth_2x``): as STL-SFT plus λ_ρ · (−ρ̃).
* Stage 2 (``logic_vla``, ``prompt_logic_vla``, ``action_expert_logic_vla``): from the matching SFT
  method, trajectory-level IPO with the preferred-rollout anchor against a frozen copy of it.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import Any

import torch
from torch import nn

from lvla.errors import ArtifactError, CheckpointMismatch
from lvla.models.checkpoint import load_base_weights, load_policy
from lvla.models.encoder_checkpoint import load_encoder
from lvla.models.policy import Policy, PolicyConfig, set_trainable
from lvla.models.processor import Normalizer

OBJECTIVES = ("flow_matching", "smooth", "ipo")
DATA = ("demonstrations", "d_plus", "pairs")


@dataclass(frozen=True)
class MethodConfig:
    """One row of the methods table (params ``train.methods.<name>``)."""

    name: str
    objective: str  # flow_matching | smooth | ipo
    data: str  # demonstrations | d_plus | pairs
    init: str | None  # the method whose checkpoint this one starts from (None: from scratch)
    spec_input: str  # graph | text | none
    spec_location: str  # prefix | action_expert
    encoder: str  # pretrained | random (graph variants)
    steps: int
    smooth_weight: float  # λ_ρ

    @property
    def stl_blind_base(self) -> bool:
        """The base, in any of its phases: behaviour cloning of D without φ, every weight trained (no LoRA)."""
        return self.data == "demonstrations" and self.spec_input == "none"

    @classmethod
    def from_params(cls, name: str, method: Any) -> MethodConfig:
        """From one ``train.methods`` entry (its ``*_artifact`` paths are the stage's wiring, not the method's)."""
        return cls(name, **{f.name: getattr(method, f.name) for f in fields(cls) if f.name != "name"})


def method_policy_config(spec: MethodConfig, policy: PolicyConfig) -> PolicyConfig:
    """The policy config of a method: the policy section with the method's variant switches."""
    cfg = replace(policy, spec_input=spec.spec_input, spec_location=spec.spec_location)
    return replace(cfg, lora_prefix_rank=0, lora_expert_rank=0) if spec.stl_blind_base else cfg


def build_policy(
    spec: MethodConfig,
    cfg: PolicyConfig,
    init_checkpoint: Path | None,
    encoder_checkpoint: Path | None,
    seed: int,
    zero_spec_projection: bool = False,
) -> tuple[Policy, Normalizer | None, Policy | None]:
    """(policy to train, inherited normalisation or None for base, frozen reference for Stage 2 or None).

    ``init_checkpoint`` is the checkpoint of method ``spec.init`` (unused by base), ``encoder_checkpoint``
    the pre-trained E_STL (read only by a graph variant with ``encoder: pretrained`` that is not Stage 2).
    ``zero_spec_projection`` (ours) starts the fresh projection W_p, b_p at zero when the policy starts from an
    STL-blind base: its Z_φ tokens then enter the base's prefix as one constant, the same at every training seed,
    rather than as random tokens the base never saw (W_p still learns at once: its gradient is E_STL(φ)'s).
    """
    torch.manual_seed(seed)
    policy = Policy(cfg)
    if spec.init is None:
        return policy, None, None
    init, normalizer, state = load_policy(init_checkpoint, f"train@{spec.init}")
    if state.get("method", {}).get("name") != spec.init:
        raise ArtifactError(
            f"{init_checkpoint} is the checkpoint of {state.get('method', {}).get('name')!r}, not of "
            f"{spec.init!r}, the method {spec.name!r} starts from; fix train.methods.{spec.name}."
            "init_artifact"
        )
    if spec.objective == "ipo":
        if init.cfg != cfg:
            raise CheckpointMismatch(f"{spec.name} must start from a method of the same config; {spec.init} differs")
        reference = copy.deepcopy(init).eval()
        for p in reference.parameters():
            p.requires_grad_(False)
        set_trainable(init)
        return init, normalizer, reference
    load_base_weights(policy, init.state_dict())
    if zero_spec_projection and cfg.spec_input == "graph":
        nn.init.zeros_(policy.spec_projection.weight)
        nn.init.zeros_(policy.spec_projection.bias)
    if cfg.spec_input == "graph" and spec.encoder == "pretrained":
        encoder = load_encoder(encoder_checkpoint, expected_cfg=cfg.encoder)
        policy.stl_encoder.load_state_dict(encoder.state_dict())
    set_trainable(policy)
    return policy, normalizer, None
