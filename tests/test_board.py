"""The tiled board: MuJoCo keeps every contact of the flex slice, on the model's flex and on
one refined once, and the physics scene's board is the planner's box cut into tiles."""

from __future__ import annotations

import collections

import mujoco
import numpy as np
import pytest
from dm_control import mjcf

from rotclone_sim.constants import BOARD_SIZE
from rotclone_sim.models.board import add_board_geoms
from rotclone_sim.models.scenes import build_scene, compile_scene
from rotclone_sim.models.tomato import PHYSICS_OPTIONS, SLICE_CELLS, add_slice, get_preset
from rotclone_sim.physics.place import SUPPORT_SENSORS
from rotclone_sim.physics.rig import BOARD_TOP, build_rig_model

REFINED = (2 * SLICE_CELLS[0], 2 * SLICE_CELLS[1], 1)
SETTLE_S = 0.4


def _one_box_model(cells, timestep):
    """The rig's slice on a board of one box geom (model 5's board): the negative control."""
    root = mjcf.RootElement()
    root.option.set_attributes(**{**PHYSICS_OPTIONS, "timestep": timestep})
    board = root.worldbody.add("body", name="board", pos=(0, 0, BOARD_TOP / 2))
    add_board_geoms(board, (0.2, 0.2, BOARD_TOP), tiled=False, conaffinity=3)
    add_slice(root, (0, 0, BOARD_TOP + 0.004), get_preset("firm"), cells=cells)
    return mujoco.MjModel.from_xml_string(root.to_xml_string(), root.get_assets())


def _settle(model) -> mujoco.MjData:
    """The slice settled on the board (a rig's fork held 20 cm up)."""
    data = mujoco.MjData(model)
    data.mocap_pos[:] = (0.0, 0.0, 0.2)
    for _ in range(round(SETTLE_S / model.opt.timestep)):
        mujoco.mj_step(model, data)
    return data


def _settled(model):
    """(most contacts of one geom with the slice, lowest flex vertex above the board [m])
    after the slice settles."""
    data = _settle(model)
    per_geom = collections.Counter(
        int(max(c.geom)) for c in data.contact[: data.ncon] if c.flex[0] >= 0 or c.flex[1] >= 0
    )
    return max(per_geom.values()), float(data.flexvert_xpos[:, 2].min() - BOARD_TOP)


@pytest.fixture(scope="module")
def settled():
    """Both boards, the model's flex (2 ms) and one refined once (1 ms, the convergence
    check's)."""
    preset = get_preset("firm")
    out = {}
    for flex, cells, step in (("model", SLICE_CELLS, 0.002), ("refined", REFINED, 0.001)):
        out["tiles", flex] = _settled(build_rig_model(preset, step, cells))
        out["one box", flex] = _settled(_one_box_model(cells, step))
    return out


def test_no_geom_meets_the_contact_cap(settled):
    for flex in ("model", "refined"):
        assert settled["tiles", flex][0] < mujoco.mjMAXCONPAIR
        # negative control: on one box MuJoCo keeps exactly its cap, so contacts were dropped
        assert settled["one box", flex][0] == mujoco.mjMAXCONPAIR


def test_the_refined_flex_rests_as_high(settled):
    radius = 0.0005  # the vertices' collision radius (tomato.FLEX_RADIUS)
    model, refined = settled["tiles", "model"][1], settled["tiles", "refined"][1]
    # within 0.1 mm of resting on the vertices' radius, and within 0.05 mm of each other
    assert radius - 1e-4 < refined < model < radius
    assert model - refined < 5e-5
    # negative control: on one box the refined flex, its nodes 3.4x lighter, sinks deeper
    assert settled["one box", "model"][1] - settled["one box", "refined"][1] > 3e-4


def test_the_physics_board_is_the_planner_box_in_tiles():
    flex = compile_scene(build_scene("ur5", slice_kind="flex", visuals="procedural"))
    rigid = compile_scene(build_scene("ur5", slice_kind="rigid", visuals="procedural"))
    board = flex.body("board").id
    tiles = [g for g in range(flex.ngeom) if flex.geom_bodyid[g] == board]
    assert len(tiles) > 4 and "board" not in {flex.geom(g).name for g in tiles}
    box = rigid.geom("board")
    assert box.bodyid[0] == rigid.body("board").id
    size = flex.geom_size[tiles]
    # the same top and bottom, and the tiles' areas add up to the box's: no gap, no overlap
    assert np.allclose(size[:, 2], box.size[2])
    assert np.allclose(flex.geom_pos[tiles, 2], 0.0)
    assert 4 * np.prod(size[:, :2], axis=1).sum() == pytest.approx(BOARD_SIZE[0] * BOARD_SIZE[1])
    low = (flex.geom_pos[tiles, :2] - size[:, :2]).min(axis=0)
    high = (flex.geom_pos[tiles, :2] + size[:, :2]).max(axis=0)
    assert np.allclose(high, -low) and np.allclose(high, np.array(BOARD_SIZE[:2]) / 2)
    assert {flex.geom_conaffinity[g] for g in tiles} == {box.conaffinity[0]}
    assert np.allclose(flex.geom_friction[tiles], box.friction)


def test_the_board_sensor_reads_the_slice_on_every_tile():
    preset = get_preset("firm")
    model = build_rig_model(preset, 0.002, SLICE_CELLS, plate_xy=(0.3, 0.0))
    data = _settle(model)
    up = data.sensor(SUPPORT_SENSORS["board"]).data
    # the slice at rest on the board: the board carries its weight, through many tiles
    assert abs(up[2]) == pytest.approx(preset.weight, rel=0.02)
    touched = {int(max(c.geom)) for c in data.contact[: data.ncon] if max(c.flex) >= 0}
    assert len(touched) > 4
