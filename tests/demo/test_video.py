"""The demo video: the frame count and size it promises, frames that move, nothing left behind on failure."""

from __future__ import annotations

import imageio.v3 as iio
import numpy as np
import pytest

from lvla.demo import video
from lvla.demo.run import Scene, demo_video, describe
from tests.demo.test_flight import SIGNALS, _fly
from tests.evaluate.test_rollout import _entry, setup  # noqa: F401 (the module fixture)
from tests.sim.scenes import one_box


@pytest.fixture(scope="module")
def flights(setup):  # noqa: F811
    return [_fly(setup, [_entry(1, 1)], (1, 0)), _fly(setup, [_entry(1, 1, "eventually[0:10](x >= 1.2)")], (1, 0))]


def test_the_mp4_has_a_frame_per_step_of_the_expected_size(setup, flights, tmp_path):  # noqa: F811
    out = tmp_path / "demo.mp4"
    count = demo_video(flights[:1], Scene(setup[2], one_box()), 10.0, out, 32, 10.0, SIGNALS)
    frames = iio.imread(out, plugin="pyav") if _has_pyav() else iio.imread(out)
    assert count == len(flights[0].states) == len(frames)
    w, h = (int(v * video.DPI) for v in video.PANEL_INCHES)
    assert frames.shape[1:] == (h, w, 3)
    assert not all(np.array_equal(frames[0], f) for f in frames[1:])  # the flight moves
    assert [p.name for p in tmp_path.iterdir()] == ["demo.mp4"]


def test_compare_puts_one_column_per_method_into_a_gif(setup, flights, tmp_path):  # noqa: F811
    out = tmp_path / "demo.gif"
    count = demo_video(flights, Scene(setup[2], one_box()), 10.0, out, 32, 10.0, SIGNALS)
    frames = iio.imread(out, index=None)
    assert count == len(frames) == (len(flights[0].states) + 1) // 2  # every other step
    assert frames.shape[2] == 2 * int(video.PANEL_INCHES[0] * video.DPI)


def test_an_interrupted_video_leaves_nothing(setup, flights, tmp_path, monkeypatch):  # noqa: F811
    def broken(*args):
        yield np.zeros((480, 960, 3), dtype=np.uint8)
        raise KeyboardInterrupt

    monkeypatch.setattr(video, "frames", broken)
    with pytest.raises(KeyboardInterrupt):
        demo_video(flights[:1], Scene(setup[2], one_box()), 10.0, tmp_path / "demo.mp4", 32, 10.0, SIGNALS)
    assert list(tmp_path.iterdir()) == []


def test_the_printed_outcome_is_the_record(flights):
    r = flights[0].record
    line = describe(flights[0])
    assert line.startswith(f"small: ρ = {r['rho']:+.3f} m, STL Sat ")
    assert f"NL task {'yes' if r['nl_task'] else 'no'}" in line


def _has_pyav() -> bool:
    try:
        import av  # noqa: F401
    except ImportError:
        return False
    return True
