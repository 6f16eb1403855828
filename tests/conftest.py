"""Suite-wide settings that must precede any import of the libraries they configure."""

from __future__ import annotations

import os

# MuJoCo picks its GL backend when first imported: headless EGL unless the caller chose otherwise.
os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("LVLA_PROGRESS", "0")


import pytest  # noqa: E402  (after the environment above)


@pytest.fixture(scope="module")
def one_torch_thread():
    """One intra-op thread for a module (``pytestmark = pytest.mark.usefixtures("one_torch_thread")``):
    its tensors are tiny, and on a busy 2-core machine OpenMP's spinning workers slow every op by an
    order of magnitude."""
    import torch

    before = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(before)
