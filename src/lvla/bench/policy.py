"""`lvla bench policy`: parameter count, training samples per second, sample_actions latency."""

from __future__ import annotations

import time

import numpy as np
import torch

from lvla.models.policy import Policy, PolicyConfig, parameter_count
from lvla.models.processor import Normalizer, Processor

FORMULA = "(eventually[0:120](always[0:20](z >= 1.25))) and (always[0:200](x <= 8.5))"
INSTRUCTION = "fly to the top of the red shelf, then to the front of the blue crate, then return to the start pad"


def _batch(cfg: PolicyConfig, size: int, rng: np.random.Generator) -> dict:
    norm = Normalizer((0.0, 0.0, 0.0), (0.5, 0.5, 0.2), (5.0, 4.0, 1.5, 0, 0, 0, 0), (2.0, 2.0, 0.5, 1, 1, 1, 1))
    frames = rng.integers(0, 255, (size, cfg.resolution, cfg.resolution, 3), dtype=np.uint8)
    batch = Processor(cfg, norm).observations(frames, frames, [INSTRUCTION] * size, [FORMULA] * size,
                                              rng.normal(size=(size, 7)))  # fmt: skip
    batch["actions"] = torch.randn(size, cfg.chunk, 3)
    return batch


def bench_policy(cfg: PolicyConfig, batch_size: int = 32, steps: int = 10, seed: int = 0) -> dict[str, float]:
    """Training throughput (forward + backward + AdamW step) and sampling latency at batch 1 and 64."""
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    policy = Policy(cfg)
    optimizer = torch.optim.AdamW(policy.parameters(), lr=1e-4)
    batch = _batch(cfg, batch_size, rng)
    policy(batch)[0].backward()  # warm-up
    start = time.perf_counter()
    for _ in range(steps):
        loss, _ = policy(batch)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
    train = steps * batch_size / (time.perf_counter() - start)
    out = {"parameters": float(parameter_count(policy)), "train_samples_per_s": train}
    policy.eval()
    for size in (1, 64):
        obs = _batch(cfg, size, rng)
        policy.sample_actions(obs)
        start = time.perf_counter()
        for _ in range(3):
            policy.sample_actions(obs)
        out[f"sample_latency_s_batch{size}"] = (time.perf_counter() - start) / 3
    return out


def report(cfg: PolicyConfig, r: dict[str, float]) -> str:
    return "\n".join(
        [
            f"policy bench ({cfg.spec_input} spec at the {cfg.spec_location}, width {cfg.width}, {cfg.layers} layers, "
            f"K={cfg.chunk}, {cfg.inference_steps} Euler steps, {cfg.resolution} px)",
            f"  parameters              : {r['parameters']:,.0f}",
            f"  training                : {r['train_samples_per_s']:8.1f} samples/s",
            f"  sample_actions batch 1  : {r['sample_latency_s_batch1'] * 1e3:8.1f} ms",
            f"  sample_actions batch 64 : {r['sample_latency_s_batch64'] * 1e3:8.1f} ms",
        ]
    )
