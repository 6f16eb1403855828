"""Experiment tracking: every pipeline stage run is exactly one MLflow run.

Library code receives a :class:`Tracker` as an argument and never imports a global one; tests pass a
:class:`NullTracker`, which only records the calls in memory. :func:`stage_tracker` opens the right one
for a stage: an :class:`MlflowTracker` run with the stage's params, tags ``lvla.stage``,
``lvla.git_commit`` and ``lvla.params_hash``, and artifacts under ``<project_root>/mlartifacts``.

mlflow is imported lazily (on entering a run), so ``import lvla.tracking`` stays cheap. A tracking
store that cannot be reached fails on entry, within seconds, with a :class:`TrackingError`.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import subprocess
import tempfile
import threading
import time
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from types import TracebackType
from typing import TYPE_CHECKING, Any, Protocol, TypeVar, runtime_checkable

from lvla.errors import LvlaError
from lvla.mappings import flatten, params_hash, to_json

os.environ.setdefault("MLFLOW_DISABLE_TELEMETRY", "true")
os.environ.setdefault("MLFLOW_SUPPRESS_PRINTING_URL_TO_STDOUT", "true")  # no "View run at" lines on stdout
os.environ.setdefault("MLFLOW_LOGGING_LEVEL", "WARNING")  # mlflow sets its loggers from this at import

if TYPE_CHECKING:
    from mlflow import MlflowClient

STAGE_TAG = "lvla.stage"
COMMIT_TAG = "lvla.git_commit"
PARAMS_HASH_TAG = "lvla.params_hash"
# Inside `dvc exp run` DVC names the experiment and its baseline commit in the environment; as tags they let
# the MLflow UI group a sweep's runs by experiment (search `tags."lvla.dvc_experiment" = 'lr3e-5'`).
DVC_EXPERIMENT_TAGS = {"DVC_EXP_NAME": "lvla.dvc_experiment", "DVC_EXP_BASELINE_REV": "lvla.dvc_baseline"}
ARTIFACT_DIR = "mlartifacts"
HEALTH_TIMEOUT_S = 3.0  # http(s): how long the /health probe may take
CONNECT_TIMEOUT_S = 20.0  # how long opening the client and experiment may take (remote stores)
SQLITE_CONNECT_TIMEOUT_S = 120.0  # local sqlite: already checked, but creating a new db runs all migrations
_MAX_BATCH = 100  # MLflow's per-request limit for params and for tags
_MAX_METRIC_BATCH = 1000
_FIX_HINT = (
    "set tracking.uri in params.yaml to a reachable store, start the tracking server, "
    "or set tracking.enabled: false to run without tracking"
)
_QUIET_LOGGERS = ("alembic", "mlflow.store.db.utils", "mlflow.store.db_migrations")
_T = TypeVar("_T")
_log = logging.getLogger(__name__)


class TrackingError(LvlaError, RuntimeError):
    """The tracking store cannot be used; the message names the URI and how to fix it."""


@runtime_checkable
class Tracker(Protocol):
    """What library code may record about the stage it runs in: params (nested mappings are flattened to
    dotted keys), metric values (optionally at a step), a file artifact (small output, figure,
    checkpoint), a mapping as a JSON artifact with a given file name, and string tags."""

    def log_params(self, params: Mapping[str, Any]) -> None: ...
    def log_metrics(self, metrics: Mapping[str, float], step: int | None = None) -> None: ...
    def log_artifact(self, path: str | Path) -> None: ...
    def log_dict(self, data: Mapping, name: str) -> None: ...
    def set_tags(self, tags: Mapping[str, str]) -> None: ...


def _git(root: Path, *args: str) -> str | None:
    """Stripped stdout of a git command in ``root``; None when git is missing or the command fails."""
    command = ["git", "--no-optional-locks", "-C", str(root), *args]
    try:
        done = subprocess.run(command, capture_output=True, text=True, timeout=10, check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout.strip() if done.returncode == 0 else None


def git_commit(project_root: str | Path) -> str:
    """``git rev-parse HEAD``, plus ``-dirty`` with uncommitted changes; ``unknown`` outside git or without commits."""
    commit = _git(Path(project_root), "rev-parse", "--verify", "--quiet", "HEAD")
    if not commit:
        return "unknown"
    return f"{commit}-dirty" if _git(Path(project_root), "status", "--porcelain") else commit


def _truncate(text: str, limit: int) -> str:
    """``text`` cut to at most ``limit`` characters, ending with a marker when cut."""
    if len(text) <= limit:
        return text
    marker = f"...[truncated from {len(text)} chars]"
    return text[: limit - len(marker)] + marker


class NullTracker:
    """A :class:`Tracker` that does no I/O and keeps every call in memory for tests to assert on.

    ``params`` holds flattened keys with the values as given, ``metrics`` a list of ``(step, dict)``,
    ``artifacts`` the logged paths and dict names in order, ``dicts`` each logged dict after the same JSON
    conversion the real tracker applies, ``tags`` the tags.
    """

    def __init__(self) -> None:
        self.params: dict[str, Any] = {}
        self.metrics: list[tuple[int | None, dict[str, float]]] = []
        self.artifacts: list[str] = []
        self.dicts: dict[str, Any] = {}
        self.tags: dict[str, str] = {}

    def log_params(self, params: Mapping[str, Any]) -> None:
        self.params.update(flatten(params))

    def log_metrics(self, metrics: Mapping[str, float], step: int | None = None) -> None:
        self.metrics.append((step, {key: float(value) for key, value in metrics.items()}))

    def log_artifact(self, path: str | Path) -> None:
        self.artifacts.append(str(path))

    def log_dict(self, data: Mapping, name: str) -> None:
        self.dicts[name] = json.loads(to_json(data))
        self.artifacts.append(name)

    def set_tags(self, tags: Mapping[str, str]) -> None:
        self.tags.update({key: str(value) for key, value in tags.items()})


def _resolve_uri(uri: str, project_root: Path) -> str:
    """``sqlite:///rel.db`` -> ``sqlite:////<project_root>/rel.db``; any other URI unchanged."""
    prefix = "sqlite:///"
    rest = uri[len(prefix) :]
    if not uri.startswith(prefix) or not rest or rest.startswith(("/", ":memory:")):
        return uri
    return prefix + str(project_root / rest)


