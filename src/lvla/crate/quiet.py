"""Silence text that native code prints to the process's stdout (OSQP's polish prints
"Polishing not needed - no active set detected" even with verbose off).

File descriptor 1 is pointed at /dev/null while any caller is inside :func:`native_stdout_silenced`;
a process-wide count makes nested and concurrent (threaded) use safe: the first caller in redirects,
the last one out flushes C's stdio buffer and restores the descriptor.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import sys
import threading
from collections.abc import Iterator

_lock = threading.Lock()
_depth = 0
_saved_fd: int | None = None
_libc = ctypes.CDLL(None)


@contextlib.contextmanager
def native_stdout_silenced() -> Iterator[None]:
    """Discard what native code writes to stdout inside the block (Python's sys.stdout is flushed first)."""
    global _depth, _saved_fd
    with _lock:
        if _depth == 0:
            sys.stdout.flush()
            _saved_fd = os.dup(1)
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, 1)
            os.close(devnull)
        _depth += 1
    try:
        yield
    finally:
        with _lock:
            _depth -= 1
            if _depth == 0 and _saved_fd is not None:
                _libc.fflush(None)
                os.dup2(_saved_fd, 1)
                os.close(_saved_fd)
                _saved_fd = None
