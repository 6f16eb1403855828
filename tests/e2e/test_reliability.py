"""Reproducibility across runners and worker counts, and crash safety under SIGKILL, on the tiny profile."""

from __future__ import annotations

import hashlib
import os
import signal
import subprocess
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest

pytestmark = pytest.mark.e2e
DATA = ("formulas", "scenes", "crate", "monitor", "render", "curate")


def _digests(root: Path) -> dict[str, str]:
    """sha256 of every file the data stages wrote."""
    files = sorted(p for stage in DATA for p in (root / "artifacts" / stage).rglob("*") if p.is_file())
    assert files
    return {str(p.relative_to(root)): hashlib.sha256(p.read_bytes()).hexdigest() for p in files}


def test_data_stages_are_byte_identical_across_runs_runners_workers_and_dask(pipeline, ran_repo, tmp_path, monkeypatch):
    tiny_repo = ran_repo
    first = _digests(pipeline[0].path)  # threads runner, 1 worker (the tiny profile)

    tiny_repo.dvc("repro", "--force", "curate", "render")  # a plain rerun of every data stage
    assert _digests(tiny_repo.path) == first

    tiny_repo.set_param("orchestration.runner", "processes")  # the stages that fan out, on two processes
    tiny_repo.set_param("orchestration.workers", 2)
    tiny_repo.dvc("repro", "--force", "--single-item", "crate", "render")
    assert _digests(tiny_repo.path) == first

    from distributed import LocalCluster

    # The workers start in another directory than the project, as on a real cluster: a stage that handed
    # them a relative path would write outside the project (and fail here).
    monkeypatch.chdir(tmp_path)
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, host="127.0.0.1"
    ) as cluster:
        tiny_repo.set_param("orchestration.runner", "dask")
        tiny_repo.set_param("orchestration.dask_address", cluster.scheduler_address)
        ran = tiny_repo.dvc("repro", "--force", "--single-item", "crate", "render")
        assert "Running stage 'crate'" in ran.stdout and "Running stage 'render'" in ran.stdout
        # The cluster's scheduler really received the stages' tasks (it keeps their prefixes after they finish).
        assert cluster.scheduler.task_prefixes, "no task reached the Dask cluster"
    assert _digests(tiny_repo.path) == first


def _wait_for(predicate, timeout: float) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.05)
    return False


def test_sigkill_mid_write_leaves_no_truncated_file_and_the_next_repro_completes(ran_repo):
    tiny_repo = ran_repo
    render = tiny_repo.path / "artifacts/render"
    for shard in render.glob("frames-*.parquet"):
        shard.unlink()
    proc = subprocess.Popen(
        [str(Path(tiny_repo.env["PATH"].split(os.pathsep)[0]) / "dvc"), "repro", "render"],
        cwd=tiny_repo.path,
        env=tiny_repo.env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    # Kill the whole stage (dvc, the stage process and its workers) as soon as the first shard is being written.
    started = _wait_for(lambda: render.is_dir() and any(render.iterdir()), timeout=300)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    assert started, "the render stage never started writing"
    assert proc.returncode == -signal.SIGKILL  # killed, not finished before the kill
    for shard in render.glob("frames-*.parquet"):  # whatever was renamed into place is complete
        pq.read_table(shard)
    tiny_repo.dvc("repro", "render")
    status = tiny_repo.dvc("status", "render")
    assert "changed" not in status.stdout, status.stdout
    assert not list(render.glob(".*.tmp"))  # no temporary file survives the rerun
    for shard in render.glob("frames-*.parquet"):
        pq.read_table(shard)
