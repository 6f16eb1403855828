"""Prefect 3 fan-out: run one function over many items inside a pipeline stage, results in item order.

``fan_out(fn, items, runner=..., workers=...)`` runs ``fn(item)`` per item as tasks of one Prefect flow
run and returns the results in item order, so they never depend on the runner or worker count. Prefect
caching and result persistence are off (DVC owns caching). For "processes" and "dask", ``fn`` and the
items must be picklable: use a top-level function (pickled by reference, imported by the worker) and
call ``fan_out`` under ``if __name__ == "__main__":`` (workers are spawned). Import this module before
``prefect``, so the quiet defaults set below (WARNING logs, no analytics or API logs) take effect.

Start-up, 2-core dev box, Prefect 3.9.4: seconds for ``fan_out(operator.neg, range(8))`` in a fresh
process (prefect import included) / for the whole process / for a repeated call in that process.

=========================  ================  ================  ================  ================
approach                   threads w=1       threads w=2       processes w=1     processes w=2
=========================  ================  ================  ================  ================
(a) ephemeral server       7.0 / 9.5 / 0.3   6.8 / 8.1 / 0.3   15.9 / 26 / 8.9   15.0 / 24 / 8.5
(b) server running         1.4 / 2.0 / 0.3   1.3 / 1.8 / 0.2   3.7 / 6.6 / 2.6   3.5 / 6.2 / 2.4
(b) server started here    4.5 / 5.3         4.4 / 5.1         7.1 / 10.4        6.7 / 9.7
=========================  ================  ================  ================  ================

(a) starts a uvicorn server per process and again per process-pool worker, all on one SQLite file
("database is locked", traceback noise at exit). (c) No 3.9 setting runs tasks without an API:
``PREFECT_SERVER_EPHEMERAL_ENABLED=false`` only raises "No Prefect API URL provided". Chosen: (b). The
first ``fan_out`` (under a file lock) spawns a watchdog, ``python -m lvla.parallel --serve``, which runs
``prefect server start --host 127.0.0.1 --no-services --no-ui`` on a free port and then publishes
``{"url", "pid"}`` in ``$PREFECT_HOME/lvla-server.json`` for later calls, stages and workers. A record
whose pid is dead, no watchdog, or whose ``/api/health`` fails is stale and replaced (the very first start
also creates the database: ~12.6 s once). Each ``fan_out`` holds a shared lock on ``lvla-server.users``;
the watchdog stops the server after ``LVLA_PREFECT_SERVER_IDLE_S`` (default 600) s without users, or when
the record stops naming it; ``stop_server()`` stops it now. A ``PREFECT_API_URL`` of the user's own is
used as is; ``LVLA_PREFECT_SERVER=0`` gives plain (a).
"""

from __future__ import annotations

import contextlib
import fcntl
import functools
import json
import logging
import os
import pickle
import signal
import socket
import subprocess
import sys
import threading
import time
import traceback
import uuid
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import Any

for _key, _value in {
    "PREFECT_HOME": str(Path.cwd() / ".prefect"),
    "PREFECT_LOGGING_LEVEL": "WARNING",
    "PREFECT_SERVER_LOGGING_LEVEL": "WARNING",
    "PREFECT_SERVER_ANALYTICS_ENABLED": "false",
    "PREFECT_CLOUD_ENABLE_ORCHESTRATION_TELEMETRY": "false",
    "PREFECT_TELEMETRY_ENABLE_RESOURCE_METRICS": "false",
    "PREFECT_SERVER_UI_ENABLED": "false",
    "PREFECT_LOGGING_TO_API_ENABLED": "false",
    "PREFECT_LOGGING_TO_API_WHEN_MISSING_FLOW": "ignore",
    "PREFECT_RESULTS_PERSIST_BY_DEFAULT": "false",
    "PREFECT_TASKS_DEFAULT_NO_CACHE": "true",
    "DASK_LOGGING__DISTRIBUTED": "warning",
}.items():
    os.environ.setdefault(_key, _value)

RUNNERS = ("threads", "processes", "dask")
_STATE, _START_LOCK, _USERS, _LOG = "lvla-server.json", "lvla-server.lock", "lvla-server.users", "lvla-server.log"
_JOBS: dict[str, tuple[Callable[[Any], Any], list[Any], str]] = {}
_CHILD: subprocess.Popen[bytes] | None = None  # the watchdog this process started, kept to reap it
_OWN_URL: str | None = None  # the URL of our standing server, once this process has used it
_SESSIONS, _SESSION_LOCK = 0, threading.Lock()


