"""One typed schema for params.yaml (and the profile overlays in profiles/).

Every number that changes a result lives in params.yaml and is validated here once. A bad
file raises :class:`ParamsError` whose message names every offending dotted key and what
is allowed there. Sections are named like the stages that read them (``formulas``,
``monitor``, ...); ``seed`` and ``stl`` are shared by several stages, and
``orchestration`` / ``tracking`` change no result, so no stage lists them as a DVC param.
"""

from __future__ import annotations

import difflib
import re
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from lvla.stl.templates import N_SELF_MIRROR_STRUCTURES

_RELATIVE_KEY = re.compile(r"([A-Za-z_][A-Za-z0-9_.]*): ")


class ParamsError(ValueError):
    """A params file (or overlay) that does not satisfy the schema."""


class Section(BaseModel):
    """Base of every section: unknown keys are errors, values are immutable once loaded."""

    model_config = ConfigDict(extra="forbid", frozen=True)


class OrchestrationConfig(Section):
    """How fan-out inside a stage runs. Changes no result, so it is in no stage's DVC params."""

    runner: Literal["threads", "processes", "dask"] = "processes"  # Prefect task runner
    workers: int = Field(2, ge=1, le=256)  # parallel tasks (threads, processes) inside one stage
    dask_address: str | None = None  # scheduler address for runner=dask; None starts a local cluster

    @model_validator(mode="after")
    def _dask_address_only_for_dask(self) -> OrchestrationConfig:
        if self.dask_address is not None and self.runner != "dask":
            raise ValueError("dask_address: set, but runner is not 'dask'; set runner: dask or remove dask_address")
        return self


class TrackingConfig(Section):
    """Where MLflow records runs. Changes no result."""

    uri: str = "sqlite:///mlflow.db"  # relative sqlite paths are resolved against the project root
    experiment: str = Field("lvla", min_length=1)
    enabled: bool = True  # false: stages use the null tracker


class StlConfig(Section):
    """The signal vocabulary G = {g_1..g_M} of STL predicates, in trajectory column order."""

    signals: tuple[str, ...] = ("x", "y", "z")

    @field_validator("signals")
    @classmethod
    def _valid_signals(cls, signals: tuple[str, ...]) -> tuple[str, ...]:
        from lvla.stl.parser import check_signal_name

        if not signals:
            raise ValueError("at least one signal is needed")
        if len(set(signals)) != len(signals):
            raise ValueError(f"signal names must be distinct, got {list(signals)}")
        for name in signals:
            check_signal_name(name)
        return signals


class PerStructureCounts(Section):
    """Formulas sampled per structural template for each split of the bank."""

    train: int = Field(40, ge=1)  # bank Φ used for supervision (training structures)
    unseen_parameter: int = Field(2, ge=1)  # fresh parameters on training structures
    unseen_structure: int = Field(20, ge=1)  # formulas of the held-out structures


class FormulasConfig(Section):
    """The candidate formula bank Φ and the evaluation formula sets (stage ``formulas``)."""

    # Structures of the Unseen Structure split, drawn from the self-mirror ones (see lvla.stl.templates).
    held_out_structures: int = Field(3, ge=1, le=N_SELF_MIRROR_STRUCTURES)
    per_structure: PerStructureCounts = PerStructureCounts()
    max_horizon: int = Field(200, ge=1)  # largest formula length H^φ in steps (10 Hz)
    min_window: int = Field(5, ge=1)  # shortest temporal interval b - a + 1, in steps
    threshold_decimals: int = Field(2, ge=0, le=6)  # thresholds are rounded so the text is exact
    thresholds: dict[str, tuple[float, float]] = {  # per-signal range [lo, hi] of predicate thresholds c (m)
        "x": (0.5, 9.5),
        "y": (0.5, 7.5),
        "z": (0.2, 3.0),
    }
    max_attempts: int = Field(50, ge=1)  # redraws per formula before the sampler gives up on distinctness

    @field_validator("thresholds")
    @classmethod
    def _ranges_ordered(cls, ranges: dict[str, tuple[float, float]]) -> dict[str, tuple[float, float]]:
        for name, (lo, hi) in ranges.items():
            if not lo < hi:
                raise ValueError(f"{name}: the range must have lo < hi, got [{lo}, {hi}]")
        return ranges

    @model_validator(mode="after")
    def _window_fits_horizon(self) -> FormulasConfig:
        # The deepest template nests three temporal operators, each needing min_window steps.
        if 3 * self.min_window > self.max_horizon + 3:
            raise ValueError(
                f"min_window: {self.min_window} is too long for max_horizon={self.max_horizon}; "
                "three nested windows must fit (3 * (min_window - 1) <= max_horizon)"
            )
        return self


