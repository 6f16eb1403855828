"""`lvla diagnose`: its default paths are dvc.yaml's, and both commands run end to end on tiny artifacts."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pyarrow as pa
import torch
import yaml

from lvla import config
from lvla.artifacts import write_parquet
from lvla.cli import main
from lvla.commands.common import ARTIFACT_DEFAULTS, COVERAGE_ROBUSTNESS, DIAGNOSE_DEFAULTS, SUPERVISION_PAIRS
from lvla.crate.model import Trajectory
from lvla.crate.tables import TRAJECTORIES_SCHEMA, trajectories_table
from lvla.curate.tables import DEMOS_SCHEMA, ENTRIES_SCHEMA, PAIRS_SCHEMA
from lvla.diagnose.inputs import formulas_by_trajectory
from lvla.evaluate.entries import read_entries
from lvla.evaluate.rollout import EvalConfig, rollout_warehouse
from lvla.evaluate.tables import ROLLOUTS_SCHEMA, rollouts_path, rollouts_table
from lvla.models.checkpoint import save_policy, save_weights, snapshot_path
from lvla.models.policy import Policy
from lvla.models.processor import Processor
from lvla.scenes.mjcf import mjcf_path
from lvla.scenes.model import Task
from lvla.scenes.tables import ENVS_SCHEMA, TASKS_SCHEMA, envs_table, read_scenes, tasks_table
from lvla.sim.episode import held
from lvla.sim.frames import trajectory_states
from lvla.sim.model import complete_mjcf
from lvla.sim.render import CAMERAS
from lvla.sim.tables import frames_schema, frames_table, shard_path
from lvla.stl.tables import BANK_SCHEMA
from tests.defaults import ROOT, params_with
from tests.diagnose.helpers import CFG, straight
from tests.sim.scenes import one_box
from tests.train.toy import NORM

OVERLAY = {
    "render": {"resolution": 16},
    "eval": {"actions_per_query": 5},
    "monitor": {"episode_steps": 31},
    "formulas": {"max_horizon": 20},
    "crate": {"t_max": 3.0, "duration_range": [1.0, 3.0]},
    "tracking": {"enabled": False},
}


def test_diagnose_defaults_are_where_dvc_yaml_puts_them():
    paths = yaml.safe_load((ROOT / "dvc.yaml").read_text())["vars"][0]["art"]
    assert all(paths[name] == default for name, default in DIAGNOSE_DEFAULTS.items())
    assert paths["pairs"] == SUPERVISION_PAIRS
    assert paths["robustness"] == COVERAGE_ROBUSTNESS
    assert not set(DIAGNOSE_DEFAULTS) & set(ARTIFACT_DEFAULTS)


def _trajectory(position: np.ndarray) -> Trajectory:
    n = len(position)
    zeros = np.zeros((n, 3))
    return Trajectory(
        0,
        0,
        0,
        0,
        0,
        0,
        np.array([(n - 1) / 10]),
        np.zeros((1, 6, 3)),
        np.array([(n - 1) / 10]),
        np.arange(n) / 10,
        position,
        zeros,
        zeros,
    )


def _artifacts(tmp: Path) -> dict[str, Path]:
    """envs, tasks, MJCF, two demonstrations with frames (flight and hover), a bank, one entry, a checkpoint, two
    snapshots, and the eval's rollouts of that checkpoint."""
    art = {name: tmp / path for name, path in {**ARTIFACT_DEFAULTS, **DIAGNOSE_DEFAULTS}.items()}
    w = one_box()
    write_parquet(envs_table([w]), art["envs"], ENVS_SCHEMA)
    write_parquet(
        tasks_table([Task(0, 0, "reach", (1,), "fly to the front of the red crate")]), art["tasks"], TASKS_SCHEMA
    )
    mjcf_path(art["mjcf"], 0).parent.mkdir(parents=True)
    mjcf_path(art["mjcf"], 0).write_text(complete_mjcf(w))
    demos = [straight((1.0, 4.0, 1.4), (2.4, 4.0, 1.25), 20), straight((1.0, 3.9, 1.4), (2.4, 3.9, 1.3), 25)]
    write_parquet(trajectories_table([_trajectory(p) for p in demos]), art["trajectories"], TRAJECTORIES_SCHEMA)
    rows: dict[str, list] = {k: [] for k in ("ids", "steps", "cameras", "images", "states")}
    rng = np.random.default_rng(0)
    for t, p in enumerate(demos):
        states = trajectory_states(held(p, 31), np.array([5.0, 4.0, 0.0]), 0.3, 10.0)
        for step in (0, 10, len(p) - 1 + 4):
            for camera in CAMERAS:
                rows["ids"].append(t), rows["steps"].append(step), rows["cameras"].append(camera)
                (
                    rows["images"].append(rng.integers(0, 255, 16 * 16 * 3, dtype=np.uint8)),
                    rows["states"].append(states[step]),
                )
    frames = frames_table(rows["ids"], rows["steps"], rows["cameras"], rows["images"], rows["states"], 16)
    write_parquet(frames, shard_path(art["frames"], 0), frames_schema(16))
    bank = {
        "formula_id": [0, 1],
        "text": ["always[0:20](z >= 0.5)", "eventually[0:20](x >= 2.0)"],
        "structure_id": [0, 1],
        "template": ["G", "F"],
        "split": ["train"] * 2,
        "horizon": [20, 20],
        "n_nodes": [3, 3],
    }
    write_parquet(pa.table(bank), art["bank"], BANK_SCHEMA)
    entry = {
        "entry_id": [3],
        "split": ["seen"],
        "env_id": [0],
        "task_id": [0],
        "formula_id": [0],
        "seed": [5],
        "initial_states": [[[1.0, 4.0, 1.4], [1.0, 4.1, 1.4]]],
    }
    write_parquet(pa.table(entry), art["entries"], ENTRIES_SCHEMA)
    demo_rows = {"traj_id": [0, 0, 1], "formula_id": [1, 0, 1], "group_id": [0, 0, 0], "window_starts": [[0]] * 3}
    write_parquet(pa.table(demo_rows), art["demos"], DEMOS_SCHEMA)
    torch.manual_seed(0)
    save_policy(art["models"] / "stl_sft.pt", Policy(replace(CFG, spec_input="graph")), NORM)
    policy = Policy(CFG)
    save_policy(art["models"] / "base.pt", policy, NORM)
    for step in (1, 2):
        save_weights(snapshot_path(art["snapshots"] / "base", step), policy.state_dict(), CFG, NORM, {"step": step})
    params = config.validate(yaml.safe_load(params_with(OVERLAY)))
    entries = read_entries(art["entries"], read_scenes(art["envs"], art["tasks"]), art["bank"])
    with torch.no_grad():
        torch.set_num_threads(1)
        records = rollout_warehouse(
            policy.eval(),
            Processor(CFG, NORM, params.stl.signals),
            complete_mjcf(w),
            w,
            entries[0],
            EvalConfig.from_params(params),
            tuple(params.stl.signals),
        )
    write_parquet(rollouts_table(records), rollouts_path(art["eval"], "base"), ROLLOUTS_SCHEMA)
    (tmp / "params.yaml").write_text(params_with(OVERLAY))
    return art


