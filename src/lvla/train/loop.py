"""The shared training loop: AdamW with warm-up and cosine decay, gradient clipping, logging, resuming.

Every ``log_every`` steps the loop logs each loss term, the learning rate, the gradient norm and
samples per second to the tracker, and keeps the same row less the rate (a timing, not a result) in the
run's history, the learning curve a stage writes for ``dvc plots``; a tqdm bar shows the current loss.
Every ``save_every`` steps it writes its whole state (model, optimiser, schedule, the step's random
generator, the step, the history) atomically to ``state_path``; a killed run restarted with the same
fingerprint continues from there and gives the same result as an uninterrupted one. A state with another
fingerprint (other params, init or source code) is ignored: the run restarts cleanly. The state file is
deleted when the run finishes.
"""

from __future__ import annotations

import hashlib
import math
import os
import sys
import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import torch
from torch.optim.lr_scheduler import LRScheduler
from tqdm import tqdm

from lvla.artifacts import load_checkpoint, save_checkpoint
from lvla.mappings import params_hash
from lvla.tracking import Tracker
from lvla.train.ema import Ema

StepFn = Callable[[torch.Generator], tuple[torch.Tensor, dict[str, float], int]]


@dataclass(frozen=True)
class LoopConfig:
    """The optimiser, its schedule and the loop's bookkeeping."""

    steps: int
    lr: float
    warmup: int  # linear warm-up steps
    weight_decay: float
    grad_clip: float  # max global gradient norm
    save_every: int  # resumable state every this many steps
    log_every: int
    ema_decay: float  # 0: evaluate the last weights; else their moving average (lvla.train.ema)
    snapshots: int  # copies of the (averaged) weights at evenly spaced steps, for the learning curve
    precision: str  # fp32 | bf16 (autocast of the forward pass on the weights' device)

    @classmethod
    def from_params(cls, common: Any, steps: int) -> LoopConfig:
        """From the ``train.common`` params section and the method's step count (warm-up at most ``steps``)."""
        return cls(
            steps,
            common.lr,
            min(common.warmup, steps),
            common.weight_decay,
            common.grad_clip,
            common.save_every,
            common.log_every,
            common.ema_decay,
            common.snapshots,
            common.precision,
        )

    def snapshot_steps(self) -> list[int]:
        """The steps after which a snapshot is kept: ``snapshots`` evenly spaced, the last one the final step."""
        return sorted({max(1, round(self.steps * (i + 1) / self.snapshots)) for i in range(self.snapshots)})


def fingerprint(params: Mapping[str, Any], init: Path | None, code: Iterable[Path] = ()) -> str:
    """What a resumable state must match to be reused: the stage's params, its init checkpoint's bytes and
    the bytes of the source files that run it (``code``; their order and location do not matter)."""
    digest = hashlib.sha256(params_hash(params).encode())
    if init is not None:
        digest.update(Path(init).read_bytes())
    for source in sorted(hashlib.sha256(Path(path).read_bytes()).hexdigest() for path in code):
        digest.update(source.encode())
    return digest.hexdigest()[:16]


def lr_factor(step: int, settings: LoopConfig) -> float:
    """Linear warm-up to 1, then cosine decay to 0.1 at the last step."""
    if step < settings.warmup:
        return (step + 1) / settings.warmup
    progress = (step - settings.warmup) / max(1, settings.steps - settings.warmup)
    return 0.1 + 0.9 * 0.5 * (1 + math.cos(math.pi * min(1.0, progress)))


Snapshot = Callable[[int, dict[str, torch.Tensor]], None]


@dataclass(frozen=True)
class Trained:
    """What a finished loop reports: the last logged values, and every logged row (``step`` first) in order."""

    last: dict[str, float]
    history: list[dict[str, float]]


