"""`lvla bench profile`: where one training step of the policy spends its time and its FLOPs.

A step is what ``train_loop`` runs for the base: the batch assembled by the Processor (tokenised instruction,
formula graph, normalised state), the flow-matching forward, backward, gradient clipping, AdamW and the EMA
update. ``torch.profiler`` times the forward parts (vision stem, STL encoder, prefix transformer, action expert)
through ``record_function`` labels; the backward pass runs in autograd's engine, outside those labels, so its time
is split over the parts in proportion to their backward FLOPs (``FlopCounterMode``, which attributes the backward
to the module it came from). The achieved rate of each part is set against the machine's own fp32 matmul rate at
the prefix's shapes, so the distance to the limit is a number.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager

import numpy as np
import torch
from torch.profiler import ProfilerActivity, profile, record_function
from torch.utils.flop_counter import FlopCounterMode

from lvla.bench.policy import _batch
from lvla.models.policy import Policy, PolicyConfig
from lvla.scenes.model import Warehouse
from lvla.train.ema import Ema

PARTS = ("vision", "stl_encoder", "prefix", "expert")


@contextmanager
def _labelled(policy: Policy) -> Iterator[None]:
    """Wraps the forward of each part in a profiler label of its name (restored on exit)."""
    saved: list[tuple[object, str]] = []

    def wrap(owner: object, attr: str, label: str) -> None:
        inner = getattr(owner, attr)

        def labelled(*args, **kwargs):
            with record_function(label):
                return inner(*args, **kwargs)

        saved.append((owner, attr))
        setattr(owner, attr, labelled)

    wrap(policy.vision, "forward", "vision")
    if hasattr(policy, "stl_encoder"):
        wrap(policy.stl_encoder, "forward", "stl_encoder")
    for layer in policy.layers:
        wrap(layer, "prefix_step", "prefix")
        wrap(layer, "expert_step", "expert")
    try:
        yield
    finally:
        for owner, attr in reversed(saved):
            delattr(owner, attr)  # the instance attribute goes; the class's method shows through again


class _Step:
    """One base training step, phase by phase, each phase under a profiler label."""

    def __init__(self, policy: Policy, warehouse: Warehouse, batch_size: int, seed: int) -> None:
        self.policy, self.warehouse, self.size = policy, warehouse, batch_size
        self.rng = np.random.default_rng(seed)
        self.params = [p for p in policy.parameters() if p.requires_grad]
        self.optimizer = torch.optim.AdamW(self.params, lr=1e-4)
        self.ema = Ema(policy, 0.999)
        self.step = 0

    def __call__(self) -> None:
        with record_function("data"):
            batch = _batch(self.policy.cfg, self.warehouse, self.size, self.rng)
        with record_function("forward"):
            loss, _ = self.policy(batch)
        with record_function("backward"):
            self.optimizer.zero_grad(set_to_none=True)
            loss.backward()
        with record_function("optimizer"):
            torch.nn.utils.clip_grad_norm_(self.params, 1.0)
            self.optimizer.step()
            self.ema.update(self.policy, self.step)
        self.step += 1


def _flops(fn: Callable[[], object]) -> float:
    counter = FlopCounterMode(display=False)
    with counter:
        fn()
    return float(counter.get_total_flops())


def step_flops(policy: Policy, batch: dict) -> dict[str, dict[str, float]]:
    """FLOPs of one step: {part: {"forward": F, "backward": F}} for PARTS, "other" and "total".

    Each part's forward is counted alone (the prefix as ``encode_prefix`` less the stems it calls); the backward
    is counted whole and split over the parts in proportion to their forward FLOPs (a matmul's backward is two
    matmuls of its size, so the split is exact up to the stem's first layer, whose input needs no gradient).
    """
    with torch.no_grad():
        vision = _flops(lambda: (policy.vision(batch["ego"], 0), policy.vision(batch["room"], 1)))
        stl = _flops(lambda: policy.spec_tokens(batch))
        cache: dict = {}
        prefix = _flops(lambda: cache.update(policy.encode_prefix(batch))) - vision - stl
        actions = batch["actions"]
        expert = _flops(lambda: policy.velocity(cache, actions, torch.full((actions.shape[0],), 0.5)))
    forward = {"vision": vision, "stl_encoder": stl, "prefix": prefix, "expert": expert}
    losses: list = []
    total_forward = _flops(lambda: losses.append(policy(batch)[0]))
    total_backward = _flops(lambda: losses[0].backward())
    policy.zero_grad(set_to_none=True)
    forward["other"] = max(total_forward - sum(forward.values()), 0.0)
    out = {
        part: {"forward": f, "backward": total_backward * f / max(total_forward, 1.0)} for part, f in forward.items()
    }
    out["total"] = {"forward": total_forward, "backward": total_backward}
    return out


def matmul_rate(m: int, k: int, n: int, repeats: int = 20) -> float:
    """fp32 GFLOP/s of an (m, k) @ (k, n) product on this machine with torch's current thread count."""
    a, b = torch.randn(m, k), torch.randn(k, n)
    a @ b
    start = time.perf_counter()
    for _ in range(repeats):
        a @ b
    return 2.0 * m * k * n * repeats / (time.perf_counter() - start) / 1e9


def profile_step(
    cfg: PolicyConfig, warehouse: Warehouse, batch_size: int = 64, steps: int = 5, seed: int = 0
) -> dict[str, object]:
    """Seconds per step of each phase and forward part (profiled), FLOPs per sample, achieved and matmul rates."""
    torch.manual_seed(seed)
    policy = Policy(cfg)
    step = _Step(policy, warehouse, batch_size, seed)
    flops = step_flops(policy, _batch(cfg, warehouse, batch_size, step.rng))
    step()  # warm-up: first-touch allocations, lazy initialisation
    with _labelled(policy), profile(activities=[ProfilerActivity.CPU]) as prof:
        start = time.perf_counter()
        for _ in range(steps):
            step()
        wall = (time.perf_counter() - start) / steps
    times = {e.key: e.cpu_time_total / 1e6 / steps for e in prof.key_averages() if e.key in {*PARTS, *PHASES}}
    with torch.no_grad():
        prefix_len = policy.encode_prefix(_batch(cfg, warehouse, 2, step.rng))["mask"].shape[1]
    return {
        "wall_s": wall,
        "times": times,
        "flops": flops,
        "batch_size": batch_size,
        "prefix_tokens": prefix_len,
        "matmul_gflops": matmul_rate(batch_size * prefix_len, cfg.width, cfg.width * cfg.mlp_ratio),
        "threads": torch.get_num_threads(),
    }


PHASES = ("data", "forward", "backward", "optimizer")


def _rows(r: dict) -> list[tuple[str, float, float]]:
    """(name, seconds per step, FLOPs per step) of every part and phase, the backward split by FLOPs."""
    times, flops = r["times"], r["flops"]
    backward_flops = max(flops["total"]["backward"], 1.0)
    rows = []
    forward_named = 0.0
    for part in PARTS:
        if part not in times:
            continue
        forward_named += times[part]
        rows.append((f"{part} forward", times[part], flops[part]["forward"]))
    rows.append(("other forward (embeddings, loss)", times["forward"] - forward_named, flops["other"]["forward"]))
    for part in (*PARTS, "other"):
        share = flops[part]["backward"] / backward_flops
        if share > 0:
            rows.append((f"{part} backward (by FLOPs)", times["backward"] * share, flops[part]["backward"]))
    rows.append(("clip + AdamW + EMA", times["optimizer"], 0.0))
    rows.append(("batch assembly (Processor)", times["data"], 0.0))
    return rows


def report(cfg: PolicyConfig, r: dict) -> str:
    total_flops = r["flops"]["total"]["forward"] + r["flops"]["total"]["backward"]
    b = r["batch_size"]
    lines = [
        f"training step profile: width {cfg.width}, {cfg.layers} layers, {r['prefix_tokens']} prefix tokens, "
        f"{cfg.action_tokens} expert tokens ({cfg.actions_per_token} actions each), batch {b}, "
        f"{r['threads']} threads",
        f"  step {r['wall_s'] * 1e3:.0f} ms = {b / r['wall_s']:.1f} samples/s; "
        f"{total_flops / b / 1e9:.3f} GFLOP per sample (forward + backward), "
        f"{total_flops / r['wall_s'] / 1e9:.1f} GFLOP/s achieved against {r['matmul_gflops']:.1f} GFLOP/s for a "
        f"({b * r['prefix_tokens']} x {cfg.width}) @ ({cfg.width} x {cfg.width * cfg.mlp_ratio}) fp32 matmul",
        f"  {'part':36s} {'ms/step':>8s} {'share':>6s} {'GFLOP/step':>10s} {'GFLOP/s':>8s}",
    ]
    for name, seconds, flops in _rows(r):
        rate = f"{flops / seconds / 1e9:8.1f}" if flops > 0 and seconds > 0 else f"{'-':>8s}"
        lines.append(f"  {name:36s} {seconds * 1e3:8.1f} {seconds / r['wall_s']:6.1%} {flops / 1e9:10.2f} {rate}")
    return "\n".join(lines)
