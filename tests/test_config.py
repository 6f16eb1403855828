"""The params schema: every bad key named, profiles as overlays, no traceback on any input."""

from __future__ import annotations

import contextlib
import copy
from pathlib import Path

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import BaseModel

from lvla import config

ROOT = Path(__file__).resolve().parents[1]
BASE = yaml.safe_load((ROOT / "params.yaml").read_text())


def _leaves(data, prefix=()):
    for key, value in data.items():
        if isinstance(value, dict) and value:
            yield from _leaves(value, (*prefix, key))
        else:
            yield (*prefix, key)


def _set(data, path, value):
    out = copy.deepcopy(data)
    node = out
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return out


def test_params_yaml_is_valid_and_complete():
    params = config.load(ROOT / "params.yaml")
    # every key the schema knows is written out, so DVC tracks each value that changes a result
    assert set(_leaves(BASE)) == set(_leaves(params.model_dump(mode="json")))


@pytest.mark.parametrize("profile", sorted((ROOT / "profiles").glob("*.yaml")), ids=lambda p: p.name)
def test_profiles_are_valid_overlays(profile):
    config.load(ROOT / "params.yaml", profile)


@pytest.mark.parametrize("path", list(_leaves(BASE)), ids=".".join)
def test_wrong_type_names_the_dotted_key(path):
    with pytest.raises(config.ParamsError) as err:
        config.validate(_set(BASE, path, {"not": "a valid value"}))
    assert f"  {'.'.join(path)}" in str(err.value)


@pytest.mark.parametrize(
    ("path", "value", "message"),
    [
        (("seed",), -1, "seed: Input should be greater than or equal to 0"),
        (("orchestration", "workers"), 0, "orchestration.workers: Input should be greater than or equal to 1"),
        (("orchestration", "runner"), "mpi", "orchestration.runner: Input should be 'threads', 'processes' or 'dask'"),
        (("orchestration", "dask_address"), "tcp://h:8786", "orchestration.dask_address: set, but runner is not"),
        (("formulas", "held_out_structures"), 31, "formulas.held_out_structures: Input should be less than or equal"),
        (("formulas", "per_structure", "unseen_parameter"), 0, "formulas.per_structure.unseen_parameter"),
        (("formulas", "thresholds", "x"), [2.0, 1.0], "formulas.thresholds.x: the range must have lo < hi"),
        (("formulas", "min_window"), 80, "formulas.min_window: 80 is too long for max_horizon"),
        (("stl", "signals"), ["x", "x", "y"], "stl.signals: signal names must be distinct"),
        (("stl", "signals"), ["x", "until"], "reserved word"),
        (("monitor", "backend"), "fast", "monitor.backend: Input should be 'vectorized' or 'rtamt'"),
        (("monitor", "episode_steps"), 150, "monitor.episode_steps: 150 is too short"),
        (("crate", "duration_range"), [7.0, 40.0], "crate.duration_range: must lie in (0, t_max = 30.0]"),
        (("crate", "duration_range"), [9.0, 8.0], "crate.duration_range: must have lo < hi"),
        (("crate", "clearance"), 0.4, "crate.margin: must exceed clearance"),
        (("crate", "connect_radius"), 0.1, "crate.connect_radius: must be >= grid_step"),
        (("crate", "route_penalty"), 1.0, "crate.route_penalty: Input should be greater than 1"),
        (("scenes", "clearance"), 0.3, "scenes.clearance: 0.3 must be >= crate.margin"),
        (("scenes", "n_targets"), [3, 8], "scenes.n_targets: the low end must be >= 4"),
        (("scenes", "n_crates"), [4, 2], "scenes.n_crates: must have lo <= hi"),
        (("scenes", "grid_step"), 0.0, "scenes.grid_step: Input should be greater than 0"),
        (("scenes", "max_resamples"), 0, "scenes.max_resamples: Input should be greater than or equal to 1"),
        (("formulas", "thresholds", "z"), [0.2, 5.0], "formulas.thresholds.z: [0.2, 5.0] must lie inside the room"),
        (("train", "methods", "base", "optim"), {"learning_rate": 1e-3}, "optim: ['learning_rate'] are not keys"),
        (("train", "methods", "base", "optim"), {"lr": -1.0}, "methods.base.optim.lr: Input should be greater than 0"),
        (("train", "methods", "base", "optim"), {"batch_size": "64"}, "optim.batch_size: Input should be a valid int"),
        (("train", "methods", "base", "optim"), {"beta": 5.0}, "or train.objectives.flow_matching"),
        (("train", "methods", "stl_sft", "init"), None, "only the STL-blind base (data demonstrations"),
        (("train", "methods", "logic_vla", "optim"), {"beta": -1.0}, "logic_vla.optim.beta: Input should be greater"),
        (("train", "methods", "logic_vla", "optim"), {"windows": 4.0}, "optim.windows: Input should be a valid"),
        (
            ("train", "objectives", "flow_matching", "swap_weight"),
            1.0,
            "base_scratch: swap_weight needs D⁺ (data: d_plus)",
        ),
        (
            ("train", "methods", "stl_sft", "optim"),
            {"swap_weight": 1.0, "noise_draws": 2},
            "stl_sft: swap_weight scores one flow draw per context; set noise_draws to 1",
        ),
    ],
)
def test_out_of_range_and_inconsistent_values(path, value, message):
    data = _set(BASE, path, value)
    if path == ("formulas", "min_window"):
        data = _set(data, ("formulas", "max_horizon"), 100)
    with pytest.raises(config.ParamsError) as err:
        config.validate(data)
    assert message in str(err.value)