def _args(art: dict[str, Path], tmp: Path) -> list[str]:
    flags = {name: "entries-file" if name == "entries" else name for name in art}
    return [
        *(x for name, path in art.items() for x in (f"--{flags[name]}", str(path))),
        "--params",
        str(tmp / "params.yaml"),
    ]


def test_diagnose_supervision_measures_the_curated_data(tmp_path, capsys):
    art = _artifacts(tmp_path)
    pairs = tmp_path / SUPERVISION_PAIRS
    write_parquet(
        pa.table(
            {
                "pair_id": [0],
                "pos_traj_id": [0],
                "neg_traj_id": [1],
                "formula_id": [0],
                "group_id": [0],
                "env_id": [0],
                "task_id": [0],
                "start_distance": [0.1],
            }
        ),
        pairs,
        PAIRS_SCHEMA,
    )
    paths = {
        "trajectories": art["trajectories"],
        "demos": art["demos"],
        "pairs": pairs,
        "checkpoint": art["models"] / "base.pt",
        "params": tmp_path / "params.yaml",
        "out": tmp_path / "out",
    }
    assert main(["diagnose", "supervision", *(x for k, v in paths.items() for x in (f"--{k}", str(v)))]) == 0
    printed = capsys.readouterr().out
    assert "preference pairs P: 1 pairs, 2 (pair, window) chunks" in printed and "formula R²" in printed
    result = json.loads((tmp_path / "out" / "supervision.json").read_text())
    # the satisfying demonstration flies 20 samples: windows at steps 0 and 10 (render.stride); D⁺ has three rows
    # at step 0 of group 0, with formulas 1 and 0: one context.
    assert result["windows"] == 2 and result["d_plus"]["samples"] == 3 and result["d_plus"]["contexts"] == 1


