"""Temporary copies of the repository in which `dvc repro` runs for real, on the tiny profile.

The whole tiny chain runs once per test session (:func:`pipeline`), on whichever pytest-xdist worker asks
first; every other worker waits for it and takes its own copy. A test that only reads its outputs uses it
directly, and a test that changes something gets its own copy of the finished run (:func:`ran_repo`), in
which everything is already up to date. :func:`tiny_repo` is a fresh copy where nothing has run. The copies
of one worker share one Prefect server (one ``PREFECT_HOME``), stopped at the end.
"""

from __future__ import annotations

import fcntl
import json
import os
import re
import shutil
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
VENV_BIN = Path(sys.executable).parent
_STAGE_LINE = re.compile(r"^(\S+):\s*$", flags=re.M)


def _project_files() -> list[str]:
    """Tracked and untracked-but-not-ignored files: what a clone plus the working tree holds."""
    out = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard", "-z"],
        cwd=ROOT,
        check=True,
        capture_output=True,
    ).stdout
    return [p for p in out.decode().split("\0") if p and (ROOT / p).is_file()]


class Repo:
    """A project copy with helpers to run commands in it."""

    def __init__(self, path: Path, prefect_home: Path) -> None:
        self.path = path
        self.env = {
            **os.environ,
            "PATH": f"{VENV_BIN}{os.pathsep}{os.environ.get('PATH', '')}",
            "LVLA_PROGRESS": "0",
            "PREFECT_HOME": str(prefect_home),
        }

    def run(self, *cmd: str, check: bool = True) -> subprocess.CompletedProcess:
        # A hang guard, not a speed check: on an AVX2-only 2-vCPU machine the tiny chain's `dvc repro` passed 900 s
        # whenever other work ran beside the suite.
        proc = subprocess.run(cmd, cwd=self.path, env=self.env, capture_output=True, text=True, timeout=2400)
        if check and proc.returncode != 0:
            raise AssertionError(f"{' '.join(cmd)} failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}")
        return proc

    def dvc(self, *args: str, check: bool = True) -> subprocess.CompletedProcess:
        return self.run(str(VENV_BIN / "dvc"), *args, check=check)

    def stale(self) -> set[str]:
        """The stages `dvc status` reports changed (their own deps, params or outs differ from dvc.lock)."""
        return set(_STAGE_LINE.findall(self.dvc("status").stdout))

    def locked_cmd(self, stage: str) -> list[str]:
        """The stage's resolved command line as dvc.lock records it (to run one script by hand)."""
        return yaml.safe_load((self.path / "dvc.lock").read_text())["stages"][stage]["cmd"].split()

    def params(self) -> dict:
        return yaml.safe_load((self.path / "params.yaml").read_text())

    def set_param(self, dotted: str, value: object) -> None:
        path = self.path / "params.yaml"
        data = yaml.safe_load(path.read_text())
        node = data
        *parents, leaf = dotted.split(".")
        for key in parents:
            node = node[key]
        node[leaf] = value
        path.write_text(yaml.safe_dump(data, sort_keys=False))


# The modules whose tests on a copy take longest (`--durations`: 115 s and 40 s on the AMD machine), handed out
# first so that neither worker is left with one of them at the end.
_LONGEST_COPIES = ("test_reliability.py", "test_pipeline.py")