class FanOutError(RuntimeError):
    """One item of a ``fan_out`` failed; ``index`` is its position, the original error is chained."""

    def __init__(self, message: str, index: int | None = None) -> None:
        super().__init__(message)
        self.index = index


class _Failure:
    """Picklable record of an exception raised for one item, in whatever process ran it."""

    def __init__(self, exc: BaseException) -> None:
        self.type_name, self.message = type(exc).__name__, str(exc)
        self.tb = "".join(traceback.format_exception(exc))
        self.exc: BaseException | None = exc
        try:  # keep the original only if it survives the trip back from a worker process
            pickle.loads(pickle.dumps(exc))
        except Exception:
            self.exc = None


def _run_item(fn: Callable[[Any], Any], item: Any) -> Any:
    """The task body: ``fn(item)``; an exception comes back as a ``_Failure`` (no Prefect error log flood)."""
    try:
        return fn(item)
    except Exception as exc:
        return _Failure(exc)


@functools.cache
def _item_task() -> Any:
    """The one Prefect task wrapping ``_run_item``: no cache, nothing persisted."""
    from prefect import task
    from prefect.cache_policies import NO_CACHE

    return task(_run_item, name="lvla-item", cache_policy=NO_CACHE, persist_result=False, log_prints=False)


def _fan_out_flow(job: str) -> tuple[list[Any], tuple[int, _Failure] | None]:
    """The flow body. ``job`` keys ``_JOBS``: items never enter flow parameters or serialized contexts."""
    from prefect.futures import as_completed
    from tqdm import tqdm

    fn, items, desc = _JOBS[job]
    futures = [_item_task().submit(fn, item) for item in items]
    index = {id(future): i for i, future in enumerate(futures)}
    results: list[Any] = [None] * len(items)
    with tqdm(total=len(items), desc=desc, file=sys.stderr, disable=os.environ.get("LVLA_PROGRESS") == "0") as bar:
        for future in as_completed(futures):
            try:
                value = future.result()
            except Exception as exc:  # a Prefect-level failure: crashed worker, unpicklable fn or item, ...
                value = _Failure(exc)
            if isinstance(value, _Failure):
                return results, (index[id(future)], value)  # leaving the flow cancels tasks not yet started
            results[index[id(future)]] = value
            bar.update()
    return results, None


def _task_runner(runner: str, workers: int, dask_address: str | None) -> Any:
    """The Prefect task runner; a local dask cluster binds 127.0.0.1 and has no dashboard."""
    from prefect.task_runners import ProcessPoolTaskRunner, ThreadPoolTaskRunner

    if runner != "dask":
        return (ThreadPoolTaskRunner if runner == "threads" else ProcessPoolTaskRunner)(max_workers=workers)
    from prefect_dask import DaskTaskRunner

    if dask_address:
        return DaskTaskRunner(address=dask_address)
    cluster = {"n_workers": workers, "threads_per_worker": 1, "processes": True, "host": "127.0.0.1"}
    return DaskTaskRunner(cluster_kwargs={**cluster, "dashboard_address": None})


def fan_out(
    fn: Callable[[Any], Any],
    items: Iterable[Any],
    *,
    runner: str = "processes",
    workers: int = 2,
    dask_address: str | None = None,
    desc: str = "items",
) -> list[Any]:
    """Return ``[fn(item) for item in items]``, computed as Prefect tasks on ``runner``, in item order.

    ``runner`` is "threads", "processes" or "dask"; ``workers`` bounds the parallel tasks (with a
    ``dask_address`` the running cluster's size decides instead). A tqdm bar on stderr (``desc``) counts
    finished items unless ``LVLA_PROGRESS=0``. The first failing item raises ``FanOutError``.
    """
    if runner not in RUNNERS:
        raise ValueError(f"unknown runner {runner!r}; allowed: {', '.join(RUNNERS)}")
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    if dask_address is not None and runner != "dask":
        raise ValueError("dask_address is only used with runner='dask'")
    items = list(items)
    if not items:
        return []
    job = uuid.uuid4().hex
    _JOBS[job] = (fn, items, desc)
    try:
        with _api_session():
            from prefect import flow

            body = flow(
                _fan_out_flow,
                name="lvla-fan-out",
                task_runner=_task_runner(runner, workers, dask_address),
                persist_result=False,
                validate_parameters=False,
                log_prints=False,
            )
            results, failure = body(job)
    finally:
        del _JOBS[job]
    if failure is None:
        return results
    index, record = failure
    shown = repr(items[index])
    shown = shown if len(shown) <= 100 else shown[:97] + "..."
    err = FanOutError(f"fan_out item {index} ({shown}) failed: {record.type_name}: {record.message}", index)
    cause = record.exc or RuntimeError(f"{record.type_name}: {record.message}")
    if cause.__traceback__ is None:  # it came back from a worker process: keep that traceback readable
        err.add_note("traceback in the worker:\n" + record.tb)
    raise err from cause


