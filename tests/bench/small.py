"""The small policy the benchmark tests run on: every part present, each a few units wide."""

from __future__ import annotations

from tests.defaults import encoder_config, policy_config


def small_config():
    return policy_config(
        resolution=32,
        width=16,
        expert_width=16,
        layers=1,
        heads=2,
        head_dim=8,
        chunk=4,
        inference_steps=2,
        encoder=encoder_config(width=8, layers=1, out_dim=8),
    )
