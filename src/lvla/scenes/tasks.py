"""The six natural-language navigation task families, the same ids in every environment.

Every task starts in the start region S and visits ``target_ids`` in order. Targets are drawn with the
Generator among the non-start targets (distinct within a task; draws of different families are
independent except for family 5). Instructions use the target names, lower-case, no trailing period:

* 0 ``reach``: ``(a,)`` -- "fly to {a}"
* 1 ``reach_two``: ``(a, b)`` -- "fly to {a}, then to {b}"
* 2 ``reach_three``: ``(a, b, c)`` -- "fly to {a}, then to {b}, then to {c}"
* 3 ``reach_and_return``: ``(a, pad)`` -- "fly to {a}, then return to the start pad"
* 4 ``two_and_return``: ``(a, b, pad)`` -- "fly to {a}, then to {b}, then return to the start pad"
* 5 ``reverse_two``: family 1's ``(a, b)`` reversed, ``(b, a)`` -- "fly to {b}, then to {a}"

``pad`` is the warehouse's start pad target (:attr:`Warehouse.start_pad_id`), whose box is S.
Family 5 probes order sensitivity: the same two regions as family 1, in the other order.
"""

from __future__ import annotations

import numpy as np

from lvla.scenes.model import Task, Warehouse

FAMILIES = ("reach", "reach_two", "reach_three", "reach_and_return", "two_and_return", "reverse_two")
FAMILY_ID = {name: i for i, name in enumerate(FAMILIES)}
_DRAWN = {"reach": 1, "reach_two": 2, "reach_three": 3, "reach_and_return": 1, "two_and_return": 2}


def instruction_text(warehouse: Warehouse, target_ids: tuple[int, ...]) -> str:
    """The instruction for visiting ``target_ids`` in order; a final start pad reads "then return to"."""
    names = [warehouse.targets[i].name for i in target_ids]
    returns = len(target_ids) > 1 and target_ids[-1] == warehouse.start_pad_id
    legs = names[:-1] if returns else names
    text = f"fly to {legs[0]}" + "".join(f", then to {name}" for name in legs[1:])
    return (text + f", then return to {names[-1]}" if returns else text).lower()


def make_tasks(warehouse: Warehouse, rng: np.random.Generator) -> list[Task]:
    """The six tasks of one environment, ``task_id`` equal to the family index (see the module table)."""
    pad = warehouse.start_pad_id
    pool = np.array([t.target_id for t in warehouse.targets if t.target_id != pad])
    if len(pool) < 3:
        raise ValueError(f"env {warehouse.env_id}: need >= 3 non-start targets for reach_three, got {len(pool)}")
    chosen: dict[str, tuple[int, ...]] = {}
    for family in FAMILIES[:-1]:
        ids = tuple(int(i) for i in rng.choice(pool, size=_DRAWN[family], replace=False))
        chosen[family] = ids + (pad,) if family.endswith("return") else ids
    chosen["reverse_two"] = chosen["reach_two"][::-1]
    return [
        Task(warehouse.env_id, FAMILY_ID[family], family, ids, instruction_text(warehouse, ids))
        for family, ids in chosen.items()
    ]
