"""The flight table: step and path length up to the first collision, relative to the base, beside STL Sat."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from lvla.report.flight import COLUMNS, flight_frame, flown, write_flight


def _rollouts(trajectories: list[list[tuple]], collisions: list[int], sat: list[bool], split: str) -> pd.DataFrame:
    return pd.DataFrame(
        {
            "entry_id": range(len(sat)),
            "start": 0,
            "split": split,
            "stl_sat": sat,
            "first_collision": collisions,
            "trajectory": trajectories,
        }
    )


def test_flown_stops_before_the_first_colliding_step():
    points = [(0, 0, 0), (0.3, 0, 0), (0.3, 0.4, 0), (0.3, 0.4, 1.0)]
    assert flown(points, -1) == pytest.approx([0.3, 0.4, 1.0])
    assert flown(points, 1) == pytest.approx([0.3])  # step 1 (0.4 m) collided: not flight
    assert len(flown(points, 0)) == 0


def test_hand_computed_rows_and_the_relative_step(tmp_path):
    base = _rollouts(
        [
            [(0, 0, 0), (0.1, 0, 0), (0.1, 0.2, 0), (0.1, 0.2, 0.2)],  # steps 0.1, 0.2, 0.2
            [(0, 0, 0), (0.3, 0, 0), (0.3, 0.4, 0)],
        ],  # collides at step 1: steps 0.3
        [-1, 1],
        [True, False],
        "seen",
    )
    logic = _rollouts(
        [
            [(0, 0, 0), (0.35, 0, 0)],
            [(1, 0, 0), (1, 0.35, 0)],
            [(0, 0, 0), (5, 0, 0)],
        ],  # crashes at its first step: no flight, path 0
        [-1, -1, 0],
        [True, True, False],
        "seen",
    )
    frame = flight_frame({"base": base, "logic_vla": logic})
    assert list(frame.columns) == list(COLUMNS)
    b, lv = frame.loc[("Seen", "π0.5 (base)")], frame.loc[("Seen", "Logic-VLA")]
    assert b["step length (m)"] == pytest.approx((0.5 / 3 + 0.3) / 2)
    assert b["path length (m)"] == pytest.approx((0.5 + 0.3) / 2)
    assert (b["STL Sat (%)"], b["step length vs base (%)"]) == (50.0, 0.0)
    assert lv["step length (m)"] == pytest.approx(0.35)  # the step-0 crash is not averaged in
    assert lv["path length (m)"] == pytest.approx(0.7 / 3)
    assert lv["step length vs base (%)"] == pytest.approx(100 * (0.35 / ((0.5 / 3 + 0.3) / 2) - 1))
    assert lv["STL Sat (%)"] == pytest.approx(200 / 3)
    md, csv = write_flight(frame, tmp_path)
    assert "| Seen | Logic-VLA | 0.3500 | +50.0 |" in md.read_text()
    assert len(pd.read_csv(csv)) == 2


def test_without_the_reference_the_relative_step_is_blank(tmp_path):
    frame = flight_frame({"logic_vla": _rollouts([[(0, 0, 0), (0.2, 0, 0)]], [-1], [True], "seen")})
    assert np.isnan(frame.iloc[0]["step length vs base (%)"])
    md, _ = write_flight(frame, tmp_path)
    assert "| 0.2000 | – |" in md.read_text()
