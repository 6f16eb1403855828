"""Every `train@<method>` stage of the tiny run: checkpoints, metrics, and which stages a method's params stale."""

from __future__ import annotations

import json

import pytest
import torch

from lvla.models.checkpoint import load_policy

pytestmark = pytest.mark.e2e


def test_every_method_trains_and_records_results_only(pipeline):
    repo, _ = pipeline
    methods = repo.params()["train"]["methods"]
    models = repo.path / "artifacts/models"
    for method, spec in methods.items():
        _, _, state = load_policy(models / f"{method}.pt", f"train@{method}")
        assert state["method"]["name"] == method
        metrics = json.loads((repo.path / f"reports/metrics/train/{method}.json").read_text())
        assert metrics["steps"] == spec["steps"] and "loss" in metrics
        assert not {"wall_time_s", "samples_per_s"} & set(metrics)  # timings live in MLflow, not in git
    logic = json.loads((repo.path / "reports/metrics/train/logic_vla.json").read_text())
    assert 0.0 <= logic["held_out_delta_positive_after"] <= 1.0 and logic["held_out_delta_positive_before"] == 0.0
    state = repo.path / "artifacts/train_state"
    assert not state.exists() or not any(state.iterdir())  # finished runs leave no resumable state behind
    base = torch.load(models / "base.pt", weights_only=True)["weights"]
    first = torch.load(models / "base_scratch.pt", weights_only=True)["weights"]
    assert set(first) == set(base) and any(not torch.equal(first[k], base[k]) for k in base)  # a second phase
    sft = torch.load(models / "stl_sft.pt", weights_only=True)["weights"]
    assert set(base) < set(sft)  # the spec pathway was added, nothing of the base removed


def test_a_method_param_stales_that_method_only(ran_repo):
    ran_repo.set_param("train.methods.stl_sft.steps", 5)
    # logic_vla and eval@stl_sft follow once its checkpoint changes; the report reads the methods table
    assert ran_repo.stale() == {"train@stl_sft", "report"}
    ran_repo.set_param("train.common.lr", 1e-3)
    assert ran_repo.stale() == {f"train@{m}" for m in ran_repo.params()["train"]["methods"]} | {"report"}