def _check_sqlite(uri: str) -> None:
    """The db file's directory must exist (MLflow would silently create it) and the file be writable."""
    db = Path(uri[len("sqlite:///") :].split("?", 1)[0])
    if not db.parent.is_dir():
        raise TrackingError(f"tracking store {uri}: directory {db.parent} does not exist; create it or {_FIX_HINT}")
    target = db if db.exists() else db.parent
    if not os.access(target, os.W_OK):
        raise TrackingError(f"tracking store {uri}: {target} is not writable; {_FIX_HINT}")


def _check_http(uri: str) -> None:
    """A server that answers ``/health`` within :data:`HEALTH_TIMEOUT_S` (any status below 500)."""
    import urllib.error
    import urllib.request

    try:
        with urllib.request.urlopen(uri.rstrip("/") + "/health", timeout=HEALTH_TIMEOUT_S):
            return
    except urllib.error.HTTPError as err:
        if err.code < 500:  # it answers (401 with auth, 404 behind a proxy): MLflow's own calls decide
            return
        reason: object = f"HTTP {err.code}"
    except (OSError, ValueError) as err:  # URLError, timeouts, refused connections, malformed URLs
        reason = getattr(err, "reason", err)
    raise TrackingError(f"tracking server {uri} is not reachable ({reason}); {_FIX_HINT}")


def _check_reachable(uri: str) -> None:
    if uri.startswith("sqlite:///") and ":memory:" not in uri:
        _check_sqlite(uri)
    elif uri.startswith(("http://", "https://")):
        _check_http(uri)