def train_loop(
    model: torch.nn.Module,
    step_fn: StepFn,
    settings: LoopConfig,
    tracker: Tracker,
    seed: int,
    state_path: Path,
    fingerprint: str,
    desc: str,
    snapshot: Snapshot | None = None,
) -> Trained:
    """Run ``settings.steps`` optimisation steps of ``step_fn``; returns the last logged values and the history.

    With ``ema_decay`` the model ends holding the moving average of its weights; ``snapshot(step, state)``
    receives the (averaged) state dict at every step of :meth:`LoopConfig.snapshot_steps`.
    """
    params = [p for p in model.parameters() if p.requires_grad]
    device = params[0].device.type  # autocast on the device the weights are on
    optimizer = torch.optim.AdamW(params, lr=settings.lr, weight_decay=settings.weight_decay)
    schedule = torch.optim.lr_scheduler.LambdaLR(optimizer, lambda s: lr_factor(s, settings))
    generator = torch.Generator().manual_seed(seed)
    ema = Ema(model, settings.ema_decay) if settings.ema_decay > 0 else None
    start, history = _resume(state_path, fingerprint, model, optimizer, schedule, generator, ema)
    last: dict[str, float] = {}
    bar = tqdm(
        range(start, settings.steps),
        desc=desc,
        file=sys.stderr,
        initial=start,
        total=settings.steps,
        disable=os.environ.get("LVLA_PROGRESS") == "0",
    )
    clock, seen, keep = time.perf_counter(), 0, set(settings.snapshot_steps())
    for step in bar:
        with torch.autocast(device, dtype=torch.bfloat16, enabled=settings.precision == "bf16"):
            loss, logs, samples = step_fn(generator)
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        grad_norm = float(torch.nn.utils.clip_grad_norm_(params, settings.grad_clip))
        optimizer.step()
        schedule.step()
        if ema is not None:
            ema.update(model, step)
        if snapshot is not None and step + 1 in keep:
            snapshot(step + 1, ema.averaged(model) if ema is not None else dict(model.state_dict()))
        seen += samples
        if (step + 1) % settings.log_every == 0 or step + 1 == settings.steps:
            rate = seen / max(time.perf_counter() - clock, 1e-9)
            last = {
                "loss": float(loss.detach()),
                **logs,
                "lr": schedule.get_last_lr()[0],
                "grad_norm": grad_norm,
                "samples_per_s": rate,
            }
            tracker.log_metrics(last, step=step + 1)
            history.append({"step": step + 1} | {k: v for k, v in last.items() if k != "samples_per_s"})
            bar.set_postfix(loss=f"{last['loss']:.4f}")
            clock, seen = time.perf_counter(), 0
        if (step + 1) % settings.save_every == 0 and step + 1 < settings.steps:
            _save(state_path, fingerprint, step + 1, model, optimizer, schedule, generator, ema, history)
    if ema is not None:
        ema.copy_to(model)
    state_path.unlink(missing_ok=True)
    return Trained(last, history)


def _save(
    path: Path,
    fingerprint: str,
    step: int,
    model: torch.nn.Module,
    optimizer: torch.optim.Optimizer,
    schedule: LRScheduler,
    generator: torch.Generator,
    ema: Ema | None,
    history: list[dict[str, float]],
) -> None:
    state = {
        "fingerprint": fingerprint,
        "step": step,
        "model": model.state_dict(),
        "optimizer": optimizer.state_dict(),
        "schedule": schedule.state_dict(),
        "generator": generator.get_state(),
        "ema": ema.state_dict() if ema is not None else {},
        "history": history,
    }
    save_checkpoint(state, path)


def _resume(
    path: Path,
    fingerprint: str,
    model: torch.nn.Module,
    optimizer: torch.optim.Optimizer,
    schedule: LRScheduler,
    generator: torch.Generator,
    ema: Ema | None,
) -> tuple[int, list[dict[str, float]]]:
    """The step to start from and the history up to it: a saved state with this fingerprint, else 0 and none (a
    stale state is discarded)."""
    if not path.is_file():
        return 0, []
    state = load_checkpoint(path, "train")
    if state.get("fingerprint") != fingerprint:
        print(f"{path}: saved state is from other params or inputs; starting over", file=sys.stderr)
        path.unlink()
        return 0, []
    model.load_state_dict(state["model"])
    optimizer.load_state_dict(state["optimizer"])
    schedule.load_state_dict(state["schedule"])
    generator.set_state(state["generator"])
    if ema is not None:
        ema.load_state_dict(state["ema"])
    print(f"{path}: resuming at step {state['step']}", file=sys.stderr)
    return int(state["step"]), list(state["history"])
