"""The fork rig's driver follows the take's orientation between its samples: the quaternion
path keeps one hemisphere (``transforms.continuous_signs``), so no step swings the fork."""

from __future__ import annotations

import importlib

import mujoco
import numpy as np
import pytest

from rotclone_sim.constants import SHIPPED_DEMOS
from rotclone_sim.models.fork import T_MOUNT_TIP
from rotclone_sim.transforms import continuous_signs, quat_wxyz, rotation_angle_between

rig = importlib.import_module("rotclone_sim.physics.rig")


def _random_path(n: int = 200, seed: int = 3) -> np.ndarray:
    """Unit quaternions (n, 4) of a smooth turn through w = 0, each with a random sign."""
    rng = np.random.default_rng(seed)
    angle = np.linspace(np.pi - 0.5, np.pi + 0.5, n)  # a half turn about a fixed axis
    axis = np.array([1.0, -1.0, 0.2]) / np.linalg.norm([1.0, -1.0, 0.2])
    q = np.column_stack([np.cos(angle / 2), np.sin(angle / 2)[:, None] * axis])
    return q * rng.choice([-1.0, 1.0], size=n)[:, None]


def test_continuous_signs_put_a_flipping_path_on_one_hemisphere():
    q = _random_path()
    signs = continuous_signs(q)
    assert set(np.unique(signs)) <= {-1.0, 1.0} and signs[0] == 1.0
    fixed = q * signs[:, None]
    assert np.all(np.sum(fixed[1:] * fixed[:-1], axis=1) > 0.99)


def test_flipping_each_against_its_unsigned_neighbour_leaves_breaks():
    """Negative control: model 6's rule (each flipped against the unflipped one before it)
    breaks wherever two flips follow each other."""
    q = _random_path()
    pairwise = q.copy()
    pairwise[1:] *= np.sign(np.sum(q[1:] * q[:-1], axis=1))[:, None]
    assert np.sum(np.sum(pairwise[1:] * pairwise[:-1], axis=1) < 0) > 10


def _fork_only_model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_string(
        '<mujoco><worldbody><body name="fork/" mocap="true"><geom size="0.01"/></body>'
        "</worldbody></mujoco>"
    )


@pytest.mark.parametrize("take", sorted(SHIPPED_DEMOS))
def test_the_driven_fork_stays_between_the_takes_samples(take):
    """At every 2 ms step of a shipped take the driven tip orientation lies within the turn
    between the two samples around it: no step leaves the path (model 6's pairwise signs
    swung the tines-down fork several degrees for 20 ms at 16-34 points of each take)."""
    t_path, poses, _ = rig._take_path(take)
    model = _fork_only_model()
    data = mujoco.MjData(model)
    drive = rig.TipDriver(model, data, t_path, poses[:, :3, 3], poses[:, :3, :3])
    R_tip_fork = np.linalg.inv(T_MOUNT_TIP)[:3, :3]
    worst = 0.0
    for t in np.arange(0.0, t_path[-1], 0.002) + rig.SETTLE_S:
        drive(t)
        R_fork = np.zeros(9)
        mujoco.mju_quat2Mat(R_fork, data.mocap_quat[0])
        R_tip = R_fork.reshape(3, 3) @ R_tip_fork.T
        k = np.searchsorted(t_path, t - rig.SETTLE_S, side="right")
        k = int(np.clip(k, 1, len(t_path) - 1))
        span = rotation_angle_between(poses[k - 1, :3, :3], poses[k, :3, :3])
        off = min(
            rotation_angle_between(R_tip, poses[k - 1, :3, :3]),
            rotation_angle_between(R_tip, poses[k, :3, :3]),
        )
        worst = max(worst, off - span)
    assert worst <= 1e-9


def test_the_shipped_takes_cross_the_half_turn():
    """What makes the control above bite: every shipped take's quaternions flip sign
    between samples (``quat_wxyz`` keeps w >= 0 near the tines-down half turn)."""
    for take in SHIPPED_DEMOS:
        _, poses, _ = rig._take_path(take)
        q = np.array([quat_wxyz(R) for R in poses[:, :3, :3]])
        assert np.any(np.sum(q[1:] * q[:-1], axis=1) < 0), take