def _bounded(fn: Callable[[], _T], uri: str, timeout: float = CONNECT_TIMEOUT_S) -> _T:
    """``fn()`` in a daemon thread; a :class:`TrackingError` when it raises or takes over ``timeout`` s."""
    box: dict[str, Any] = {}

    def target() -> None:
        try:
            box["value"] = fn()
        except BaseException as err:  # re-raised in the caller's thread
            box["error"] = err

    worker = threading.Thread(target=target, name="lvla-tracking-connect", daemon=True)
    worker.start()
    worker.join(timeout)
    if worker.is_alive():
        raise TrackingError(f"tracking store {uri} did not answer within {timeout:.0f} s; {_FIX_HINT}")
    error = box.get("error")
    if isinstance(error, TrackingError):
        raise error
    if error is not None:
        raise TrackingError(f"tracking store {uri} cannot be used ({error}); {_FIX_HINT}") from error
    return box["value"]


def _open_experiment(uri: str, experiment: str, artifact_location: str) -> tuple[MlflowClient, str]:
    """A client bound to ``uri`` and the id of the active experiment, created if missing."""
    from mlflow import MlflowClient

    client = MlflowClient(tracking_uri=uri)
    found = client.get_experiment_by_name(experiment)
    if found is None:
        try:
            return client, client.create_experiment(experiment, artifact_location=artifact_location)
        except Exception:  # another process may have created it in between: use theirs
            found = client.get_experiment_by_name(experiment)
            if found is None:
                raise
    if found.lifecycle_stage != "active":
        raise TrackingError(
            f"tracking store {uri}: experiment {experiment!r} is deleted; restore it (mlflow experiments "
            f"restore --experiment-id {found.experiment_id}) or set another tracking.experiment"
        )
    return client, found.experiment_id


def _quiet_logging() -> None:
    """Silence MLflow's and alembic's INFO chatter (DB creation and migrations) on a normal run."""
    for name in _QUIET_LOGGERS:
        logger = logging.getLogger(name)
        if logger.getEffectiveLevel() < logging.WARNING:
            logger.setLevel(logging.WARNING)


