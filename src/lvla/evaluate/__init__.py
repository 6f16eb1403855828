"""Closed-loop evaluation of a trained policy on the evaluation entries (stage ``eval@<method>``)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
import pyarrow as pa

from lvla.evaluate.rollout import Entry, EvalSettings, rollout_warehouse

ROLLOUTS_SCHEMA = pa.schema(
    [pa.field("entry_id", pa.int32(), nullable=False), pa.field("split", pa.string(), nullable=False),
     pa.field("start", pa.int16(), nullable=False), pa.field("seed", pa.uint64(), nullable=False),
     pa.field("rho", pa.float64(), nullable=False), pa.field("stl_sat", pa.bool_(), nullable=False),
     pa.field("nl_task", pa.bool_(), nullable=False), pa.field("collision", pa.bool_(), nullable=False),
     pa.field("safe", pa.bool_(), nullable=False), pa.field("first_collision", pa.int32(), nullable=False),
     pa.field("trajectory", pa.list_(pa.list_(pa.float64(), 3)), nullable=False)]
)  # fmt: skip


@dataclass(frozen=True)
class WarehouseJob:
    """One fan-out task: every entry of one warehouse for one policy checkpoint."""

    checkpoint: str
    stage: str  # the stage that wrote the checkpoint, named by a load error
    xml: str
    entries: tuple[Entry, ...]
    settings: EvalSettings
    signals: tuple[str, ...]


def run_job(job: WarehouseJob) -> list[dict]:
    """Load the policy in this worker and roll out the warehouse's entries.

    One torch thread per job: the parallelism is across warehouses, and a fixed thread count keeps
    the floating-point reduction order, so results do not depend on the runner or worker count.
    """
    import torch

    from lvla.models.checkpoint import load_policy
    from lvla.models.processor import Processor

    torch.set_num_threads(1)
    policy, normalizer, _ = load_policy(job.checkpoint, job.stage)
    processor = Processor(policy.cfg, normalizer, job.signals)
    with torch.no_grad():
        return rollout_warehouse(policy, processor, job.xml, list(job.entries), job.settings, job.signals)


def rollouts_table(records: Sequence[dict]) -> pa.Table:
    """The per-rollout records as a table of ROLLOUTS_SCHEMA, sorted by (entry, start)."""
    frame = pd.DataFrame(records).sort_values(["entry_id", "start"]).reset_index(drop=True)
    columns = {f.name: frame[f.name].tolist() for f in ROLLOUTS_SCHEMA if f.name != "trajectory"}
    columns["trajectory"] = [np.asarray(t).tolist() for t in frame["trajectory"]]
    return pa.table(columns, schema=ROLLOUTS_SCHEMA)
