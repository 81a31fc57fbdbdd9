"""The contact checker and its allowed-contact rule, against MuJoCo's contact list."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from rotclone_sim.planning.collision import CollisionChecker, planning_model

HOME = np.array([0, -np.pi / 2, np.pi / 2, -np.pi / 2, -np.pi / 2, 0])


@pytest.fixture(scope="module")
def checker():
    return CollisionChecker()


def test_home_is_free(checker):
    assert checker.contacts(HOME) == []
    assert checker.first_collision(HOME[None]) is None


def test_arm_through_the_table_is_a_table_collision(checker):
    hit = checker.first_collision(np.array([HOME, [0, 0.4, 0, 0, 0, 0]]))
    assert hit.waypoint == 1 and hit.kind == "table_collision"
    assert "table" in hit.geoms


def test_folded_arm_is_a_self_collision(checker):
    hit = checker.first_collision(np.array([[0, -1.6, 2.9, -1.6, 0, 0]]))
    assert hit is not None and hit.kind == "self_collision"
    # folded back, the forearm (with the fitted geoms, before wrist 1) meets the shoulder
    assert "shoulder_collision" in hit.geoms
    assert set(hit.geoms) - {"shoulder_collision"} <= {
        "forearm_link_collision",
        "wrist_1_collision",
    }


def test_fork_head_may_enter_the_slice_but_the_handle_may_not(checker):
    model = checker.model
    head = model.geom("fork/tine_0").id
    handle = model.geom("fork/handle").id
    sl = model.geom("slice_proxy").id

    def collides(a, b):
        return bool(
            model.geom_contype[a] & model.geom_conaffinity[b]
            or model.geom_contype[b] & model.geom_conaffinity[a]
        )

    assert not collides(head, sl)
    assert collides(handle, sl)
    assert collides(head, model.geom("board").id)


def test_moving_the_slice_equals_building_the_scene_there(checker):
    """set_slice_xy edits the model in place; a scene built at that spot agrees."""
    from rotclone_sim.models.scenes import build_scene, compile_scene

    xy = (0.3, 0.25)
    checker.set_slice_xy(xy)
    fresh = planning_model()
    fresh.body_pos[fresh.body("board").id] = compile_scene(
        build_scene("ur5", xy, slice_kind="rigid")
    ).body_pos[fresh.body("board").id]
    data = mujoco.MjData(fresh)
    rng = np.random.default_rng(5)
    for q in rng.uniform(-np.pi, np.pi, (300, 6)):
        data.qpos[:6] = q
        mujoco.mj_kinematics(fresh, data)
        mujoco.mj_collision(fresh, data)
        assert (data.ncon > 0) == bool(checker.contacts(q))