@contextlib.contextmanager
def _flock(path: Path, mode: int) -> Iterator[Any]:
    """Hold a blocking flock (``fcntl.LOCK_SH`` or ``LOCK_EX``) on ``path``; closing the file releases it."""
    with open(path, "a") as handle:
        fcntl.flock(handle, mode)
        yield handle


@contextlib.contextmanager
def _api_session() -> Iterator[None]:
    """Point Prefect at the standing server of ``$PREFECT_HOME`` (started on demand) for one fan_out."""
    if os.environ.get("PREFECT_API_URL", _OWN_URL) != _OWN_URL or os.environ.get("LVLA_PREFECT_SERVER") == "0":
        yield  # a server of the user's own, or plain ephemeral mode
        return
    home = Path(os.environ["PREFECT_HOME"])
    home.mkdir(parents=True, exist_ok=True)
    with _flock(home / _START_LOCK, fcntl.LOCK_EX) as start_lock, _flock(home / _USERS, fcntl.LOCK_SH):
        url = _ensure_server(home)
        fcntl.flock(start_lock, fcntl.LOCK_UN)
        from prefect.events.worker import EventsWorker
        from prefect.settings import PREFECT_API_URL, temporary_settings

        _use_url(url, +1)
        quiet = logging.getLogger("EventsWorker")  # its drain warns "Still processing items" even when fast
        try:
            with temporary_settings(updates={PREFECT_API_URL: url}):
                yield
        finally:  # deliver the run events now: the shared events worker would keep a stale URL after a restart
            level = quiet.level
            quiet.setLevel(logging.ERROR)
            try:
                EventsWorker.drain_all(timeout=10, at_exit=False)
            finally:
                quiet.setLevel(level)
                _use_url(url, -1)


def _use_url(url: str, delta: int) -> None:
    """Count open sessions; while any is open, ``PREFECT_API_URL`` is ``url`` in the env and global settings.

    Threads that Prefect starts itself (e.g. the process pool's event forwarder) do not inherit context
    variables and fall back to the global settings; without the URL there they start an ephemeral server.
    """
    global _OWN_URL, _SESSIONS
    from prefect.context import refresh_global_settings_context

    with _SESSION_LOCK:
        _SESSIONS += delta
        if delta > 0:
            os.environ["PREFECT_API_URL"] = _OWN_URL = url
        elif _SESSIONS == 0 and os.environ.get("PREFECT_API_URL") == url:
            del os.environ["PREFECT_API_URL"]
        refresh_global_settings_context()


def _read_state(home: Path) -> dict[str, Any]:
    """The ``{"url", "pid", "port"}`` record a watchdog publishes once its server answers (or ``{}``)."""
    try:
        return json.loads((home / _STATE).read_text())
    except (OSError, ValueError):
        return {}


def _healthy(url: str, timeout: float = 5.0) -> bool:
    """Whether the Prefect API at ``url`` answers its health check."""
    import urllib.request  # lazily: it is the slowest import of this module

    try:
        with urllib.request.urlopen(f"{url}/health", timeout=timeout) as response:
            return response.status == 200
    except OSError:
        return False


def _watchdog_alive(pid: int) -> bool:
    """Whether ``pid`` is a live, non-zombie ``lvla.parallel --serve`` process (reaping our own child)."""
    if _CHILD is not None and _CHILD.pid == pid:
        return _CHILD.poll() is None
    if not Path("/proc").is_dir():  # no procfs (macOS): settle for "the pid exists"
        try:
            os.kill(pid, 0)
        except OSError:
            return False
        return True
    try:  # Linux procfs; the command line guards against a recycled pid
        cmdline, stat = Path(f"/proc/{pid}/cmdline").read_bytes(), Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return b"lvla.parallel\0--serve" in cmdline and stat.rsplit(")", 1)[-1].split()[0] != "Z"


