"""Cameras: determinism and geometry (a known box appears where the camera model says it must)."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from lvla.sim.model import ROOM_FOVY, complete_mjcf
from lvla.sim.render import SceneRenderer
from tests.sim.scenes import empty, one_box

POSE = np.array([[1.0, 4.0, 1.4, 0.0]])  # at x = 1, facing +x, towards the red box at x in [3, 4]


def _project(renderer: SceneRenderer, camera: str, point: np.ndarray, fovy: float) -> tuple[int, int]:
    """Pixel (row, col) of a world point through MuJoCo's pinhole camera (looking along -z)."""
    data, cam = renderer.data, renderer.model.camera(camera).id
    local = data.cam_xmat[cam].reshape(3, 3).T @ (point - data.cam_xpos[cam])
    f = renderer.resolution / 2 / math.tan(math.radians(fovy) / 2)
    col = renderer.resolution / 2 + f * local[0] / -local[2]
    row = renderer.resolution / 2 - f * local[1] / -local[2]
    return int(row), int(col)


def _reddish(pixel: np.ndarray) -> bool:
    r, g, b = (int(c) for c in pixel)
    return r > 60 and r > 2 * g and r > 2 * b


def test_same_pose_same_pixels_across_renderers():
    xml = complete_mjcf(one_box())
    with SceneRenderer(xml, 48) as a, SceneRenderer(xml, 48) as b:
        first, again, other = a.render(POSE), a.render(POSE), b.render(POSE)
    for camera in ("ego", "room"):
        assert first[camera].dtype == np.uint8 and first[camera].shape == (1, 48, 48, 3)
        np.testing.assert_array_equal(first[camera], again[camera])
        np.testing.assert_array_equal(first[camera], other[camera])


def test_the_red_box_is_where_the_cameras_project_it():
    centre = np.array([3.5, 4.0, 1.25])
    with SceneRenderer(complete_mjcf(one_box()), 64) as renderer:
        frames = renderer.render(POSE)
        ego_row, ego_col = _project(renderer, "ego", np.array([3.0, 4.0, 1.0]), 90.0)  # the box's near face
        room_row, room_col = _project(renderer, "room", centre + [0, 0, 1.25], ROOM_FOVY)  # its top face
    assert _reddish(frames["ego"][0, ego_row, ego_col])
    assert _reddish(frames["room"][0, room_row, room_col])
    with SceneRenderer(complete_mjcf(empty()), 64) as renderer:
        bare = renderer.render(POSE)
    assert not _reddish(bare["ego"][0, ego_row, ego_col]) and not _reddish(bare["room"][0, room_row, room_col])


def test_the_ego_view_turns_with_the_heading():
    with SceneRenderer(complete_mjcf(one_box()), 32) as renderer:
        facing, away = renderer.render(np.array([[1.0, 4.0, 1.4, 0.0], [1.0, 4.0, 1.4, math.pi]]))["ego"]
        room = renderer.render(np.array([[1.0, 4.0, 1.4, 0.0], [1.0, 4.0, 1.4, math.pi]]))["room"]
    red = lambda img: sum(_reddish(p) for p in img.reshape(-1, 3))  # noqa: E731
    assert red(facing) > 100 and red(away) == 0
    assert red(room[0]) > 0 and abs(int(red(room[0])) - int(red(room[1]))) <= 2  # the fixed camera barely changes


def test_the_drone_collision_geometry_fits_the_corridor_clearance():
    model = mujoco.MjModel.from_xml_string(complete_mjcf(empty()))
    geom = model.geom("drone_collision")
    radius, half_height = geom.size[:2]
    assert radius <= 0.27 and half_height <= 0.27  # CRATE's δ
    assert geom.contype[0] != 0 and model.geom("drone_fuselage").contype[0] == 0
