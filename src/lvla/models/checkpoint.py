"""Policy checkpoints: weights, the model config and the normalisation, loaded with ``weights_only=True``.

A checkpoint is refused when its config differs from the one the params describe, naming every
differing key. Loading an STL-blind base into a policy with an STL pathway keeps every shared
weight and leaves the spec pathway (and any LoRA adapter) freshly initialised.
"""

from __future__ import annotations

from dataclasses import asdict
from pathlib import Path
from typing import Any

from lvla.artifacts import load_checkpoint, save_checkpoint
from lvla.errors import CheckpointMismatch
from lvla.mappings import flatten
from lvla.models.policy import SPEC_MODULES, Policy, PolicyConfig
from lvla.models.processor import Normalizer
from lvla.models.stl_encoder import EncoderConfig


def config_differences(found: dict[str, Any], expected: dict[str, Any]) -> list[str]:
    """'key (checkpoint A, params B)' for every differing (dotted) key."""
    a, b = flatten(found), flatten(expected)
    keys = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
    return [f"{k} (checkpoint {a.get(k)!r}, params {b.get(k)!r})" for k in keys]


def config_from_dict(data: dict[str, Any], path: Path | str = "checkpoint", stage: str = "train") -> PolicyConfig:
    """The policy config a checkpoint records; one written by other code is refused, naming the stage to rerun."""
    try:
        return PolicyConfig(**{**data, "encoder": EncoderConfig(**data["encoder"])})
    except (TypeError, KeyError) as err:
        raise CheckpointMismatch(f"{path} was written by other code ({err}); rerun `dvc repro {stage}`") from None


def save_policy(path: Path | str, policy: Policy, normalizer: Normalizer, extra: dict | None = None) -> Path:
    """Write {weights, config, normalization, **extra} atomically."""
    return save_weights(path, policy.state_dict(), policy.cfg, normalizer, extra)


def save_weights(
    path: Path | str, weights: dict[str, Any], cfg: PolicyConfig, normalizer: Normalizer, extra: dict | None = None
) -> Path:
    """As :func:`save_policy`, from a state dict (e.g. averaged weights the model does not hold)."""
    weights = {k: v.detach().cpu() for k, v in weights.items()}
    state = {"weights": weights, "config": asdict(cfg), "normalization": normalizer.to_dict()}
    return save_checkpoint({**state, **(extra or {})}, path)


def snapshot_path(folder: Path | str, step: int) -> Path:
    """Where a training stage keeps its weights after ``step`` steps (the learning curve's checkpoints)."""
    return Path(folder) / f"step_{step:07d}.pt"


def snapshot_paths(folder: Path | str) -> list[Path]:
    """Every snapshot in ``folder``, in step order."""
    return sorted(Path(folder).glob("step_*.pt"))


def load_policy(path: Path | str, stage: str, expected: PolicyConfig | None = None) -> tuple[Policy, Normalizer, dict]:
    """(policy, normalizer, the raw checkpoint); raises CheckpointMismatch if ``expected`` differs."""
    state = load_checkpoint(path, stage)
    if expected is not None:
        differences = config_differences(state["config"], asdict(expected))
        if differences:
            raise CheckpointMismatch(f"{path}: checkpoint config differs from the params in: {'; '.join(differences)}")
    policy = Policy(config_from_dict(state["config"], path, stage))
    policy.load_state_dict(state["weights"])
    return policy, Normalizer.from_dict(state["normalization"]), state


def load_base_weights(policy: Policy, weights: dict[str, Any]) -> list[str]:
    """Copy an STL-blind base's weights into ``policy``; returns the keys left freshly initialised.

    Every weight of the base must find its place, and only the spec pathway and LoRA adapters may
    be missing from it; anything else means the two configs do not share their architecture.
    """
    own = policy.state_dict()
    weights = dict(weights)
    extended = weights.get("text_position")
    if extended is not None and extended.shape[1] < own["text_position"].shape[1]:
        # The text variant reads the formula after the instruction: the base's instruction positions
        # carry over, the formula positions start fresh.
        grown = own["text_position"].clone()
        grown[:, : extended.shape[1]] = extended
        weights["text_position"] = grown
    unexpected = [k for k in weights if k not in own]
    mismatched = [k for k in weights if k in own and own[k].shape != weights[k].shape]
    missing = [k for k in own if k not in weights]
    foreign = [k for k in missing if not (k.split(".")[0] in SPEC_MODULES or ".lora_" in k)]
    if unexpected or mismatched or foreign:
        raise CheckpointMismatch(
            f"the base does not fit this policy: unexpected {unexpected[:5]}, shape mismatch {mismatched[:5]}, "
            f"missing outside the spec pathway {foreign[:5]}"
        )
    policy.load_state_dict(weights, strict=False)
    return missing
