"""The six-task figure: drawn from real scenes and CRATE demonstrations."""

from __future__ import annotations

import numpy as np
from PIL import Image

from lvla.crate.generate import instance_for
from lvla.crate.plan import plan_instance
from lvla.report.tasks_figure import tasks_figure
from lvla.scenes.tasks import make_tasks
from lvla.scenes.warehouse import generate_warehouse
from tests.crate.instances import SMALL
from tests.defaults import scene_config


def test_figure_is_written(tmp_path):
    warehouse = generate_warehouse(0, scene_config(), np.random.default_rng(1))
    tasks = make_tasks(warehouse, np.random.default_rng(2))
    paths = {t.task_id: [tr.position for tr in plan_instance(instance_for(warehouse, t), SMALL, 0)[0]] for t in tasks}
    frame = np.full((64, 64, 3), 128, dtype=np.uint8)
    out = tasks_figure(warehouse, tasks, paths, frame, tmp_path / "fig" / "tasks.png")
    image = np.asarray(Image.open(out).convert("RGB"))
    assert image.shape[0] > 500 and image.shape[1] > 1000
    assert image.std() > 20  # drawn, not blank
    assert [p.name for p in out.parent.iterdir()] == ["tasks.png"]  # written atomically, no temp left
