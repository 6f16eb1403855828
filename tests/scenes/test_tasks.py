"""The six task families of lvla.scenes.tasks."""

from __future__ import annotations

import numpy as np
import pytest

from lvla.scenes.model import Target
from lvla.scenes.tasks import FAMILIES, instruction_text, make_tasks
from lvla.scenes.warehouse import generate_warehouse
from tests.defaults import scene_config

LENGTHS = {"reach": 1, "reach_two": 2, "reach_three": 3, "reach_and_return": 2, "two_and_return": 3, "reverse_two": 2}


def _tasks(seed: int):
    w = generate_warehouse(seed, scene_config(), np.random.default_rng(seed))
    return w, make_tasks(w, np.random.default_rng(1000 + seed))


def test_family_ids_are_fixed():
    assert FAMILIES == ("reach", "reach_two", "reach_three", "reach_and_return", "two_and_return", "reverse_two")


@pytest.mark.parametrize("seed", range(8))
def test_six_families_with_the_right_shape(seed):
    w, tasks = _tasks(seed)
    pad = w.start_pad_id
    assert [t.task_id for t in tasks] == list(range(6))
    assert [t.family for t in tasks] == list(FAMILIES)
    assert all(t.env_id == w.env_id for t in tasks)
    for t in tasks:
        assert len(t.target_ids) == LENGTHS[t.family]
        drawn = t.target_ids[:-1] if t.family.endswith("return") else t.target_ids
        assert pad not in drawn and len(set(drawn)) == len(drawn)
        assert all(0 <= i < len(w.targets) for i in t.target_ids)
        assert t.instruction == t.instruction.lower() and not t.instruction.endswith(".")
        assert t.instruction.startswith("fly to ")
        positions = [t.instruction.index(w.targets[i].name) for i in drawn]
        assert positions == sorted(positions)  # names appear in visiting order
    by = {t.family: t for t in tasks}
    assert by["reverse_two"].target_ids == by["reach_two"].target_ids[::-1]
    assert by["reach_and_return"].target_ids[-1] == pad and by["two_and_return"].target_ids[-1] == pad
    assert by["reach_and_return"].instruction.endswith(", then return to the start pad")
    assert by["two_and_return"].instruction.endswith(", then return to the start pad")


def test_deterministic_and_seed_dependent():
    w, tasks = _tasks(0)
    assert make_tasks(w, np.random.default_rng(1000)) == tasks
    draws = {tuple(t.target_ids for t in make_tasks(w, np.random.default_rng(s))) for s in range(10)}
    assert len(draws) > 1


def test_instruction_texts():
    w, _ = _tasks(0)
    names = w.target_names()
    assert instruction_text(w, (1,)) == f"fly to {names[1]}"
    assert instruction_text(w, (1, 2)) == f"fly to {names[1]}, then to {names[2]}"
    assert instruction_text(w, (2, 1, 3)) == f"fly to {names[2]}, then to {names[1]}, then to {names[3]}"
    assert instruction_text(w, (1, 0)) == f"fly to {names[1]}, then return to the start pad"
    assert instruction_text(w, (1, 2, 0)) == f"fly to {names[1]}, then to {names[2]}, then return to the start pad"


def test_too_few_targets_is_refused():
    w, _ = _tasks(0)
    small = type(w)(w.env_id, w.workspace_lo, w.workspace_hi, w.obstacles, w.start_lo, w.start_hi, w.targets[:3])
    assert isinstance(small.targets[0], Target)
    with pytest.raises(ValueError, match="reach_three"):
        make_tasks(small, np.random.default_rng(0))
