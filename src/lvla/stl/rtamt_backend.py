"""rtamt 0.4.10 as a robustness backend and as the reference the vectorized monitor is tested against.

rtamt is installed with ``--no-deps`` (its antlr4 4.7 pin clashes with dvc/hydra's 4.9); it
runs with antlr4 4.9.3 but prints a version warning on every ``parse()``, which is silenced.
"""

from __future__ import annotations

import contextlib
import io
from collections.abc import Sequence
from typing import Any

import numpy as np

from lvla.stl.parser import to_text
from lvla.stl.robustness import as_formulas, check_trajectories
from lvla.stl.syntax import Formula


def rtamt_spec(formula: Formula, signals: Sequence[str]) -> Any:  # rtamt has no type stubs
    """A parsed rtamt discrete-time specification of ``formula`` over ``signals``."""
    import rtamt

    spec = rtamt.StlDiscreteTimeSpecification()
    for name in signals:
        spec.declare_var(name, "float")
    spec.spec = to_text(formula)
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        spec.parse()
    return spec


def robustness_rtamt(
    formulas: Sequence[str | Formula] | str | Formula,
    traj: np.ndarray,
    signals: Sequence[str] = ("x", "y", "z"),
) -> np.ndarray:
    """ρ^φ(s, 0) computed by rtamt's offline monitor; same contract as :func:`lvla.stl.robustness`."""
    trees = as_formulas(formulas, signals)
    traj = check_trajectories(traj, signals)
    n, length, _ = traj.shape
    time = list(range(length))
    out = np.empty((n, len(trees)))
    for j, f in enumerate(trees):
        spec = rtamt_spec(f, signals)
        for i in range(n):
            dataset = {"time": time}
            dataset.update({name: traj[i, :, m].tolist() for m, name in enumerate(signals)})
            out[i, j] = spec.evaluate(dataset)[0][1]
    return out
