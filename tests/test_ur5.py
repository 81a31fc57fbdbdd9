"""The UR5 model against an independent DH product, its limits, keyframe and actuators."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from rotclone_sim.kinematics.ur5_dh import dh_transform
from rotclone_sim.models.robots import UR5
from rotclone_sim.transforms import rotation_angle_between


def _dh_product_written_out(q: np.ndarray) -> np.ndarray:
    """0T6 from the facts.md DH table, multiplied link by link (independent of ur5_dh)."""
    d = [0.089159, 0, 0, 0.10915, 0.09465, 0.0823]
    a = [0, -0.425, -0.39225, 0, 0, 0]
    alpha = [np.pi / 2, 0, 0, np.pi / 2, -np.pi / 2, 0]
    T = np.eye(4)
    for i in range(6):
        ct, st, ca, sa = np.cos(q[i]), np.sin(q[i]), np.cos(alpha[i]), np.sin(alpha[i])
        T = T @ np.array(
            [
                [ct, -st * ca, st * sa, a[i] * ct],
                [st, ct * ca, -ct * sa, a[i] * st],
                [0, sa, ca, d[i]],
                [0, 0, 0, 1],
            ]
        )
    return T


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(UR5.mjcf_path))


def test_joint_names_and_limits(model):
    names = tuple(model.joint(i).name for i in range(model.njnt))
    assert names == UR5.joint_names
    np.testing.assert_allclose(model.jnt_range[:, 0], UR5.lower)
    np.testing.assert_allclose(model.jnt_range[:, 1], UR5.upper)


def test_flange_equals_dh_product_at_200_configurations(model):
    data = mujoco.MjData(model)
    site = model.site("flange").id
    rng = np.random.default_rng(7)
    pos_err, rot_err = [], []
    for _ in range(200):
        q = rng.uniform(UR5.lower, UR5.upper)
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        T = _dh_product_written_out(q)
        pos_err.append(np.abs(data.site_xpos[site] - T[:3, 3]).max())
        rot_err.append(rotation_angle_between(data.site_xmat[site].reshape(3, 3), T[:3, :3]))
    assert max(pos_err) < 1e-9
    assert max(rot_err) < 1e-9


def test_library_dh_matches_written_out_product():
    from rotclone_sim.kinematics.ur5_dh import forward

    q = np.random.default_rng(3).uniform(-np.pi, np.pi, (50, 6))
    np.testing.assert_allclose(forward(q), [_dh_product_written_out(x) for x in q], atol=1e-12)
    assert dh_transform(np.zeros(2), 0.1, 0.2, 0.3).shape == (2, 4, 4)


def test_masses_from_facts(model):
    masses = {model.body(i).name: model.body_mass[i] for i in range(model.nbody)}
    assert masses["upper_arm_link"] == pytest.approx(8.393)
    assert masses["forearm_link"] == pytest.approx(2.275)
    assert masses["wrist_3_link"] == pytest.approx(0.1879)


def test_home_has_no_contacts(model):
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    assert data.ncon == 0


def test_position_actuators_track_a_moving_target(model):
    """A 0.5 rad, 0.5 Hz sine on every joint about home (up to 0.8 rad/s), commanded with
    velocity feedforward: the tracking error stays below 0.01 rad (about 0.005 measured)."""
    from rotclone_sim.physics.servo import feedforward_ctrl

    data = mujoco.MjData(model)
    home = model.key("home").qpos.copy()
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    errors = []
    while data.time < 3.0:
        target = home + 0.5 * np.sin(np.pi * data.time) * np.ones(6)
        data.ctrl[:] = feedforward_ctrl(
            model, target, 0.5 * np.pi * np.cos(np.pi * data.time) * np.ones(6)
        )
        mujoco.mj_step(model, data)
        if data.time > 0.5:
            errors.append(np.abs(data.qpos - target).max())
    assert max(errors) < 0.01
    assert not np.any(data.warning.number)