def test_diagnose_policy_and_curve_end_to_end(tmp_path, capsys):
    art = _artifacts(tmp_path)
    out = tmp_path / "out"
    assert (
        main(
            [
                "diagnose",
                "policy",
                "base",
                *_args(art, tmp_path),
                "--out",
                str(out),
                "--openloop-frames",
                "0",
                "--variants",
                "apq=2,sigma_w=0",
                "--per-task",
                "2",
            ]
        )
        == 0
    )
    printed = capsys.readouterr().out
    for part in ("harness", "openloop", "probe", "closedloop", "variants"):
        assert f"== {part}" in printed and (out / f"{part}.json").is_file()
    closed = json.loads((out / "closedloop.json").read_text())
    assert closed["eval_match"] == {
        "rollouts": 2,
        "max_abs_trajectory_difference_m": 0.0,
        "outcomes_differing": 0,
        "batches_as_eval": True,
    }
    assert (
        closed["summary"]["reach"]["rollouts"] == 2 and len(json.loads((out / "closedloop_rows.json").read_text())) == 2
    )
    harness = json.loads((out / "harness.json").read_text())
    assert harness["sigma_w=0"]["nl_task"] == 100.0 and harness["sigma_w=0"]["collision"] == 0.0
    openloop = json.loads((out / "openloop.json").read_text())
    assert [openloop[p]["frames"] for p in ("tau0", "flight", "hover")] == [2, 2, 2]
    assert set(json.loads((out / "variants.json").read_text())) == {"apq=2", "sigma_w=0"}
    assert set(json.loads((out / "summary.json").read_text())["timings_s"]) == {
        "harness",
        "openloop",
        "probe",
        "closedloop",
        "variants",
    }

    assert main(["diagnose", "curve", "base", *_args(art, tmp_path), "--out", str(out)]) == 0
    curve = json.loads((out / "curve.json").read_text())
    assert list(curve["curve"]) == ["1", "2"] and curve["curve"]["2"]["all"]["rollouts"] == 2
    assert "step 2: NL" in capsys.readouterr().out


def test_the_curve_is_one_mlflow_run_with_a_metric_per_snapshot_step(tmp_path, monkeypatch):
    from mlflow import MlflowClient

    art = _artifacts(tmp_path)
    store = f"file://{tmp_path}/mlruns"  # the file store: the same tracker code, without sqlite's migrations (8 s)
    monkeypatch.setenv("MLFLOW_ALLOW_FILE_STORE", "true")
    monkeypatch.chdir(tmp_path)  # the project root: nothing lands in the repository
    (tmp_path / "params.yaml").write_text(params_with({**OVERLAY, "tracking": {"enabled": True, "uri": store}}))
    assert main(["diagnose", "curve", "base", *_args(art, tmp_path)]) == 0
    client = MlflowClient(tracking_uri=store)
    experiment = client.get_experiment_by_name(config.load(tmp_path / "params.yaml").tracking.experiment)
    (run,) = client.search_runs([experiment.experiment_id])
    assert run.info.run_name == "diagnose_curve@base" and run.data.tags["lvla.stage"] == "diagnose_curve@base"
    history = client.get_metric_history(run.info.run_id, "all/nl_task")
    assert sorted(m.step for m in history) == [1, 2] and run.data.params["method"] == "base"


def test_a_spec_conditioned_policy_is_shown_each_demonstrations_first_d_plus_formula(tmp_path, capsys):
    art = _artifacts(tmp_path)
    assert formulas_by_trajectory(art["demos"], art["bank"]) == {
        0: "always[0:20](z >= 0.5)",
        1: "eventually[0:20](x >= 2.0)",
    }
    assert main(["diagnose", "policy", "stl_sft", *_args(art, tmp_path), "--parts", "openloop,probe"]) == 0
    printed = capsys.readouterr().out
    assert "6 frames of 2 demonstrations" in printed and "swap_images: mean" in printed


def test_diagnose_refuses_unknown_methods_parts_and_missing_snapshots(tmp_path, capsys):
    (tmp_path / "params.yaml").write_text(params_with(OVERLAY))
    params = ["--params", str(tmp_path / "params.yaml")]
    assert main(["diagnose", "policy", "nosuch", *params]) == 2
    assert main(["diagnose", "policy", "base", "--parts", "closed,nosuch", *params]) == 2
    assert main(["diagnose", "curve", "base", "--snapshots", str(tmp_path), *params]) == 2
    err = capsys.readouterr().err
    assert "no method 'nosuch'" in err and "--parts: unknown ['nosuch']" in err and "no snapshots in" in err


def test_diagnose_crate_counts_the_solves_and_compares_two_outputs(tmp_path, capsys):
    art = _artifacts(tmp_path)
    params = ["--params", str(ROOT / "params.yaml"), "--envs", str(art["envs"]), "--tasks", str(art["tasks"])]
    assert main(["diagnose", "crate", *params, "--instances", "1"]) == 0
    assert "axis solves over 1 instances" in capsys.readouterr().out
    moved = straight((1.0, 4.0, 1.4), (2.4, 4.0, 1.25), 20)
    moved[7, 1] += 0.01
    other = tmp_path / "other.parquet"
    demos = [moved, straight((1.0, 3.9, 1.4), (2.4, 3.9, 1.3), 25)]
    write_parquet(trajectories_table([_trajectory(p) for p in demos]), other, TRAJECTORIES_SCHEMA)
    assert main(["diagnose", "crate", "--compare", str(art["trajectories"]), str(other)]) == 0
    out = capsys.readouterr().out
    assert "2 trajectories; max |Δ position| 0.01 m" in out and "> 0.001 m: 1" in out