def _longest_first(item: pytest.Item) -> int:
    name = item.path.name
    return _LONGEST_COPIES.index(name) if name in _LONGEST_COPIES else len(_LONGEST_COPIES)


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Schedule the tiny chain's one run first and its copies last (`make test` runs `--dist loadgroup`).

    The tests that read the run itself form one group, the largest work unit, so xdist hands it out first and
    its worker starts the chain at once. Each test on a copy of the run (:func:`ran_repo`) is a unit of its own,
    moved to the end: the other worker runs the rest of the suite meanwhile, and both share the copies once the
    run is there (a worker that asks before waits for it, :func:`pipeline`)."""
    on_copy = [item for item in items if "ran_repo" in getattr(item, "fixturenames", ())]
    rest = [item for item in items if "ran_repo" not in getattr(item, "fixturenames", ())]
    for item in rest:
        if "pipeline" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.xdist_group("tiny_run"))
    items[:] = rest + sorted(on_copy, key=_longest_first)


def ran(proc: subprocess.CompletedProcess) -> set[str]:
    """The stages a `dvc repro` ran."""
    return set(re.findall(r"Running stage '([^']+)'", proc.stdout))


def _fresh_copy(dest: Path, prefect_home: Path) -> Repo:
    for rel in _project_files():
        target = dest / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / rel, target)
    repo = Repo(dest, prefect_home)
    repo.run("git", "init", "-q")
    repo.run(str(VENV_BIN / "lvla"), "params", "apply", "profiles/tiny.yaml")
    return repo


@pytest.fixture(scope="session")
def prefect_home(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    home = tmp_path_factory.mktemp("prefect")
    yield home
    env = {**os.environ, "PREFECT_HOME": str(home)}
    subprocess.run(
        [sys.executable, "-c", "from lvla.parallel import stop_server; stop_server()"],
        env=env,
        capture_output=True,
        check=False,
        timeout=120,
    )


def _shared_root(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A folder every xdist worker of this session sees (the parent of the per-worker base folders); without
    xdist, this session's own base folder."""
    base = tmp_path_factory.getbasetemp()
    return base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base


def _run_the_chain(shared: Path, prefect_home: Path) -> None:
    """The tiny chain through `dvc repro`, committed, in ``shared/lvla``; its output beside it in ``first.json``."""
    repo = _fresh_copy(shared / "lvla", prefect_home)
    first = repo.dvc("repro")
    repo.run("git", "add", "-A")
    repo.run("git", "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "tiny run")
    (shared / "first.json").write_text(json.dumps({"args": first.args, "stdout": first.stdout, "stderr": first.stderr}))


@pytest.fixture(scope="session")
def pipeline(tmp_path_factory: pytest.TempPathFactory, prefect_home: Path) -> tuple[Repo, subprocess.CompletedProcess]:
    """The tiny chain, run once through `dvc repro` and committed: (this worker's copy of it, the run's output).

    The first worker to ask runs it under a file lock; a later one waits on the lock and copies the finished
    run. A failed run is recorded, so the other worker fails at once with its message instead of running it
    again."""
    shared = _shared_root(tmp_path_factory) / "tiny_run"
    shared.mkdir(exist_ok=True)
    failed = shared / "failed.txt"
    with open(shared / "lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if failed.exists():
            raise AssertionError(f"the tiny chain failed on another worker:\n{failed.read_text()}")
        if not (shared / "first.json").exists():
            try:
                _run_the_chain(shared, prefect_home)
            except BaseException as error:
                failed.write_text(str(error))
                raise
    dest = tmp_path_factory.mktemp("pipeline") / "lvla"
    shutil.copytree(shared / "lvla", dest, symlinks=True)
    first = json.loads((shared / "first.json").read_text())
    return Repo(dest, prefect_home), subprocess.CompletedProcess(first["args"], 0, first["stdout"], first["stderr"])


@pytest.fixture
def ran_repo(pipeline: tuple[Repo, subprocess.CompletedProcess], tmp_path: Path, prefect_home: Path) -> Repo:
    """A copy of the finished tiny run (caches, lock, MLflow store and git history included): all up to date."""
    dest = tmp_path / "lvla"
    shutil.copytree(pipeline[0].path, dest, symlinks=True)
    return Repo(dest, prefect_home)


@pytest.fixture
def tiny_repo(tmp_path: Path, prefect_home: Path) -> Repo:
    """The repository copied to a temporary folder, git-initialised, with the tiny profile applied; nothing run."""
    return _fresh_copy(tmp_path / "lvla", prefect_home)
