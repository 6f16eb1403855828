"""Suite-wide settings that must precede any import of the libraries they configure."""

from __future__ import annotations

import os

# MuJoCo picks its GL backend when first imported: headless EGL unless the caller chose otherwise.
os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("LVLA_PROGRESS", "0")
