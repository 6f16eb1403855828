"""`lvla demo` on the tiny run's checkpoints: a replayed entry is eval's rollout exactly, the video is written,
and every bad input gets one line and exit status 2."""

from __future__ import annotations

import argparse

import numpy as np
import pandas as pd
import pytest

from lvla.cli import build_parser, main
from lvla.commands import demo

pytestmark = pytest.mark.e2e


def _args(repo, *argv: str) -> argparse.Namespace:
    args = build_parser().parse_args(["demo", *argv])
    for name in (*demo.DEMO_DEFAULTS, "params", "lock"):
        setattr(args, name, str(repo.path / getattr(args, name)))
    return args


def test_a_replayed_entry_flies_exactly_evals_rollout(pipeline):
    repo, _ = pipeline
    rollouts = pd.read_parquet(repo.path / "artifacts/eval/logic_vla/rollouts.parquet")
    row = rollouts.iloc[len(rollouts) // 2]
    args = _args(repo, "--compare", "base,logic_vla", "--entry", str(row.entry_id), "--start", str(row.start))
    params = demo.config.load(args.params)
    names, scene, entries, which = demo._request(args, params)
    policies = demo._policies(names, params, demo.Path(args.models), demo.Path(args.lock))
    from lvla.demo.run import fly_methods
    from lvla.evaluate.rollout import EvalConfig

    flights = fly_methods(policies, scene, entries, which, EvalConfig.from_params(params), tuple(params.stl.signals))
    for flight in flights:
        table = pd.read_parquet(repo.path / f"artifacts/eval/{flight.method}/rollouts.parquet")
        want = table[(table.entry_id == row.entry_id) & (table.start == row.start)].iloc[0]
        for key in ("rho", "stl_sat", "nl_task", "collision", "first_collision", "seed"):
            assert flight.record[key] == want[key], (flight.method, key)
        assert (flight.positions == np.stack(want.trajectory)).all()


def test_the_command_prints_evals_values_and_writes_the_video(pipeline, tmp_path, capsys, monkeypatch):
    repo, _ = pipeline
    monkeypatch.chdir(repo.path)
    out = tmp_path / "replay.gif"
    rollouts = pd.read_parquet(repo.path / "artifacts/eval/logic_vla/rollouts.parquet")
    row = rollouts.iloc[0]
    argv = ["demo", "--method", "logic_vla", "--entry", str(row.entry_id), "--start", str(row.start)]
    assert main([*argv, "--out", str(out), "--resolution", "32"]) == 0
    printed = capsys.readouterr().out.splitlines()
    yes = {True: "yes", False: "no"}
    assert printed[0] == (
        f"logic_vla: ρ = {row.rho:+.3f} m, STL Sat {yes[row.stl_sat]}, NL task {yes[row.nl_task]}, "
        f"collision {yes[row.collision]}"
    )
    assert out.is_file() and printed[-1].startswith(f"{out}: ")


def test_a_formula_of_ones_own_flies(pipeline, tmp_path, capsys, monkeypatch):
    repo, _ = pipeline
    monkeypatch.chdir(repo.path)
    out = tmp_path / "own.mp4"
    argv = ["demo", "--method", "stl_sft", "--env", "0", "--task", "1", "--formula", "eventually[0:120](z >= 1.5)"]
    assert main([*argv, "--seed", "3", "--out", str(out), "--resolution", "32"]) == 0
    assert capsys.readouterr().out.startswith("stl_sft: ρ = ")
    assert out.stat().st_size > 0


OWN = ["--method", "base", "--env", "0", "--task", "0", "--formula", "always[0:5](z >= 0.5)"]  # a valid flight


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--method", "logic_vl", *OWN[2:]], "did you mean logic_vla"),
        (["--method", "base", "--env", "9", *OWN[4:]], "--env 9: out of range"),
        (["--method", "base", "--env", "0", "--task", "7", *OWN[6:]], "--task 7: out of range"),
        ([*OWN[:-1], "always[0:5](x <"], "position 14: expected '<=' or '>='"),
        ([*OWN[:-1], "always[0:5](q <= 1)"], "unknown signal 'q'"),
        ([*OWN, "--start", "99,99,1"], "outside the start"),
        (["--method", "base", "--entry", "0", "--start", "9"], "--start 9: with --entry"),
        ([*OWN, "--models", "nowhere"], "no checkpoint"),
        ([*OWN, "--out", "no/such/x.mp4"], "not exist"),
    ],
)
def test_every_bad_input_gets_one_line_and_status_2(pipeline, tmp_path, capsys, monkeypatch, extra, message):
    repo, _ = pipeline
    monkeypatch.chdir(repo.path)
    argv = ["demo", *extra] + ([] if "--out" in extra else ["--out", str(tmp_path / "x.mp4")])
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []  # nothing written


def test_a_stale_checkpoint_names_the_stage_to_rerun(pipeline, tmp_path, capsys, monkeypatch):
    repo, _ = pipeline
    monkeypatch.chdir(repo.path)
    lock = repo.path / "stale.lock"  # beside dvc.lock: its outs' paths are relative to the lock's folder
    text = (repo.path / "dvc.lock").read_text()
    stage = demo.yaml.safe_load(text)["stages"]["train@base"]
    md5 = next(o["md5"] for o in stage["outs"] if o["path"].endswith("base.pt"))
    lock.write_text(text.replace(md5, "0" * 32))
    argv = ["demo", "--method", "base", "--env", "0", "--task", "0", "--formula", "3", "--lock", str(lock)]
    try:
        assert main([*argv, "--out", str(tmp_path / "x.mp4")]) == 2
    finally:
        lock.unlink()
    assert "(stale); run `dvc repro train@base`" in capsys.readouterr().err


def test_the_demo_reads_the_artifacts_where_dvc_yaml_puts_them():
    art = demo.yaml.safe_load((demo.Path(__file__).parents[2] / "dvc.yaml").read_text())["vars"][0]["art"]
    for name, path in demo.DEMO_DEFAULTS.items():
        assert path == art[name], name
