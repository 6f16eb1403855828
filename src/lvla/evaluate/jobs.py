"""One fan-out task of stage ``eval@<method>``: every entry of one warehouse for one policy checkpoint."""

from __future__ import annotations

from dataclasses import dataclass

from lvla.evaluate.rollout import Entry, EvalConfig, rollout_warehouse
from lvla.scenes.model import Warehouse


@dataclass(frozen=True)
class WarehouseJob:
    """One fan-out task: every entry of one warehouse for one policy checkpoint."""

    checkpoint: str
    stage: str  # the stage that wrote the checkpoint, named by a load error
    xml: str
    warehouse: Warehouse  # its scene description (the policy's asset tokens)
    entries: tuple[Entry, ...]
    settings: EvalConfig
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
        return rollout_warehouse(
            policy, processor, job.xml, job.warehouse, list(job.entries), job.settings, job.signals
        )
