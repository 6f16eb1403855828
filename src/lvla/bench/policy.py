"""`lvla bench policy`: parameter count, training samples per second, sample_actions latency.

Training is also timed with the vision stem's tokens computed once and held fixed: what every training stage
would cost with a frozen, pre-trained stem whose features are cached next to the frames (issue 14's "cheaper
samples" lever), and with the policy compiled by ``torch.compile`` (fused element-wise kernels; the matrix products
stay as they are), so each speed-up is measured before anything is built on it.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np
import torch

from lvla.models.policy import Policy, PolicyConfig, parameter_count
from lvla.models.processor import Normalizer, Processor
from lvla.scenes.model import Warehouse

FORMULA = "(eventually[0:120](always[0:20](z >= 1.25))) and (always[0:200](x <= 8.5))"
INSTRUCTION = "fly to the top of the red shelf, then to the front of the blue crate, then return to the start pad"


def _batch(cfg: PolicyConfig, warehouse: Warehouse, size: int, rng: np.random.Generator) -> dict:
    dim = cfg.state_dim
    norm = Normalizer((0.0, 0.0, 0.0), (0.5, 0.5, 0.2), np.zeros(dim), np.ones(dim))
    frames = rng.integers(0, 255, (size, cfg.resolution, cfg.resolution, 3), dtype=np.uint8)
    batch = Processor(cfg, norm).observations(
        frames,
        frames,
        [INSTRUCTION] * size,
        [FORMULA] * size,
        rng.normal(size=(size, 7)),
        rng.integers(0, 300, size),
        [warehouse] * size,
    )
    batch["actions"] = torch.randn(size, cfg.chunk, 3)
    return batch


def _train_rate(
    policy: Policy, batch: dict, steps: int, precision: str, forward: Callable | None = None, warmup: int = 1
) -> float:
    """Samples per second of forward (autocast at ``precision``; ``forward``: the policy's, or a compiled one) +
    backward + AdamW step, after ``warmup`` untimed steps."""
    optimizer = torch.optim.AdamW(policy.parameters(), lr=1e-4)
    forward = policy if forward is None else forward

    def step() -> None:
        with torch.autocast("cpu", dtype=torch.bfloat16, enabled=precision == "bf16"):
            loss, _ = forward(batch)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()

    for _ in range(warmup):
        step()
    start = time.perf_counter()
    for _ in range(steps):
        step()
    return steps * len(batch["actions"]) / (time.perf_counter() - start)


class _CachedVision(torch.nn.Module):
    """Stands in for a frozen vision stem: returns the tokens computed once per camera, with no gradient."""

    def __init__(self, tokens: dict[int, torch.Tensor]) -> None:
        super().__init__()
        self.tokens = tokens

    def forward(self, frames: torch.Tensor, camera: int) -> torch.Tensor:
        return self.tokens[camera]


def _cached_vision_rate(policy: Policy, batch: dict, steps: int) -> float:
    """fp32 training samples per second with the stem's tokens of ``batch`` precomputed (the stem untouched)."""
    with torch.no_grad():
        tokens = {0: policy.vision(batch["ego"], 0), 1: policy.vision(batch["room"], 1)}
    stem, policy.vision = policy.vision, _CachedVision(tokens)
    try:
        return _train_rate(policy, batch, steps, "fp32")
    finally:
        policy.vision = stem


def _compiled_rate(policy: Policy, batch: dict, steps: int, backend: str) -> tuple[float, float]:
    """(fp32 training samples per second of ``torch.compile(policy, backend=backend)``, seconds its first two
    steps took: the compilation every training stage would pay once)."""
    compiled = torch.compile(policy, backend=backend)
    start = time.perf_counter()
    rate = _train_rate(policy, batch, steps, "fp32", forward=compiled, warmup=2)
    total = time.perf_counter() - start
    return rate, total - steps * len(batch["actions"]) / rate


def bench_policy(
    cfg: PolicyConfig,
    warehouse: Warehouse,
    batch_size: int = 32,
    steps: int = 10,
    seed: int = 0,
    compile_backend: str = "inductor",
) -> dict[str, float]:
    """Training throughput in fp32, with bf16 autocast, with the vision tokens cached and compiled by
    ``compile_backend``, and sampling latency at batch 1 and 64."""
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    policy = Policy(cfg)
    batch = _batch(cfg, warehouse, batch_size, rng)
    out = {"parameters": float(parameter_count(policy))}
    for precision in ("fp32", "bf16"):
        out[f"train_samples_per_s_{precision}"] = _train_rate(policy, batch, steps, precision)
    out["train_samples_per_s_cached_vision"] = _cached_vision_rate(policy, batch, steps)
    out["train_samples_per_s_compiled"], out["compile_s"] = _compiled_rate(policy, batch, steps, compile_backend)
    policy.eval()
    for size in (1, 64):
        obs = _batch(cfg, warehouse, size, rng)
        policy.sample_actions(obs)
        start = time.perf_counter()
        for _ in range(3):
            policy.sample_actions(obs)
        out[f"sample_latency_s_batch{size}"] = (time.perf_counter() - start) / 3
    return out


def report(cfg: PolicyConfig, r: dict[str, float]) -> str:
    return "\n".join(
        [
            f"policy bench ({cfg.spec_input} spec at the {cfg.spec_location}, scene {cfg.scene_input}, "
            f"width {cfg.width}, {cfg.layers} layers, K={cfg.chunk}, {cfg.inference_steps} Euler steps, "
            f"{cfg.resolution} px)",
            f"  parameters              : {r['parameters']:,.0f}",
            f"  training fp32           : {r['train_samples_per_s_fp32']:8.1f} samples/s",
            f"  training bf16 autocast  : {r['train_samples_per_s_bf16']:8.1f} samples/s "
            f"({r['train_samples_per_s_bf16'] / r['train_samples_per_s_fp32']:.2f}x)",
            f"  training, vision cached : {r['train_samples_per_s_cached_vision']:8.1f} samples/s "
            f"({r['train_samples_per_s_cached_vision'] / r['train_samples_per_s_fp32']:.2f}x, fp32; a frozen stem's "
            "tokens stored beside the frames)",
            f"  training, compiled      : {r['train_samples_per_s_compiled']:8.1f} samples/s "
            f"({r['train_samples_per_s_compiled'] / r['train_samples_per_s_fp32']:.2f}x, fp32 torch.compile; "
            f"{r['compile_s']:.0f} s to compile)",
            f"  sample_actions batch 1  : {r['sample_latency_s_batch1'] * 1e3:8.1f} ms",
            f"  sample_actions batch 64 : {r['sample_latency_s_batch64'] * 1e3:8.1f} ms",
        ]
    )
