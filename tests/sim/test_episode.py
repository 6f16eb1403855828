"""The held episode: a trajectory's samples, then its last sample held."""

from __future__ import annotations

import numpy as np

from lvla.sim.episode import held

PATH = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [2.0, 0.0, 1.0]])


def test_an_episode_holds_the_last_sample_past_the_end():
    assert held(PATH, 5)[:, 0].tolist() == [0.0, 1.0, 2.0, 2.0, 2.0]


def test_an_episode_shorter_than_the_trajectory_cuts_it():
    assert held(PATH, 2)[:, 0].tolist() == [0.0, 1.0]


def test_a_window_from_a_later_start_holds_too():
    assert held(PATH, 3, start=1)[:, 0].tolist() == [1.0, 2.0, 2.0]
    assert held(PATH, 2, start=7)[:, 0].tolist() == [2.0, 2.0]
