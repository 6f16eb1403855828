"""Tests for lvla.parallel: item order on every runner, the error path, validation and the standing server."""

from __future__ import annotations

import json
import math
import os
import signal
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

ITEMS = [5, 0, 12, 3, 20, 1, 7, 9]
EXPECTED = [math.factorial(i) for i in ITEMS]


@pytest.fixture(scope="module", autouse=True)
def prefect_home(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """Keep Prefect's home, database and server state in a temporary directory; stop the server after."""
    home = tmp_path_factory.mktemp("prefect-home")
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("PREFECT_HOME", str(home))  # before the import: the module only sets defaults
        patch.setenv("LVLA_PROGRESS", "0")
        patch.delenv("PREFECT_API_URL", raising=False)
        patch.delenv("LVLA_PREFECT_SERVER", raising=False)
        from lvla import parallel

        try:
            yield home
        finally:
            parallel.stop_server()


def _wait_until_dead(pid: int) -> None:
    """Wait until ``pid`` has exited (gone, or a zombie nobody reaped yet)."""
    stat = Path(f"/proc/{pid}/stat")
    deadline = time.monotonic() + 10
    while stat.exists() and stat.read_text().rsplit(")", 1)[-1].split()[0] != "Z" and time.monotonic() < deadline:
        time.sleep(0.05)


def _slow_negate(x: int) -> int:
    """Later items finish first, so completion order differs from item order."""
    time.sleep(0.05 * (5 - x))
    return -x


@pytest.mark.parametrize("runner,workers", [("threads", 1), ("threads", 2), ("processes", 1), ("processes", 2)])
def test_results_in_item_order(runner: str, workers: int) -> None:
    from lvla.parallel import fan_out

    assert fan_out(math.factorial, ITEMS, runner=runner, workers=workers) == EXPECTED


def test_item_order_not_completion_order() -> None:
    from lvla.parallel import fan_out

    assert fan_out(_slow_negate, range(5), runner="threads", workers=5) == [0, -1, -2, -3, -4]


@pytest.mark.parametrize("runner", ["threads", "processes"])
def test_failing_item_raises_fan_out_error(runner: str) -> None:
    from lvla.parallel import FanOutError, fan_out

    with pytest.raises(FanOutError, match=r"item 2 \(-1\) failed: ValueError: factorial\(\) not defined") as info:
        fan_out(math.factorial, [3, 2, -1, 4], runner=runner, workers=2)
    assert info.value.index == 2
    assert isinstance(info.value.__cause__, ValueError)


@pytest.mark.parametrize(
    "kwargs,message",
    [
        ({"runner": "bogus"}, "allowed: threads, processes, dask"),
        ({"workers": 0}, "workers must be an integer >= 1"),
        ({"workers": 1.5}, "workers must be an integer >= 1"),
        ({"runner": "threads", "dask_address": "tcp://127.0.0.1:1"}, "only used with runner='dask'"),
    ],
)
def test_invalid_arguments(kwargs: dict[str, object], message: str) -> None:
    from lvla.parallel import fan_out

    with pytest.raises(ValueError, match=message):
        fan_out(math.factorial, ITEMS, **kwargs)


def test_empty_items_return_empty_list() -> None:
    from lvla.parallel import fan_out

    assert fan_out(math.factorial, [], runner="processes") == []


def test_dask_existing_cluster() -> None:
    from distributed import LocalCluster

    from lvla.parallel import fan_out

    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, host="127.0.0.1"
    ) as cluster:
        assert fan_out(math.factorial, ITEMS, runner="dask", dask_address=cluster.scheduler_address) == EXPECTED


def test_server_listens_on_loopback_only(prefect_home: Path) -> None:
    import psutil

    from lvla.parallel import fan_out, stop_server

    fan_out(abs, [-1], runner="threads")
    record = json.loads((prefect_home / "lvla-server.json").read_text())
    try:
        tree = [psutil.Process(record["pid"]), *psutil.Process(record["pid"]).children(recursive=True)]
        listening = [c.laddr.ip for p in tree for c in p.net_connections("inet") if c.status == psutil.CONN_LISTEN]
        assert listening and set(listening) == {"127.0.0.1"}
    finally:
        stop_server()


def test_makefile_serves_mlflow_on_loopback_only() -> None:
    makefile = (Path(__file__).parents[1] / "Makefile").read_text()
    (line,) = [x for x in makefile.splitlines() if "mlflow ui" in x]
    assert "--host 127.0.0.1" in line


def test_server_is_reused_and_a_stale_record_replaced(prefect_home: Path) -> None:
    from lvla.parallel import fan_out, stop_server

    state_file = prefect_home / "lvla-server.json"
    fan_out(abs, [-1], runner="threads")
    first = json.loads(state_file.read_text())
    assert first["url"].startswith("http://127.0.0.1:")
    fan_out(abs, [-2], runner="threads")
    assert json.loads(state_file.read_text()) == first  # reused, not restarted

    os.killpg(first["pid"], signal.SIGKILL)  # the server dies behind our back: its record is now stale
    _wait_until_dead(first["pid"])
    started = time.monotonic()
    assert stop_server() is False  # nothing live to stop, and no hang
    assert time.monotonic() - started < 2
    assert not Path(f"/proc/{first['pid']}").exists()  # reaped, no zombie

    state_file.write_text(json.dumps(first))  # a stale record left behind by a crashed run
    assert fan_out(abs, [-3, 4], runner="threads") == [3, 4]
    second = json.loads(state_file.read_text())
    assert second["pid"] != first["pid"]
    assert stop_server() is True
    assert not state_file.exists()
    assert not Path(f"/proc/{second['pid']}").exists()


def test_idle_server_stops_itself(prefect_home: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from lvla.parallel import fan_out, stop_server

    monkeypatch.setenv("LVLA_PREFECT_SERVER_IDLE_S", "1")
    state_file = prefect_home / "lvla-server.json"
    assert fan_out(abs, [-5], runner="threads") == [5]
    pid = json.loads(state_file.read_text())["pid"]
    deadline = time.monotonic() + 20
    while state_file.exists() and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not state_file.exists()
    _wait_until_dead(pid)
    assert stop_server() is False
    assert not Path(f"/proc/{pid}").exists()
