"""Randomized warehouse scenes: environments of axis-aligned boxes, six NL navigation tasks per environment.

Library side of the ``scenes`` stage; it knows nothing of params.yaml or DVC. Typical use::

    spec = SceneSpec()
    warehouses = [generate_warehouse(i, spec, rng_for(seed, "scenes", i)) for i in range(10)]
    tasks = [t for w in warehouses for t in make_tasks(w, rng_for(seed, "tasks", w.env_id))]
    envs_table(warehouses), tasks_table(tasks)  # -> Parquet
    warehouse_mjcf(warehouses[0], extra_worldbody=drone_xml)  # -> MuJoCo

See :mod:`lvla.scenes.model` for the coordinate conventions (metres, world frame, z up, floor z = 0).
"""

from lvla.scenes.mjcf import warehouse_mjcf
from lvla.scenes.model import START_PAD_NAME, Box, Obstacle, SceneSpec, Target, Task, Warehouse
from lvla.scenes.solvability import unreachable_targets
from lvla.scenes.tables import (
    ENVS_SCHEMA,
    TASKS_SCHEMA,
    envs_table,
    tasks_from_table,
    tasks_table,
    warehouses_from_table,
)
from lvla.scenes.tasks import FAMILIES, instruction_text, make_tasks
from lvla.scenes.warehouse import KINDS, PALETTE, generate_warehouse

__all__ = [
    "ENVS_SCHEMA",
    "FAMILIES",
    "KINDS",
    "PALETTE",
    "START_PAD_NAME",
    "TASKS_SCHEMA",
    "Box",
    "Obstacle",
    "SceneSpec",
    "Target",
    "Task",
    "Warehouse",
    "envs_table",
    "generate_warehouse",
    "instruction_text",
    "make_tasks",
    "tasks_from_table",
    "tasks_table",
    "unreachable_targets",
    "warehouse_mjcf",
    "warehouses_from_table",
]
