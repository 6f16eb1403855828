"""A temporary copy of the repository in which `dvc repro` runs for real."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
VENV_BIN = Path(sys.executable).parent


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

    def __init__(self, path: Path) -> None:
        self.path = path
        self.env = {
            **os.environ,
            "PATH": f"{VENV_BIN}{os.pathsep}{os.environ.get('PATH', '')}",
            "LVLA_PROGRESS": "0",
            "PREFECT_HOME": str(path / ".prefect"),
        }

    def run(self, *cmd: str, check: bool = True) -> subprocess.CompletedProcess:
        proc = subprocess.run(cmd, cwd=self.path, env=self.env, capture_output=True, text=True, timeout=900)
        if check and proc.returncode != 0:
            raise AssertionError(f"{' '.join(cmd)} failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}")
        return proc

    def dvc(self, *args: str, check: bool = True) -> subprocess.CompletedProcess:
        return self.run(str(VENV_BIN / "dvc"), *args, check=check)

    def set_param(self, dotted: str, value: object) -> None:
        import yaml

        path = self.path / "params.yaml"
        data = yaml.safe_load(path.read_text())
        node = data
        *parents, leaf = dotted.split(".")
        for key in parents:
            node = node[key]
        node[leaf] = value
        path.write_text(yaml.safe_dump(data, sort_keys=False))


@pytest.fixture
def tiny_repo(tmp_path: Path) -> Iterator[Repo]:
    """The repository copied to a temporary folder, git- and DVC-initialised, with the tiny profile applied.

    A Prefect server a stage started for the copy is stopped afterwards, so none outlives the test.
    """
    dest = tmp_path / "lvla"
    for rel in _project_files():
        target = dest / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / rel, target)
    repo = Repo(dest)
    repo.run("git", "init", "-q")
    repo.run(str(VENV_BIN / "lvla"), "params", "apply", "profiles/tiny.yaml")
    yield repo
    repo.run(sys.executable, "-c", "from lvla.parallel import stop_server; stop_server()", check=False)
