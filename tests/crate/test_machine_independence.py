"""CRATE's demonstrations do not depend on the BLAS kernel, i.e. on the CPU that computes them.

Two subprocesses plan the same instances, one with OpenBLAS's Haswell kernels and one with its Sandybridge
kernels (``OPENBLAS_CORETYPE``): the sums round differently, as on two CPUs. An exact QP optimum moves by
rounding only; ADMM iterates accepted at a loose tolerance moved by up to 7 cm on these instances.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
KERNELS = ("Haswell", "Sandybridge")
N_TASKS = 6  # warehouse 0's tasks 0-5: task 1 holds a QP whose ADMM iterate moved by 0.33 with the kernel


def _avx2() -> bool:
    try:
        return "avx2" in Path("/proc/cpuinfo").read_text()
    except OSError:
        return False


@pytest.mark.skipif(not _avx2(), reason="the Haswell kernels need AVX2")
def test_demonstrations_agree_across_blas_kernels(tmp_path):
    outputs, kernels = [], []
    for kernel in KERNELS:
        out = tmp_path / f"{kernel}.npy"
        env = os.environ | {"OPENBLAS_CORETYPE": kernel, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
        run = subprocess.run(
            [sys.executable, "-m", "tests.crate.plan_one_warehouse", str(out), str(N_TASKS)],
            cwd=ROOT,
            env=env,
            capture_output=True,
            text=True,
            timeout=600,
        )
        assert run.returncode == 0, run.stderr[-2000:]
        kernels.append(run.stdout)
        outputs.append(np.load(out))
    assert all(k in used for k, used in zip(KERNELS, kernels, strict=True))  # the switch took effect
    a, b = outputs
    assert a.shape == b.shape and len(a) > 1000
    assert np.abs(a - b).max() < 1e-4  # metres: rounding, not a different trajectory
