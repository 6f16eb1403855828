"""Run by test_machine_independence in a subprocess: CRATE on warehouse 0's first tasks, positions saved.

Usage: python -m tests.crate.plan_one_warehouse OUT.npy N_TASKS. Prints the BLAS kernels in use, so that the
test can tell that the kernel switch took effect.
"""

from __future__ import annotations

import sys

import numpy as np
import threadpoolctl

from lvla.crate.generate import instance_for, plan_and_check
from lvla.crate.plan import CrateConfig
from lvla.scenes.model import SceneConfig
from lvla.scenes.tasks import make_tasks
from lvla.scenes.warehouse import generate_warehouse
from lvla.seeds import rng_for
from tests.defaults import PARAMS


def main(out: str, n_tasks: int) -> None:
    params = PARAMS
    warehouse = generate_warehouse(0, SceneConfig.from_params(params.scenes), rng_for(params.seed, "scenes", 0))
    tasks = make_tasks(warehouse, rng_for(params.seed, "scenes", "tasks", 0))[:n_tasks]
    spec = CrateConfig.from_params(params.crate, params.rate_hz)
    positions = [t.position for task in tasks
                 for t in plan_and_check((instance_for(warehouse, task), spec, params.seed))[0]]  # fmt: skip
    np.save(out, np.concatenate(positions))
    print(sorted({i.get("architecture", "?") for i in threadpoolctl.threadpool_info()}))


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]))
