"""The MuJoCo model written by lvla.scenes.mjcf."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from lvla.scenes.mjcf import REGION_GROUP, warehouse_mjcf
from lvla.scenes.warehouse import generate_warehouse
from tests.defaults import scene_config

DRONE = """    <body name="drone" pos="{x} {y} {z}">
      <freejoint/>
      <geom name="drone_hull" type="box" size="0.16 0.12 0.04" mass="0.9" contype="1" conaffinity="1"/>
      <camera name="onboard" pos="0.17 0 0" xyaxes="0 -1 0 0 0 1"/>
    </body>"""


@pytest.fixture(scope="module")
def warehouse():
    return generate_warehouse(0, scene_config(), np.random.default_rng(0))


def _geom(model: mujoco.MjModel, name: str):
    return model.geom(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name))


def test_loads_with_matching_geoms(warehouse):
    model = mujoco.MjModel.from_xml_string(warehouse_mjcf(warehouse))
    assert model.ngeom == 1 + 5 + len(warehouse.obstacles) + len(warehouse.targets) + 1
    for i, o in enumerate(warehouse.obstacles):
        g = _geom(model, f"obstacle_{i}")
        lo, hi = np.array(o.lo), np.array(o.hi)
        np.testing.assert_allclose(g.pos, (lo + hi) / 2, atol=1e-8)
        np.testing.assert_allclose(g.size, (hi - lo) / 2, atol=1e-8)
        np.testing.assert_allclose(g.rgba, o.rgba, atol=1e-6)
        assert g.type[0] == mujoco.mjtGeom.mjGEOM_BOX and g.contype[0] == 1 and g.conaffinity[0] == 1
    for t in warehouse.targets:
        g = _geom(model, f"target_{t.target_id}")
        np.testing.assert_allclose(g.pos, t.centre, atol=1e-8)
        assert g.contype[0] == 0 and g.conaffinity[0] == 0 and g.group[0] == REGION_GROUP and g.rgba[3] < 1
    start = _geom(model, "start_region")
    np.testing.assert_allclose(start.pos, warehouse.start_centre, atol=1e-8)
    assert start.contype[0] == 0 and start.conaffinity[0] == 0


def test_walls_bound_the_workspace_from_outside(warehouse):
    model = mujoco.MjModel.from_xml_string(warehouse_mjcf(warehouse))
    lo, hi = np.array(warehouse.workspace_lo), np.array(warehouse.workspace_hi)
    inner = {
        "wall_west": (0, lo[0], 1),
        "wall_east": (0, hi[0], -1),
        "wall_south": (1, lo[1], 1),
        "wall_north": (1, hi[1], -1),
        "wall_ceiling": (2, hi[2], -1),
    }
    for name, (axis, face, sign) in inner.items():
        g = _geom(model, name)
        assert g.contype[0] == 1 and g.conaffinity[0] == 1
        assert abs(g.pos[axis] + sign * g.size[axis] - face) < 1e-9  # inner face on the boundary
    assert _geom(model, "floor").type[0] == mujoco.mjtGeom.mjGEOM_PLANE
    assert model.nlight == 2 and model.ntex == 1 and model.nmat == 1


def test_extra_worldbody_and_assets_end_up_in_the_model(warehouse):
    start = warehouse.start_centre
    extra = DRONE.format(x=start[0], y=start[1], z=start[2])
    asset = '    <material name="drone_mat" rgba="0.2 0.2 0.2 1"/>'
    model = mujoco.MjModel.from_xml_string(warehouse_mjcf(warehouse, extra_worldbody=extra, extra_assets=asset))
    assert model.ncam == 1 and model.camera("onboard").bodyid[0] == model.body("drone").id
    assert model.nmat == 2
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    assert data.ncon == 0  # S is clear of everything


def test_drone_collides_with_obstacles(warehouse):
    o = warehouse.obstacles[0]
    x, y = (o.lo[0] + o.hi[0]) / 2, (o.lo[1] + o.hi[1]) / 2
    model = mujoco.MjModel.from_xml_string(warehouse_mjcf(warehouse, DRONE.format(x=x, y=y, z=o.hi[2])))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    hull = model.geom("drone_hull").id
    touched = {model.geom(int(c.geom[0] + c.geom[1] - hull)).name for c in data.contact[: data.ncon]}
    assert touched == {"obstacle_0"}


def test_text_is_deterministic(warehouse):
    again = generate_warehouse(0, scene_config(), np.random.default_rng(0))
    assert warehouse_mjcf(warehouse) == warehouse_mjcf(again)
    assert "e-" not in warehouse_mjcf(warehouse)  # no float noise such as 1.0000000000000002e-05


def test_the_offscreen_buffer_is_not_multisampled(warehouse):
    # the render stage and the closed loop both load this file: one setting gives both the same frames
    model = mujoco.MjModel.from_xml_string(warehouse_mjcf(warehouse))
    assert model.vis.quality.offsamples == 0
