"""lvla.tracking: MLflow runs read back through MlflowClient, the null tracker, hashing and fail-fast checks."""

from __future__ import annotations

import json
import socket
import subprocess
import sys
import textwrap
import time
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING

import pytest

from lvla.tracking import (
    COMMIT_TAG,
    PARAMS_HASH_TAG,
    STAGE_TAG,
    MlflowTracker,
    NullTracker,
    Tracker,
    TrackingError,
    git_commit,
    params_hash,
    stage_tracker,
)

if TYPE_CHECKING:
    from mlflow import MlflowClient

PARAMS = {"seed": 7, "formulas": {"per_structure": {"train": 12, "test": 3}, "depths": [1, 2]}, "name": "tiny"}


@pytest.fixture(scope="module")
def root(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One project root (db + mlartifacts) shared by the module's runs: creating the db costs seconds."""
    return tmp_path_factory.mktemp("project")


@pytest.fixture(scope="module")
def client(root: Path) -> MlflowClient:
    from mlflow import MlflowClient

    with MlflowTracker("warmup", {}, project_root=root):  # creates the db and the experiment
        pass
    return MlflowClient(tracking_uri=f"sqlite:///{root / 'mlflow.db'}")


def test_a_dvc_experiment_run_is_tagged_with_its_name_and_baseline(
    root: Path, client: MlflowClient, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("DVC_EXP_NAME", "lr3e-5")
    monkeypatch.setenv("DVC_EXP_BASELINE_REV", "f726efe")
    with MlflowTracker("train", {}, project_root=root) as tracker:
        pass
    tags = client.get_run(tracker.run_id).data.tags
    assert tags["lvla.dvc_experiment"] == "lr3e-5" and tags["lvla.dvc_baseline"] == "f726efe"


def test_run_records_params_metrics_tags_and_artifacts(root: Path, client: MlflowClient, tmp_path: Path) -> None:
    output = tmp_path / "summary.csv"
    output.write_text("a,b\n1,2\n")
    with stage_tracker(
        "formulas", PARAMS, uri="sqlite:///mlflow.db", experiment="lvla", enabled=True, project_root=root
    ) as tracker:
        assert isinstance(tracker, MlflowTracker) and isinstance(tracker, Tracker)
        for step in range(3):
            tracker.log_metrics({"loss": 1.0 / (step + 1), "acc": 0.5}, step=step)
        tracker.log_artifact(output)
        tracker.log_dict({"counts": {"train": 12}, "ok": True}, "report.json")
        tracker.set_tags({"note": "smoke"})
    run = client.get_run(tracker.run_id)
    assert run.info.status == "FINISHED" and run.info.run_name == "formulas"
    assert run.data.params == {
        "seed": "7",
        "formulas.per_structure.train": "12",
        "formulas.per_structure.test": "3",
        "formulas.depths": "[1, 2]",
        "name": "tiny",
    }
    tags = run.data.tags
    assert tags[STAGE_TAG] == "formulas" and tags[PARAMS_HASH_TAG] == params_hash(PARAMS)
    assert tags[COMMIT_TAG] == git_commit(root) == "unknown"  # tmp dirs are outside git
    assert tags["mlflow.runName"] == "formulas" and tags["note"] == "smoke"
    assert "lvla.dvc_experiment" not in tags  # not inside `dvc exp run`
    history = client.get_metric_history(tracker.run_id, "loss")
    assert [(m.step, m.value) for m in history] == [(0, 1.0), (1, 0.5), (2, pytest.approx(1 / 3))]
    assert {a.path for a in client.list_artifacts(tracker.run_id)} == {"summary.csv", "report.json"}
    local = Path(client.download_artifacts(tracker.run_id, "report.json", str(tmp_path)))
    assert json.loads(local.read_text()) == {"counts": {"train": 12}, "ok": True}


def test_artifacts_live_under_project_root(root: Path, client: MlflowClient) -> None:
    experiment = client.get_experiment_by_name("lvla")
    assert experiment.artifact_location == (root / "mlartifacts").as_uri()
    with MlflowTracker("fit", {"x": 1}, project_root=root) as tracker:
        tracker.log_dict({"a": [1, 2]}, "nested/out.json")
    run_dir = root / "mlartifacts" / tracker.run_id / "artifacts"
    assert json.loads((run_dir / "nested" / "out.json").read_text()) == {"a": [1, 2]}
    assert not (root / "mlruns").exists()


@pytest.mark.parametrize(("error", "status"), [(ValueError, "FAILED"), (KeyboardInterrupt, "KILLED")])
def test_failing_block_ends_run_and_propagates(
    root: Path, client: MlflowClient, error: type[BaseException], status: str
) -> None:
    with pytest.raises(error, match="boom"), MlflowTracker("monitor", {"x": 1}, project_root=root) as tracker:
        tracker.log_metrics({"partial": 1.0})
        raise error("boom")
    assert client.get_run(tracker.run_id).info.status == status
    with pytest.raises(RuntimeError, match="not an active run"):
        tracker.log_metrics({"late": 1.0})


def test_many_and_long_params_are_batched_and_truncated(root: Path, client: MlflowClient) -> None:
    from mlflow.utils.validation import MAX_PARAM_VAL_LENGTH

    params = {"grid": {f"p{i:03d}": i for i in range(250)}, "blob": "x" * (MAX_PARAM_VAL_LENGTH + 50)}
    with MlflowTracker("sweep", params, project_root=root) as tracker:
        pass
    logged = client.get_run(tracker.run_id).data.params
    assert len(logged) == 251 and logged["grid.p249"] == "249"
    assert len(logged["blob"]) == MAX_PARAM_VAL_LENGTH and "truncated" in logged["blob"]
    full = Path(client.download_artifacts(tracker.run_id, "params.json", str(root / "dl")))
    assert json.loads(full.read_text())["blob"] == params["blob"]


def test_relative_sqlite_uri_resolves_against_project_root(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    elsewhere = tmp_path / "cwd"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    tracker = MlflowTracker("s", {}, uri="sqlite:///db/runs.db", project_root=tmp_path / "proj")
    assert tracker.uri == f"sqlite:///{tmp_path / 'proj' / 'db' / 'runs.db'}"
    assert MlflowTracker("s", {}, uri="sqlite:////abs/x.db").uri == "sqlite:////abs/x.db"
    assert MlflowTracker("s", {}, uri="http://host:5000").uri == "http://host:5000"


def test_null_tracker_records_calls(tmp_path: Path) -> None:
    null = NullTracker()
    assert isinstance(null, Tracker)
    null.log_params({"a": {"b": 1}, "c": "d"})
    null.log_metrics({"m": 1}, step=2)
    null.log_metrics({"m": 3})
    null.log_artifact(tmp_path / "fig.png")
    null.log_dict({"k": (1, 2)}, "out.json")
    null.set_tags({"t": "v"})
    assert null.params == {"a.b": 1, "c": "d"}
    assert null.metrics == [(2, {"m": 1.0}), (None, {"m": 3.0})]
    assert null.artifacts == [str(tmp_path / "fig.png"), "out.json"]
    assert null.dicts == {"out.json": {"k": [1, 2]}}
    assert null.tags == {"t": "v"}
    null.log_dict({"path": tmp_path}, "paths.json")  # converted to JSON exactly like the real tracker does
    assert null.dicts["paths.json"] == {"path": str(tmp_path)}


def test_disabled_stage_tracker_is_a_null_tracker_and_writes_nothing(tmp_path: Path) -> None:
    with stage_tracker(
        "train", PARAMS, uri="sqlite:///mlflow.db", experiment="lvla", enabled=False, project_root=tmp_path
    ) as tracker:
        assert isinstance(tracker, NullTracker)
        assert tracker.params["formulas.per_structure.train"] == 12
        assert tracker.tags == {STAGE_TAG: "train", PARAMS_HASH_TAG: params_hash(PARAMS)}
    assert list(tmp_path.iterdir()) == []


def test_git_commit(tmp_path: Path) -> None:
    assert git_commit(tmp_path) == "unknown"

    def git(*args: str) -> str:
        command = ["git", "-C", str(tmp_path), "-c", "user.name=t", "-c", "user.email=t@t", *args]
        return subprocess.run(command, check=True, capture_output=True, text=True).stdout.strip()

    git("init", "-q")
    assert git_commit(tmp_path) == "unknown"  # no commits yet
    (tmp_path / "f.txt").write_text("1")
    git("add", "f.txt")
    git("commit", "-q", "-m", "one")
    head = git("rev-parse", "HEAD")
    assert git_commit(tmp_path) == head
    (tmp_path / "f.txt").write_text("2")
    assert git_commit(tmp_path) == f"{head}-dirty"


@pytest.fixture
def silent_server() -> Iterator[str]:
    """A port that accepts TCP connections (backlog) but never answers an HTTP request."""
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        sock.listen(8)
        yield f"http://127.0.0.1:{sock.getsockname()[1]}"


@pytest.mark.parametrize("which", ["refused", "silent"])
def test_unreachable_http_server_fails_fast(which: str, silent_server: str, tmp_path: Path) -> None:
    uri = "http://127.0.0.1:9" if which == "refused" else silent_server
    start = time.monotonic()
    with (
        pytest.raises(TrackingError, match="tracking.enabled: false") as info,
        MlflowTracker("s", {}, uri=uri, project_root=tmp_path),
    ):
        pytest.fail("the block must not run")
    assert time.monotonic() - start < 5
    assert uri in str(info.value) and "tracking.uri" in str(info.value)


def test_sqlite_in_missing_directory_fails_fast(tmp_path: Path) -> None:
    uri = "sqlite:///missing/dir/mlflow.db"
    with (
        pytest.raises(TrackingError, match="does not exist") as info,
        MlflowTracker("s", {}, uri=uri, project_root=tmp_path),
    ):
        pytest.fail("the block must not run")
    assert str(tmp_path / "missing" / "dir") in str(info.value)
    assert not (tmp_path / "missing").exists()  # MLflow itself would have created it


def test_sequential_processes_share_one_db_and_print_nothing(tmp_path: Path) -> None:
    script = textwrap.dedent(
        """
        import logging, sys
        from pathlib import Path
        logging.basicConfig(level=logging.INFO)  # an app that logs at INFO must still see no MLflow chatter
        from lvla.tracking import stage_tracker
        with stage_tracker(sys.argv[1], {"n": 1}, uri="sqlite:///mlflow.db", experiment="lvla", enabled=True,
                           project_root=Path(sys.argv[2])) as tracker:
            tracker.log_metrics({"m": 1.0})
        """
    )
    for stage in ("first", "second"):
        done = subprocess.run([sys.executable, "-c", script, stage, str(tmp_path)], capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        assert (done.stdout, done.stderr) == ("", "")
    from mlflow import MlflowClient

    client = MlflowClient(tracking_uri=f"sqlite:///{tmp_path / 'mlflow.db'}")
    runs = client.search_runs([client.get_experiment_by_name("lvla").experiment_id])
    assert sorted(run.info.run_name for run in runs) == ["first", "second"]
    assert {run.info.status for run in runs} == {"FINISHED"}


def test_stage_outputs_do_not_depend_on_tracking(tmp_path, monkeypatch) -> None:
    """A stage writes the same bytes with MLflow recording it and with the null tracker."""
    import sys

    from tests.defaults import ROOT, params_with

    sys.path.insert(0, str(ROOT / "pipeline"))
    import formulas
    from _common import run_stage

    small = {"formulas": {"per_structure": {"train": 2, "unseen_parameter": 1, "unseen_structure": 2}}}
    monkeypatch.chdir(tmp_path)
    (tmp_path / "dvc.yaml").write_text((ROOT / "dvc.yaml").read_text())
    written = {}
    for enabled in (True, False):
        (tmp_path / "params.yaml").write_text(params_with({**small, "tracking": {"enabled": enabled}}))
        monkeypatch.setattr(sys, "argv", ["formulas.py", "--bank", f"bank-{enabled}.parquet"])
        run_stage("formulas", formulas.formulas, paths=("bank",))
        written[enabled] = (tmp_path / f"bank-{enabled}.parquet").read_bytes()
    assert (tmp_path / "mlflow.db").is_file() and written[True] == written[False]