def _ensure_server(home: Path) -> str:
    """Return the API URL of a healthy standing server for ``home``, starting one if needed."""
    global _CHILD
    state = _read_state(home)
    if state and _watchdog_alive(state["pid"]) and _healthy(state["url"]):
        return state["url"]
    stop_server()  # a stale record (dead, not a watchdog, or not answering): clear it out first
    idle = os.environ.get("LVLA_PREFECT_SERVER_IDLE_S", "600")
    env = {key: value for key, value in os.environ.items() if key != "PREFECT_API_URL"}
    for _attempt in range(2):  # the free port may be taken between probing it and the server binding it
        with socket.socket() as probe:
            probe.bind(("127.0.0.1", 0))
            port = str(probe.getsockname()[1])
        with open(home / _LOG, "ab") as log:
            _CHILD = subprocess.Popen(
                [sys.executable, "-m", "lvla.parallel", "--serve", str(home), port, idle],
                stdin=subprocess.DEVNULL,
                stdout=log,
                stderr=log,
                env=env,
                start_new_session=True,
            )
        import prefect.flows  # noqa: F401  (overlap the slow import with the server start-up)

        deadline = time.monotonic() + 120
        while _CHILD.poll() is None and time.monotonic() < deadline:
            if _read_state(home).get("pid") == _CHILD.pid:
                return _read_state(home)["url"]
            time.sleep(0.05)
        stop_server()
    raise RuntimeError(f"the Prefect server did not start; see {home / _LOG}")


def stop_server(timeout: float = 10.0) -> bool:
    """Stop the standing Prefect server of ``$PREFECT_HOME`` (TERM, then KILL); True if one was running."""
    global _CHILD
    home = Path(os.environ["PREFECT_HOME"])
    pids = (_read_state(home).get("pid"), _CHILD.pid if _CHILD else None)
    (home / _STATE).unlink(missing_ok=True)
    live = {pid for pid in pids if pid and _watchdog_alive(pid)}
    for sig in (signal.SIGTERM, signal.SIGKILL):
        for pid in live:
            with contextlib.suppress(ProcessLookupError, PermissionError):
                os.killpg(pid, sig)  # the watchdog leads its own session, so this reaches the server too
        deadline = time.monotonic() + timeout
        while any(_watchdog_alive(pid) for pid in live) and time.monotonic() < deadline:
            time.sleep(0.05)
    if _CHILD is not None and _CHILD.poll() is not None:
        _CHILD = None
    return bool(live)


def _serve(home: Path, port: int, idle_s: float) -> None:
    """Watchdog: run ``prefect server start`` on 127.0.0.1:``port``; stop it when idle, stale or told to."""
    url = f"http://127.0.0.1:{port}/api"
    users = open(home / _USERS, "a")  # noqa: SIM115  (held to the very end: holding LOCK_EX means "no users")
    server = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "prefect",
            "server",
            "start",
            "--host",
            "127.0.0.1",
            "--port",
            str(port),
            "--no-services",
            "--no-ui",
            "--analytics-off",
            "--log-level",
            "WARNING",
        ],
        stdin=subprocess.DEVNULL,
    )
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))
    try:
        while server.poll() is None and not _healthy(url, timeout=1.0):
            time.sleep(0.1)
        if server.poll() is None:  # publish atomically: readers never see a half-written record
            (home / "lvla-server.tmp").write_text(json.dumps({"url": url, "pid": os.getpid(), "port": port}))
            (home / "lvla-server.tmp").replace(home / _STATE)
        last_used = time.monotonic()
        while server.poll() is None and _read_state(home).get("pid") == os.getpid():
            try:
                fcntl.flock(users, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                last_used = time.monotonic()
            else:
                if time.monotonic() - last_used > idle_s:
                    break  # keep the exclusive lock: a new user waits until the record is gone
                fcntl.flock(users, fcntl.LOCK_UN)
            time.sleep(2.0)
    finally:
        if _read_state(home).get("pid") == os.getpid():
            (home / _STATE).unlink(missing_ok=True)
        server.terminate()
        try:
            server.wait(timeout=10)
        except subprocess.TimeoutExpired:
            server.kill()
            server.wait()
        users.close()


if __name__ == "__main__" and sys.argv[1:2] == ["--serve"]:
    _serve(Path(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4]))
