"""`lvla bench policy` on a small model (no timing asserted)."""

from __future__ import annotations

import numpy as np
import torch

from lvla.bench.policy import _batch, _cached_vision_rate, bench_policy, report
from lvla.models.policy import Policy
from tests.bench.small import small_config
from tests.sim.scenes import one_box


def test_policy_bench_reports_every_number():
    cfg = small_config()
    result = bench_policy(cfg, one_box(), batch_size=2, steps=1, compile_backend="eager")  # no C++ build in tests
    assert result["parameters"] > 0 and result["train_samples_per_s_fp32"] > 0 < result["train_samples_per_s_bf16"]
    assert result["train_samples_per_s_cached_vision"] > 0 < result["train_samples_per_s_compiled"]
    assert result["compile_s"] >= 0
    assert result["sample_latency_s_batch1"] > 0 and result["sample_latency_s_batch64"] > 0
    text = report(cfg, result)
    assert "training fp32" in text and "training bf16 autocast" in text and "training, vision cached" in text
    assert "training, compiled" in text


def test_the_cached_vision_timing_leaves_the_stem_in_place():
    cfg = small_config()
    policy = Policy(cfg)
    stem = policy.vision
    before = [p.detach().clone() for p in stem.parameters()]
    assert _cached_vision_rate(policy, _batch(cfg, one_box(), 2, np.random.default_rng(0)), steps=1) > 0
    assert policy.vision is stem  # restored, and not trained: its tokens were fixed
    assert all(torch.equal(a, b) for a, b in zip(before, stem.parameters(), strict=True))
