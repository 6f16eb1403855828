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
``PREFECT_SERVER_EPHEMERAL_ENABLED=false`` only raises "No Prefect API URL provided". Chosen: (b), a
standing server (:mod:`lvla.prefect_server`).
"""

from __future__ import annotations

import functools
import os
import pickle
import sys
import traceback
import uuid
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

from lvla.errors import LvlaError
from lvla.prefect_server import api_session, stop_server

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
__all__ = ["RUNNERS", "FanOutError", "fan_out", "stop_server"]
_JOBS: dict[str, tuple[Callable[[Any], Any], list[Any], str]] = {}


class FanOutError(LvlaError, RuntimeError):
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
        with api_session():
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
