"""CRATE over many instances: one fan-out task per (warehouse, task), every trajectory certified."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from lvla.crate.admissible import check
from lvla.crate.model import Instance, Trajectory
from lvla.crate.plan import CrateConfig, plan_instance
from lvla.parallel import fan_out

COUNT_KEYS = ("routes_found", "corridors_discarded", "qp_draws", "qp_infeasible", "qp_inaccurate", "trajectories_kept")


def instance_for(warehouse: Any, task: Any) -> Instance:
    """The problem instance of one NL task in one warehouse (:mod:`lvla.scenes` objects)."""
    workspace = np.array([warehouse.workspace_lo, warehouse.workspace_hi], dtype=float)
    return Instance(
        warehouse.env_id,
        task.task_id,
        workspace,
        warehouse.obstacle_boxes,
        warehouse.start_box,
        warehouse.target_boxes[list(task.target_ids)],
    )


def plan_and_check(item: tuple[Instance, CrateConfig, int]) -> tuple[list[Trajectory], dict[str, int]]:
    """One fan-out task: plan an instance and certify every trajectory (raises AdmissibilityError)."""
    instance, spec, seed = item
    trajectories, counts = plan_instance(instance, spec, seed)
    for trajectory in trajectories:
        check(trajectory, instance, spec)
    return trajectories, counts


def generate(
    instances: Sequence[Instance], spec: CrateConfig, seed: int, **fan_out_options: Any
) -> tuple[list[Trajectory], list[dict[str, Any]]]:
    """All instances' trajectories (instance order, then draw order) and one counts row per instance."""
    results = fan_out(plan_and_check, [(inst, spec, seed) for inst in instances], desc="crate", **fan_out_options)
    trajectories = [t for trajs, _ in results for t in trajs]
    summary = [
        {"env_id": inst.env_id, "task_id": inst.task_id, **{k: int(counts.get(k, 0)) for k in COUNT_KEYS}}
        for inst, (_, counts) in zip(instances, results, strict=True)
    ]
    return trajectories, summary
