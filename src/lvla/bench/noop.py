"""`lvla bench noop`: how long `dvc repro` takes when every stage is up to date (the target is 3 s).

Run it after `make repro`. It first runs `dvc status` to refuse a pipeline that is not up to date
(the timing would then be the pipeline's, not DVC's check), then times `dvc repro` ``repeats`` times.
"""

from __future__ import annotations

import shutil
import subprocess
import time


def _dvc() -> str:
    found = shutil.which("dvc")
    if found is None:
        raise RuntimeError("dvc is not on PATH: run through `make bench`, or activate .venv")
    return found


def bench_noop(repeats: int = 3) -> list[float]:
    """Seconds per `dvc repro` on an up-to-date pipeline; RuntimeError naming the stale stages otherwise."""
    dvc = _dvc()
    status = subprocess.run([dvc, "status", "--quiet"], capture_output=True, text=True)
    if status.returncode != 0:
        stale = subprocess.run([dvc, "status"], capture_output=True, text=True).stdout
        raise RuntimeError(f"the pipeline is not up to date; run `make repro` first:\n{stale}")
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        done = subprocess.run([dvc, "repro"], capture_output=True, text=True)
        times.append(time.perf_counter() - started)
        if done.returncode != 0 or "Running stage" in done.stdout:
            raise RuntimeError(f"`dvc repro` was not a no-op:\n{done.stdout}{done.stderr}")
    return times
