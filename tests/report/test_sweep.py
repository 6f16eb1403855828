"""The sweep table: Seen only, each experiment's overrides and the held-out preference check."""

from __future__ import annotations

from lvla.report.sweep import SweepRow, rows_from_experiments, sweep_markdown


def _split(stl: float, nl: float, coll: float) -> dict:
    return {
        "stl_sat": stl,
        "stl_sat_ci": [stl - 5, stl + 5],
        "nl_task": nl,
        "nl_task_ci": [nl - 1, nl + 1],
        "collision": coll,
        "collision_ci": [0.0, coll + 2],
    }


def test_rows_show_the_seen_split_only_with_intervals():
    seen = _split(60.0, 40.0, 5.0) | {"conditioning_gap": {"difference": 3.3, "ci": [-1.7, 8.3]}}
    unseen = _split(99.0, 99.0, 99.0)
    rows = [
        SweepRow(
            "x1",
            {"train.methods.logic_vla.optim.lr": 3e-05},
            {"seen": seen, "unseen_parameter": unseen},
            {"held_out_delta_positive_after": 0.625},
        ),
        SweepRow("x0", {}, {"seen": _split(50.0, 45.0, 10.0)}, {}),
    ]
    lines = sweep_markdown(rows).splitlines()
    assert lines[0].startswith("| experiment | overrides | held-out Δ > 0 (%) | Seen STL Sat (%)")
    assert lines[2] == (
        "| x1 | `train.methods.logic_vla.optim.lr=3e-05` | 62.5 | 60.0 [55.0, 65.0] | 40.0 [39.0, 41.0]"
        " | 5.0 [0.0, 7.0] | +3.3 [-1.7, +8.3] |"
    )
    assert lines[3] == "| x0 | (the default) | – | 50.0 [45.0, 55.0] | 45.0 [44.0, 46.0] | 10.0 [0.0, 12.0] | – |"
    assert "99.0" not in "\n".join(lines)  # the Unseen splits never reach the table


def _state(rev, name, lr, seen, held):
    params = {"train": {"methods": {"logic_vla": {"optim": {"lr": lr}}}}, "tracking": {"uri": f"sqlite:///{rev}.db"}}
    metrics = {
        "reports/metrics/logic_vla.json": {"data": {"seen": seen}},
        "reports/metrics/train/logic_vla.json": {"data": {"held_out_delta_positive_after": held}},
    }
    return {"rev": rev, "name": name, "data": {"params": {"params.yaml": {"data": params}}, "metrics": metrics}}


def test_rows_from_dvc_exp_show_json_diff_each_experiment_against_its_baseline():
    base = _state("abcdef0123", None, 3e-4, _split(50.0, 40.0, 5.0), 0.5)
    queued = {"rev": "q", "name": "queued", "data": {"params": {}, "metrics": {}}}
    shown = [
        {"rev": "workspace", "data": {}},
        base
        | {"experiments": [{"revs": [_state("e1", "lr-low", 3e-5, _split(60.0, 40.0, 5.0), 0.7)]}, {"revs": [queued]}]},
    ]
    rows = rows_from_experiments(shown, "logic_vla")
    assert [(r.name, dict(r.overrides)) for r in rows] == [
        ("abcdef0 (baseline)", {}),
        ("lr-low", {"train.methods.logic_vla.optim.lr": 3e-5}),  # tracking.uri differs too, but changes no result
    ]
    assert rows[1].train_metrics["held_out_delta_positive_after"] == 0.7


def test_a_key_added_to_an_empty_optim_is_the_override():
    base = _state("abcdef0123", None, 3e-4, _split(50.0, 40.0, 5.0), 0.5)
    base["data"]["params"]["params.yaml"]["data"]["train"]["methods"]["logic_vla"]["optim"] = {}
    shown = [base | {"experiments": [{"revs": [_state("e1", "lr-low", 3e-5, _split(60.0, 40.0, 5.0), 0.7)]}]}]
    assert dict(rows_from_experiments(shown, "logic_vla")[1].overrides) == {"train.methods.logic_vla.optim.lr": 3e-5}


def test_a_running_experiment_is_left_out_and_committed_files_give_the_intervals():
    base = _state("abcdef0123", None, 3e-4, {"stl_sat": 50.0, "nl_task": 40.0, "collision": 5.0}, 0.5)
    running = _state("r1", "running", 1e-5, _split(50.0, 40.0, 5.0), 0.5)
    running["data"]["rev"] = "workspace"  # what `dvc exp show` prints for an experiment still running
    queued = {"rev": "q", "name": "queued", "data": {"rev": "q", "params": {}, "metrics": {}}}
    shown = [base | {"experiments": [{"revs": [running]}, {"revs": [queued]}]}]
    committed = {
        ("abcdef0123", "reports/metrics/logic_vla.json"): {"seen": _split(50.0, 40.0, 5.0)},
        ("q", "reports/metrics/logic_vla.json"): {"seen": _split(50.0, 40.0, 5.0)},
    }  # the stash: baseline's
    rows = rows_from_experiments(shown, "logic_vla", lambda rev, path: committed.get((rev, path)))
    assert [r.name for r in rows] == ["abcdef0 (baseline)"]  # neither the running nor the queued one
    assert rows[0].eval_metrics["seen"]["stl_sat_ci"] == [45.0, 55.0]  # from the committed file
    assert rows[0].train_metrics["held_out_delta_positive_after"] == 0.5  # no committed file: exp show's data
    assert "| 50.0 | 40.0 | 5.0 |" in sweep_markdown(rows_from_experiments(shown, "logic_vla"))  # no interval known
