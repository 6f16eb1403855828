"""Wiring shared by the stage entry points: params, tracker, one clear error per failure."""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from lvla import config
from lvla.errors import LvlaError
from lvla.tracking import stage_tracker

PARAMS_FILE = Path("params.yaml")


def run_stage(stage: str, sections: tuple[str, ...], body: Callable[[config.Params, Any], str]) -> None:
    """Load params, open the stage's MLflow run, call ``body(params, tracker)``, print its summary.

    ``sections`` are the params sections the stage reads (its DVC ``params:``); they are
    what the run records and hashes. ``body`` returns the one-line summary of the stage.
    """
    started = time.perf_counter()
    try:
        params = config.load(PARAMS_FILE)
        everything = params.model_dump(mode="json")
        logged = {name: everything[name] for name in sections}
        tracking = params.tracking
        opened = stage_tracker(
            stage, logged, uri=tracking.uri, experiment=tracking.experiment, enabled=tracking.enabled
        )
        with opened as tracker:
            summary = body(params, tracker)
            tracker.log_metrics({"wall_time_s": time.perf_counter() - started})
    except LvlaError as err:  # its message says what is wrong and how to fix it: no traceback
        print(f"stage {stage} failed: {err}", file=sys.stderr)
        raise SystemExit(1) from None
    print(f"{stage}: {summary} ({time.perf_counter() - started:.1f} s)")


def fan_out_options(params: config.Params) -> dict[str, Any]:
    """The orchestration section as keyword arguments of :func:`lvla.parallel.fan_out`."""
    o = params.orchestration
    return {"runner": o.runner, "workers": o.workers, "dask_address": o.dask_address}