class MonitorConfig(Section):
    """Offline robust semantics ρ(s, φ) (stage ``monitor``)."""

    backend: Literal["vectorized", "rtamt"] = "vectorized"


class Params(Section):
    """The whole of params.yaml."""

    seed: int = Field(0, ge=0, lt=2**32)  # global seed; every stage derives its own from it
    orchestration: OrchestrationConfig = OrchestrationConfig()
    tracking: TrackingConfig = TrackingConfig()
    stl: StlConfig = StlConfig()
    formulas: FormulasConfig = FormulasConfig()
    monitor: MonitorConfig = MonitorConfig()

    @model_validator(mode="after")
    def _thresholds_cover_vocabulary(self) -> Params:
        given, vocab = set(self.formulas.thresholds), set(self.stl.signals)
        if given != vocab:
            raise ValueError(
                "formulas.thresholds: must give a range for exactly the signals of stl.signals "
                f"{list(self.stl.signals)}; missing {sorted(vocab - given)}, "
                f"not in the vocabulary {sorted(given - vocab)}"
            )
        return self


def validate(data: Any, source: str = "params") -> Params:
    """Validate a parsed params mapping, raising one :class:`ParamsError` naming every bad key."""
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ParamsError(f"{source}: expected a mapping of sections at the top level, got {type(data).__name__}")
    try:
        return Params.model_validate(data)
    except ValidationError as err:
        lines = [_describe(e, data) for e in err.errors()]
        raise ParamsError(f"{source}: {len(lines)} invalid value(s)\n" + "\n".join(lines)) from None


def _describe(error: dict[str, Any], data: dict[str, Any]) -> str:
    loc = [str(p) for p in error["loc"]]
    key = ".".join(loc) or "<top level>"
    if error["type"] == "extra_forbidden":
        allowed = _allowed_keys(error["loc"][:-1])
        hint = difflib.get_close_matches(loc[-1], allowed, n=1)
        suggestion = f" (did you mean {'.'.join([*loc[:-1], hint[0]])!r}?)" if hint else ""
        return f"  {key}: unknown key{suggestion}; allowed here: {', '.join(sorted(allowed))}"
    msg = error["msg"].removeprefix("Value error, ")
    if error["type"] == "value_error" and (m := _RELATIVE_KEY.match(msg)):
        # Validators start their message with the key they judge, relative to their section.
        return f"  {'.'.join([*loc, m.group(1)])}: {msg[m.end() :]}"
    got = f" (got {error['input']!r})" if error["type"] != "missing" and not isinstance(error["input"], dict) else ""
    return f"  {key}: {msg}{got}"


def _allowed_keys(loc: tuple[Any, ...]) -> list[str]:
    """Field names of the section at ``loc`` (a pydantic error location)."""
    model: type[BaseModel] = Params
    for part in loc:
        annotation = model.model_fields[str(part)].annotation
        if not (isinstance(annotation, type) and issubclass(annotation, BaseModel)):
            return []
        model = annotation
    return list(model.model_fields)


def read_yaml(path: Path) -> Any:
    """Read a YAML file with the safe loader, with a clear error for a missing or malformed file."""
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise ParamsError(f"{path}: no such params file") from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as err:
        raise ParamsError(f"{path}: not valid YAML: {err}") from None


def merge(base: dict[str, Any], overlay: dict[str, Any]) -> dict[str, Any]:
    """Deep-merge ``overlay`` onto ``base``: mappings merge key by key, anything else replaces."""
    out = dict(base)
    for key, value in overlay.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge(out[key], value)
        else:
            out[key] = value
    return out


def load(path: Path | str = "params.yaml", overlay: Path | str | None = None) -> Params:
    """Load and validate params.yaml, optionally with a profile overlay merged on top."""
    path = Path(path)
    data = read_yaml(path) or {}
    source = str(path)
    if overlay is not None:
        extra = read_yaml(Path(overlay)) or {}
        if not isinstance(extra, dict) or not isinstance(data, dict):
            raise ParamsError(f"{overlay}: a profile must be a mapping of sections")
        data, source = merge(data, extra), f"{path} + {overlay}"
    return validate(data, source)


def dump(params: Params) -> str:
    """The params as YAML text, every value explicit (what `lvla params apply` writes)."""
    return yaml.safe_dump(params.model_dump(mode="json"), sort_keys=False)
