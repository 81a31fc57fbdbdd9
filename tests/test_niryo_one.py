"""The Niryo One model: MJCF against the numpy chain, both against the URDF table; IK."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from rotclone_sim.errors import DemoError
from rotclone_sim.kinematics import niryo_one as nk
from rotclone_sim.models.robots import NIRYO_ONE
from rotclone_sim.transforms import make_transform, rot_x, rot_y, rot_z, rotation_angle_between

LOWER, UPPER = NIRYO_ONE.lower, NIRYO_ONE.upper
H = np.sqrt(0.5)
# reference/facts.md, Niryo One table: origin xyz and MJCF quaternion (w x y z) per joint,
# then the fixed tool frame. Composed here a second time, independently of rpy_matrix.
FACTS_CHAIN = [
    ((0, 0, 0.103), (1, 0, 0, 0)),
    ((0, 0, 0.080), (0.5, 0.5, -0.5, 0.5)),
    ((0.210, 0, 0), (H, 0, 0, -H)),
    ((0.0415, 0.030, 0), (H, 0, H, 0)),
    ((0, 0, 0.180), (H, 0, -H, 0)),
    ((0.0164, -0.0055, 0), (H, 0, H, 0)),
]
FACTS_TOOL = ((0, 0, 0.0073), (0.5, -0.5, -0.5, -0.5))


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(NIRYO_ONE.mjcf_path))


def _quat_matrix(wxyz) -> np.ndarray:
    w, x, y, z = wxyz
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _facts_flange(q: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    for (p, quat), qi in zip(FACTS_CHAIN, q, strict=True):
        T = (
            T
            @ make_transform(_quat_matrix(quat), np.asarray(p))
            @ make_transform(rot_z(qi), np.zeros(3))
        )
    p, quat = FACTS_TOOL
    return T @ make_transform(_quat_matrix(quat), np.asarray(p))


def _random_q(rng: np.random.Generator, n: int, shrink: float = 0.0) -> np.ndarray:
    span = UPPER - LOWER
    return rng.uniform(LOWER + shrink * span, UPPER - shrink * span, size=(n, 6))


def test_model_matches_registry(model: mujoco.MjModel) -> None:
    names = [model.joint(i).name for i in range(model.njnt)]
    assert tuple(names) == NIRYO_ONE.joint_names
    np.testing.assert_array_equal(model.jnt_range[:, 0], LOWER)
    np.testing.assert_array_equal(model.jnt_range[:, 1], UPPER)
    np.testing.assert_array_equal(model.actuator_ctrlrange, model.jnt_range)
    bodies = [model.body(i).name for i in range(1, model.nbody)]
    assert bodies == [
        "base_link",
        "shoulder_link",
        "arm_link",
        "elbow_link",
        "forearm_link",
        "wrist_link",
        "hand_link",
    ]


def test_flange_site_matches_numpy_fk(model: mujoco.MjModel) -> None:
    data = mujoco.MjData(model)
    site = model.site("flange").id
    Q = _random_q(np.random.default_rng(0), 200)
    T = nk.flange_pose(Q)
    for q, T_ref in zip(Q, T, strict=True):
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        assert np.linalg.norm(data.site_xpos[site] - T_ref[:3, 3]) < 1e-9
        R = data.site_xmat[site].reshape(3, 3)
        assert rotation_angle_between(R, T_ref[:3, :3]) < 1e-9


def test_numpy_fk_matches_facts_table() -> None:
    Q = _random_q(np.random.default_rng(1), 20)
    for q in Q:
        np.testing.assert_allclose(nk.flange_pose(q), _facts_flange(q), atol=1e-12)


def test_numpy_fk_hand_computed_cases() -> None:
    # Zero: offsets add up along x (0.0415 + 0.180 + 0.0164 + 0.0073) and z
    # (0.103 + 0.080 + 0.210 + 0.030 - 0.0055); the tool frame is the base frame turned by 0.
    np.testing.assert_allclose(
        nk.flange_pose(np.zeros(6)),
        make_transform(np.eye(3), np.array([0.2452, 0, 0.4175])),
        atol=1e-12,
    )
    # joint_2 = -pi/2 lays the arm forward: everything above joint_2 (at z = 0.183) turns by
    # +pi/2 about world y, so (x, z - 0.183) -> (z - 0.183, -x).
    q = np.array([0, -np.pi / 2, 0, 0, 0, 0])
    expected = make_transform(rot_y(np.pi / 2), np.array([0.4175 - 0.183, 0, 0.183 - 0.2452]))
    np.testing.assert_allclose(nk.flange_pose(q), expected, atol=1e-12)
    # joint_1 then turns all of it about z.
    q[0] = np.pi / 2
    np.testing.assert_allclose(
        nk.flange_pose(q), make_transform(rot_z(np.pi / 2), np.zeros(3)) @ expected, atol=1e-12
    )
    # joint_4 rolls about the forearm axis (world x through z = 0.423): the flange, 5.5 mm
    # below that axis, circles it; joint_6 then rolls about the flange normal (its x).
    a, b = 0.7, -1.1
    T = nk.flange_pose(np.array([0, 0, 0, a, 0, b]))
    np.testing.assert_allclose(
        T[:3, 3], [0.2452, 0.0055 * np.sin(a), 0.423 - 0.0055 * np.cos(a)], atol=1e-12
    )
    np.testing.assert_allclose(T[:3, :3], rot_x(a + b), atol=1e-12)


def test_tip_jacobian_matches_finite_differences() -> None:
    h = 1e-6
    for q in _random_q(np.random.default_rng(2), 5, shrink=0.05):
        T, J = nk.tip_jacobian(q)
        J_fd = np.stack([nk.pose_error(nk.tip_pose(q + h * e), T) / h for e in np.eye(6)], 1)
        np.testing.assert_allclose(J, J_fd, atol=1e-5)


def test_noisy_controls_step_without_warnings(model: mujoco.MjModel) -> None:
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    rng = np.random.default_rng(3)
    lo, hi = model.actuator_ctrlrange.T
    for _ in range(round(1.0 / model.opt.timestep)):
        data.ctrl[:] = np.clip(model.key("home").ctrl + rng.normal(0, 0.5, 6), lo, hi)
        mujoco.mj_step(model, data)
    assert [w.number for w in data.warning] == [0] * len(data.warning)
    assert np.all(np.isfinite(data.qpos))


def test_home_is_inside_limits_without_contacts(model: mujoco.MjModel) -> None:
    data = mujoco.MjData(model)
    key = model.key("home")
    assert np.all((key.qpos > LOWER) & (key.qpos < UPPER))
    np.testing.assert_array_equal(key.ctrl, key.qpos)
    mujoco.mj_resetDataKeyframe(model, data, key.id)
    mujoco.mj_forward(model, data)
    assert data.ncon == 0


def test_actuators_hold_home(model: mujoco.MjModel) -> None:
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    for _ in range(500):
        mujoco.mj_step(model, data)
    assert np.abs(data.qpos - model.key("home").qpos).max() < 0.01


def test_ik_round_trip_on_a_continuous_path() -> None:
    rng = np.random.default_rng(4)
    for _ in range(3):
        q_a, q_b = _random_q(rng, 2, shrink=0.15)
        s = np.linspace(0, 1, 60)[:, None]
        path = q_a + (q_b - q_a) * (3 * s**2 - 2 * s**3)
        targets = nk.tip_pose(path)
        q = nk.solve_tip_ik(targets, q_a + 0.02)
        T = nk.tip_pose(q)
        assert np.abs(T[:, :3, 3] - targets[:, :3, 3]).max() < 1e-6
        assert rotation_angle_between(T[:, :3, :3], targets[:, :3, :3]).max() < 1e-5
        np.testing.assert_allclose(q, path, atol=1e-5)


def test_ik_raises_demo_error_out_of_reach() -> None:
    target = nk.tip_pose(np.zeros(6))
    target[:3, 3] += [1.0, 0, 0]
    with pytest.raises(DemoError, match="waypoint 0"):
        nk.solve_tip_ik(target[None], np.zeros(6))