def test_a_formula_swap_term_needs_the_formula_in_the_policy():
    data = _set(BASE, ("train", "methods", "stl_sft", "spec_input"), "none")
    data = _set(data, ("train", "methods", "stl_sft", "optim"), {"swap_weight": 1.0})
    with pytest.raises(config.ParamsError, match="stl_sft: swap_weight needs an STL-conditioned policy"):
        config.validate(data)


def test_thresholds_must_cover_the_vocabulary():
    data = _set(BASE, ("stl", "signals"), ["x", "y", "z", "yaw"])
    with pytest.raises(config.ParamsError, match=r"formulas.thresholds: .*missing \['yaw'\]"):
        config.validate(data)


@pytest.mark.parametrize(
    ("path", "suggestion"),
    [(("formulas", "per_structre"), "formulas.per_structure"), (("sed",), "seed"), (("monitor", "backnd"), "backend")],
)
def test_unknown_keys_are_named_with_a_suggestion(path, suggestion):
    with pytest.raises(config.ParamsError) as err:
        config.validate(_set(BASE, path, 1))
    text = str(err.value)
    assert f"{'.'.join(path)}: unknown key" in text and suggestion in text and "allowed here:" in text


def test_all_problems_in_one_message():
    data = _set(_set(BASE, ("seed",), "zero"), ("formulas", "min_window"), 0)
    text = str(pytest.raises(config.ParamsError, config.validate, data).value)
    assert "2 invalid value(s)" in text and "seed:" in text and "formulas.min_window:" in text


def test_overlay_merges_deeply(tmp_path):
    overlay = tmp_path / "p.yaml"
    overlay.write_text("formulas:\n  per_structure:\n    train: 7\n")
    params = config.load(ROOT / "params.yaml", overlay)
    assert params.formulas.per_structure.train == 7
    assert params.formulas.per_structure.unseen_structure == BASE["formulas"]["per_structure"]["unseen_structure"]


def test_unreadable_files(tmp_path):
    with pytest.raises(config.ParamsError, match="no such params file"):
        config.load(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("formulas: [unclosed\n")
    with pytest.raises(config.ParamsError, match="not valid YAML"):
        config.load(bad)
    unsafe = tmp_path / "unsafe.yaml"
    unsafe.write_text("seed: !!python/object/apply:os.system ['true']\n")
    with pytest.raises(config.ParamsError, match="not valid YAML"):
        config.load(unsafe)


yaml_values = st.recursive(
    st.none() | st.booleans() | st.integers(-5, 500) | st.floats(allow_nan=False) | st.text(max_size=8),
    lambda c: st.lists(c, max_size=3) | st.dictionaries(st.text(max_size=6), c, max_size=3),
    max_leaves=6,
)


@settings(max_examples=300)
@given(st.lists(st.tuples(st.sampled_from(list(_leaves(BASE)) + [("extra",), ("formulas", "x")]), yaml_values)))
def test_no_params_file_gives_a_traceback(edits):
    data = BASE
    for path, value in edits:
        data = _set(data, path, value)
    with contextlib.suppress(config.ParamsError):
        config.validate(data)


@settings(max_examples=100)
@given(yaml_values)
def test_any_top_level_document(document):
    with contextlib.suppress(config.ParamsError):
        config.validate(document)


def _sections(model: type[BaseModel], prefix: str = "") -> list[tuple[str, object]]:
    out = []
    for name, field in model.model_fields.items():
        out.append((f"{prefix}{name}", field))
        annotation = field.annotation
        if isinstance(annotation, type) and issubclass(annotation, BaseModel):
            out += _sections(annotation, f"{prefix}{name}.")
    return out


def test_no_field_has_a_default():
    """params.yaml is the one home of values: the schema types and checks them, it supplies none."""
    defaulted = [name for name, field in _sections(config.Params) if not field.is_required()]
    assert not defaulted, f"fields with a default in the schema: {defaulted}"


def test_loaded_params_are_the_file_values_unchanged():
    """What a stage reads is exactly params.yaml (which DVC tracks), so the schema module changes no result."""
    for profile in (None, *sorted((ROOT / "profiles").glob("*.yaml"))):
        data = BASE if profile is None else config.merge(BASE, yaml.safe_load(profile.read_text()))
        assert config.load(ROOT / "params.yaml", profile).model_dump(mode="json") == data


def test_an_exponent_without_a_dot_is_a_number_as_dvc_reads_it(tmp_path):
    # `dvc exp run -S +train.methods.logic_vla.optim.lr=3e-5` writes `lr: 3e-05`, which YAML 1.1 reads as text
    path = tmp_path / "p.yaml"
    path.write_text("a: 3e-05\nb: 1.5E+2\nc: -2e3\nd: 1e\ne: '3e-05'\nf: 10\n")
    assert config.read_yaml(path) == {"a": 3e-05, "b": 150.0, "c": -2000.0, "d": "1e", "e": "3e-05", "f": 10}


def test_a_seed_replica_differs_from_its_method_in_its_key_and_init_only():
    # the three-seed table compares replicas with the default's methods, so a replica must train exactly as they do
    default = yaml.safe_load((ROOT / "params.yaml").read_text())["train"]["methods"]
    replicas = yaml.safe_load((ROOT / "profiles" / "seeds.yaml").read_text())["train"]["methods"]
    chain = {"init", "init_artifact"}  # a Logic-VLA replica starts from its own STL-SFT replica
    for name, replica in replicas.items():
        method = default[name.rsplit("_seed", 1)[0]]
        assert {k: v for k, v in replica.items() if k not in chain} == {
            k: v for k, v in method.items() if k not in chain
        }, name
