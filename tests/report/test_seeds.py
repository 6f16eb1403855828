"""Training-seed replicas: found by key, named after their method, rates and paired differences with the spread."""

from __future__ import annotations

import json

import pytest

from lvla.cli import main
from lvla.errors import LvlaError
from lvla.report.seeds import by_seed, paired_markdown, rates_markdown
from lvla.report.tables import method_name

METHODS = ["base", "stl_sft", "logic_vla_seed3", "stl_sft_seed2", "logic_vla", "logic_vla_seed2", "stl_sft_seed3"]


def _split(stl: float, nl: float, coll: float) -> dict:
    return {"stl_sat": stl, "nl_task": nl, "collision": coll}


def _metrics(stl: float) -> dict:
    return {
        "seen": _split(stl, 90.0, 0.0),
        "unseen_parameter": _split(stl, 80.0, 2.0),
        "unseen_structure": _split(stl, 70.0, 4.0),
    }


def _paired(diff: float) -> dict:
    one = {"difference": diff, "ci": [diff - 5, diff + 5], "mcnemar_p": 0.5}
    return {"all": one, "seen": one, "unseen_parameter": one, "unseen_structure": one}


def test_replicas_are_found_by_key_in_seed_order_and_named_after_their_method():
    assert by_seed("logic_vla", METHODS) == {1: "logic_vla", 2: "logic_vla_seed2", 3: "logic_vla_seed3"}
    assert by_seed("base", METHODS) == {1: "base"}
    assert method_name("logic_vla_seed2") == "Logic-VLA, training seed 2"
    assert method_name("logic_vla") == "Logic-VLA" and method_name("mine_seed2") == "mine_seed2"


def test_rates_show_every_replica_and_the_mean_and_range():
    metrics = {"stl_sft": _metrics(50.0), "stl_sft_seed2": _metrics(60.0), "stl_sft_seed3": _metrics(70.0)}
    lines = rates_markdown(metrics, "stl_sft").splitlines()
    assert lines[2].startswith("| STL-SFT | 50.0 | 90.0 | 0.0 | 50.0 | 80.0 | 2.0 |")
    assert lines[3].startswith("| STL-SFT, training seed 2 | 60.0 |")
    # mean of 50, 60, 70 is 60; range [50, 70]; identical NL task gives a zero-width range
    assert lines[5].startswith("| mean [min, max] of 3 | 60.0 [50.0, 70.0] | 90.0 [90.0, 90.0] |")


def test_paired_differences_seed_by_seed_with_the_spread():
    paired = {
        "logic_vla_vs_stl_sft": _paired(10.0),
        "logic_vla_seed2_vs_stl_sft_seed2": _paired(-2.0),
        "logic_vla_vs_base": _paired(99.0),
    }
    lines = paired_markdown(paired, "logic_vla", "stl_sft", METHODS).splitlines()
    assert len(lines) == 5  # seed 3 has no comparison in the report: left out
    assert lines[2].startswith("| 1 (`logic_vla` − `stl_sft`) | +10.0 [+5.0, +15.0], p 0.5 |")
    assert lines[3].startswith("| 2 (`logic_vla_seed2` − `stl_sft_seed2`) | -2.0 [-7.0, +3.0], p 0.5 |")
    assert lines[4].startswith("| mean [min, max] of 2 | +4.0 [-2.0, +10.0] |")
    with pytest.raises(LvlaError, match="add it to report.comparisons"):
        paired_markdown({}, "logic_vla", "stl_sft", METHODS)


def test_the_cli_writes_both_tables(tmp_path, capsys):
    folder = tmp_path / "metrics"
    folder.mkdir()
    for name, stl in (("stl_sft", 50.0), ("logic_vla", 55.0), ("stl_sft_seed2", 52.0), ("logic_vla_seed2", 60.0)):
        (folder / f"{name}.json").write_text(json.dumps(_metrics(stl)))
    paired = tmp_path / "paired.json"
    paired.write_text(
        json.dumps({"logic_vla_vs_stl_sft": _paired(5.0), "logic_vla_seed2_vs_stl_sft_seed2": _paired(8.0)})
    )
    out = tmp_path / "seeds.md"
    assert (
        main(["seeds", "stl_sft", "logic_vla", "--metrics", str(folder), "--paired", str(paired), "--out", str(out)])
        == 0
    )
    text = out.read_text()
    assert text == capsys.readouterr().out
    assert (
        "| mean [min, max] of 2 | 51.0 [50.0, 52.0] |" in text
        and "| mean [min, max] of 2 | +6.5 [+5.0, +8.0] |" in text
    )
    assert main(["seeds", "stl_sft", "nothing", "--metrics", str(folder), "--paired", str(paired)]) == 2
    assert "no " in capsys.readouterr().err
    assert main(["seeds", "stl_sft", "logic_vla", "--metrics", str(folder), "--paired", str(tmp_path / "x.json")]) == 2
    assert "x.json" in capsys.readouterr().err  # a missing file is named, not a traceback