class MlflowTracker:
    """A :class:`Tracker` that is exactly one MLflow run, opened with ``with``. It ends FINISHED, or
    FAILED (KILLED on KeyboardInterrupt) when the block raises; the exception propagates.

    Relative ``sqlite:///`` paths resolve against ``project_root`` (default: the cwd); a new experiment
    stores its artifacts in ``<project_root>/mlartifacts``, an existing one keeps its location.
    """

    def __init__(
        self,
        stage: str,
        params: Mapping[str, Any],
        *,
        uri: str = "sqlite:///mlflow.db",
        experiment: str = "lvla",
        project_root: Path | None = None,
    ) -> None:
        self.stage = stage
        self.params = params
        self.project_root = Path(project_root if project_root is not None else Path.cwd()).resolve()
        self.uri = _resolve_uri(uri, self.project_root)
        self.experiment = experiment
        self.run_id: str | None = None
        self._client: MlflowClient | None = None
        self._finished = False

    @property
    def artifact_location(self) -> str:
        """Where a newly created experiment puts its artifacts (a file URI)."""
        return (self.project_root / ARTIFACT_DIR).as_uri()

    def __enter__(self) -> MlflowTracker:
        if self.run_id is not None:
            raise RuntimeError(f"MlflowTracker for stage {self.stage!r} was already entered; use a new one")
        _check_reachable(self.uri)
        import mlflow  # noqa: F401  - the slow import, here in the main thread rather than under the timeout

        _quiet_logging()  # after the import: mlflow (re)configures its own loggers when it loads

        timeout = SQLITE_CONNECT_TIMEOUT_S if self.uri.startswith("sqlite:") else CONNECT_TIMEOUT_S
        self._client, experiment_id = _bounded(
            lambda: _open_experiment(self.uri, self.experiment, self.artifact_location), self.uri, timeout
        )
        commit, digest = git_commit(self.project_root), params_hash(self.params)
        tags = {STAGE_TAG: self.stage, COMMIT_TAG: commit, PARAMS_HASH_TAG: digest}
        tags |= {tag: os.environ[var] for var, tag in DVC_EXPERIMENT_TAGS.items() if os.environ.get(var)}
        self.run_id = self._client.create_run(experiment_id, run_name=self.stage, tags=tags).info.run_id
        try:
            self.log_params(self.params)
        except BaseException:
            self._client.set_terminated(self.run_id, "FAILED")
            self._finished = True
            raise
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        client, run_id = self._require_run()
        self._finished = True
        if exc is None:
            client.set_terminated(run_id, "FINISHED")
            return
        status = "KILLED" if isinstance(exc, KeyboardInterrupt) else "FAILED"
        try:
            client.set_terminated(run_id, status)
        except Exception:  # never mask the stage's own error
            _log.warning("could not mark MLflow run %s as %s", run_id, status, exc_info=True)

    def _require_run(self) -> tuple[MlflowClient, str]:
        if self._client is None or self.run_id is None or self._finished:
            raise RuntimeError(f"MlflowTracker for stage {self.stage!r} is not an active run; use it in a with block")
        return self._client, self.run_id

    def log_params(self, params: Mapping[str, Any]) -> None:
        """Log flattened params in batches. Over-long values are truncated with a marker, and then the
        full params are also logged as the artifact ``params.json``. MLflow refuses to change a logged value."""
        from mlflow.entities import Param
        from mlflow.utils.validation import MAX_PARAM_VAL_LENGTH

        client, run_id = self._require_run()
        flat = flatten(params)
        texts = {key: value if isinstance(value, str) else to_json(value) for key, value in flat.items()}
        entries = [Param(key, _truncate(text, MAX_PARAM_VAL_LENGTH)) for key, text in texts.items()]
        for start in range(0, len(entries), _MAX_BATCH):
            client.log_batch(run_id, params=entries[start : start + _MAX_BATCH])
        if any(len(text) > MAX_PARAM_VAL_LENGTH for text in texts.values()):
            self.log_dict(params, "params.json")

    def log_metrics(self, metrics: Mapping[str, float], step: int | None = None) -> None:
        """Log metric values (at ``step``, default 0) in batches."""
        from mlflow.entities import Metric

        client, run_id = self._require_run()
        now = int(time.time() * 1000)
        entries = [Metric(key, float(value), now, step or 0) for key, value in metrics.items()]
        for start in range(0, len(entries), _MAX_METRIC_BATCH):
            client.log_batch(run_id, metrics=entries[start : start + _MAX_METRIC_BATCH])

    def log_artifact(self, path: str | Path) -> None:
        """Copy a file into the run's artifacts (top level, under its own name)."""
        client, run_id = self._require_run()
        if not Path(path).is_file():
            raise FileNotFoundError(f"artifact {path} is not a file")
        client.log_artifact(run_id, str(path))

    def log_dict(self, data: Mapping, name: str) -> None:
        """Write ``data`` as indented JSON to the artifact ``name`` (which may contain ``/`` subdirectories)."""
        client, run_id = self._require_run()
        relative = Path(name)
        with tempfile.TemporaryDirectory(prefix="lvla-artifact-") as tmp:
            file = Path(tmp, relative.name)
            file.write_text(to_json(data, indent=2) + "\n", encoding="utf-8")
            parent = relative.parent.as_posix()
            client.log_artifact(run_id, str(file), artifact_path=None if parent == "." else parent)

    def set_tags(self, tags: Mapping[str, str]) -> None:
        """Set tags in batches (values truncated to MLflow's limit)."""
        from mlflow.entities import RunTag
        from mlflow.utils.validation import MAX_TAG_VAL_LENGTH

        client, run_id = self._require_run()
        entries = [RunTag(key, _truncate(str(value), MAX_TAG_VAL_LENGTH)) for key, value in tags.items()]
        for start in range(0, len(entries), _MAX_BATCH):
            client.log_batch(run_id, tags=entries[start : start + _MAX_BATCH])


@contextlib.contextmanager
def stage_tracker(
    stage: str,
    params: Mapping[str, Any],
    *,
    uri: str,
    experiment: str,
    enabled: bool,
    project_root: Path | None = None,
) -> Iterator[Tracker]:
    """The tracker for one stage run: an :class:`MlflowTracker` run, or with ``enabled=False`` a
    :class:`NullTracker` that has already recorded the params and the stage and params-hash tags."""
    if enabled:
        with MlflowTracker(stage, params, uri=uri, experiment=experiment, project_root=project_root) as tracker:
            yield tracker
        return
    null = NullTracker()
    null.log_params(params)
    null.set_tags({STAGE_TAG: stage, PARAMS_HASH_TAG: params_hash(params)})
    yield null
