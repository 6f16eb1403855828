"""One family for every error a user can cause, so a stage reports it in one line and exits non-zero.

Every such error derives from :class:`LvlaError`, and its message says what is wrong and how to fix
it (which params key, which stage to rerun). The stage runner (``pipeline/_common.py``) and the
``lvla`` command print the message alone, without a traceback; anything else is a bug and keeps
its traceback. Module-specific errors subclass these where they are raised (``STLSyntaxError`` in
:mod:`lvla.stl.parser`, ``CheckpointMismatch`` in :mod:`lvla.models.checkpoint`, ...).
"""

from __future__ import annotations


class LvlaError(Exception):
    """An expected failure: the message names what is wrong and how to fix it."""


class ParamsError(LvlaError, ValueError):
    """A params value (or file) that cannot work; the message names the dotted key and what is allowed."""


class ArtifactError(LvlaError, RuntimeError):
    """A missing, truncated, stale or foreign artifact; the message names the file and the stage to rerun."""


class CheckpointMismatch(ArtifactError, ValueError):
    """A checkpoint made for another model configuration; the message names every differing key."""
