"""Run by test_machine_independence in a subprocess: CRATE on warehouse 0's first tasks, positions saved.

Usage: python -m tests.crate.plan_one_warehouse OUT.npy N_TASKS. Prints the BLAS kernels in use, so that the
test can tell that the kernel switch took effect.
"""

from __future__ import annotations

import sys

import numpy as np
import threadpoolctl

from lvla.commands.common import scene_instances
from lvla.crate.generate import plan_and_check
from lvla.crate.plan import CrateConfig
from lvla.errors import ParamsError
from tests.defaults import PARAMS


def main(out: str, n_tasks: int) -> None:
    params = PARAMS
    instances = scene_instances(params)[:n_tasks]  # warehouse-major: warehouse 0's tasks come first
    if {i.env_id for i in instances} != {0}:
        raise ParamsError(f"warehouse 0 has fewer than {n_tasks} tasks in params.yaml; ask for fewer")
    spec = CrateConfig.from_params(params.crate, params.rate_hz)
    positions = [t.position for inst in instances for t in plan_and_check((inst, spec, params.seed))[0]]
    np.save(out, np.concatenate(positions))
    print(sorted({i.get("architecture", "?") for i in threadpoolctl.threadpool_info()}))


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]))
