"""A standing Prefect API server on 127.0.0.1, started on demand and shared by stages and workers.

Without a server Prefect 3 starts an ephemeral one per process and again per process-pool worker
(~5 s each; measurements in :mod:`lvla.parallel`). The first ``fan_out`` (under a file lock) spawns a
watchdog, ``python -m lvla.prefect_server --serve``, which runs ``prefect server start --host 127.0.0.1
--no-services --no-ui`` on a free port and then publishes ``{"url", "pid"}`` in
``$PREFECT_HOME/lvla-server.json`` for later calls, stages and workers. A record whose pid is dead, no
watchdog, or whose ``/api/health`` fails is stale and replaced (the very first start also creates the
database: ~12.6 s once). Each ``fan_out`` holds a shared lock on ``lvla-server.users``; the watchdog
stops the server after ``LVLA_PREFECT_SERVER_IDLE_S`` (default 600) s without users, or when the record
stops naming it; ``stop_server()`` stops it now. A ``PREFECT_API_URL`` of the user's own is used as is;
``LVLA_PREFECT_SERVER=0`` gives plain ephemeral mode.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import logging
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

_STATE, _START_LOCK, _USERS, _LOG = "lvla-server.json", "lvla-server.lock", "lvla-server.users", "lvla-server.log"
_CHILD: subprocess.Popen[bytes] | None = None  # the watchdog this process started, kept to reap it
_OWN_URL: str | None = None  # the URL of our standing server, once this process has used it
_SESSIONS, _SESSION_LOCK = 0, threading.Lock()


@contextlib.contextmanager
def _flock(path: Path, mode: int) -> Iterator[Any]:
    """Hold a blocking flock (``fcntl.LOCK_SH`` or ``LOCK_EX``) on ``path``; closing the file releases it."""
    with open(path, "a") as handle:
        fcntl.flock(handle, mode)
        yield handle


@contextlib.contextmanager
def api_session() -> Iterator[None]:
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
    """Whether ``pid`` is a live, non-zombie ``lvla.prefect_server --serve`` process (reaping our own child)."""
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
    return b"lvla.prefect_server\0--serve" in cmdline and stat.rsplit(")", 1)[-1].split()[0] != "Z"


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
                [sys.executable, "-m", "lvla.prefect_server", "--serve", str(home), port, idle],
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
