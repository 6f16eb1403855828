"""Suite-wide settings that must precede any import of the libraries they configure."""

from __future__ import annotations

import os

# MuJoCo picks its GL backend when first imported: headless EGL unless the caller chose otherwise.
os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("LVLA_PROGRESS", "0")
# One intra-op thread, for the tests and for the stages the e2e tests run: the suite's tensors are tiny, and on
# a busy 2-core machine OpenMP's spinning workers slow every op by an order of magnitude.
os.environ.setdefault("OMP_NUM_THREADS", "1")

# No per-example deadline: property tests check values, not speed, and a loaded machine (CI beside other
# jobs) otherwise fails them with DeadlineExceeded (timing belongs in `lvla bench`).
from hypothesis import settings  # noqa: E402

settings.register_profile("lvla", deadline=None)
settings.load_profile("lvla")
