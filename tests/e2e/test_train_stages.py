"""Every `train@<method>` stage on the tiny profile through `dvc repro`; selective reruns; resuming."""

from __future__ import annotations

import json

import pytest
import torch

from lvla.models.checkpoint import load_policy

pytestmark = pytest.mark.e2e
METHODS = ("base", "stl_sft", "smooth_1x", "smooth_2x", "logic_vla", "sft_random_encoder", "prompt_sft",
           "prompt_logic_vla", "action_expert_sft", "action_expert_logic_vla")  # fmt: skip


def _ran(proc, stage):
    return f"Running stage '{stage}'" in proc.stdout


def test_all_methods_train_and_only_dependants_rerun(tiny_repo):
    tiny_repo.dvc("repro", *(f"train@{m}" for m in METHODS))
    models = tiny_repo.path / "artifacts/models"
    for method in METHODS:
        policy, normalizer, state = load_policy(models / f"{method}.pt", f"train@{method}")
        assert state["method"]["name"] == method
        metrics = json.loads((tiny_repo.path / f"reports/metrics/train/{method}.json").read_text())
        assert metrics["steps"] >= 4 and "loss" in metrics and metrics["wall_time_s"] > 0
    logic = json.loads((tiny_repo.path / "reports/metrics/train/logic_vla.json").read_text())
    assert 0.0 <= logic["held_out_delta_positive_after"] <= 1.0 and logic["held_out_delta_positive_before"] == 0.0
    assert not (tiny_repo.path / "artifacts/train_state").exists() or not any(
        (tiny_repo.path / "artifacts/train_state").iterdir()
    )  # finished runs leave no resumable state behind
    base = torch.load(models / "base.pt", weights_only=True)["weights"]
    sft = torch.load(models / "stl_sft.pt", weights_only=True)["weights"]
    assert set(base) < set(sft)  # the spec pathway was added, nothing of the base removed

    tiny_repo.set_param("train.methods.stl_sft.steps", 5)
    rerun = tiny_repo.dvc("repro", *(f"train@{m}" for m in METHODS))
    assert _ran(rerun, "train@stl_sft") and _ran(rerun, "train@logic_vla")
    assert not any(_ran(rerun, f"train@{m}") for m in METHODS if m not in ("stl_sft", "logic_vla"))
