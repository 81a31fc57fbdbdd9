"""Niryo One kinematics: forward kinematics of the URDF chain and numerical tip IK.

The chain is composed from the ``niryo_one_description`` URDF figures (reference/facts.md):
each joint frame is the parent frame moved by the joint origin ``xyz`` and turned by its
``rpy`` (R = Rz(yaw) Ry(pitch) Rx(roll)); the joint then rotates about its own z. The fixed
tool frame is the ``flange`` site of ``scenes/niryo_one.xml``: its +x is the flange normal.
The base frame is the world frame of that file. The wrist is not spherical, so the IK is
numerical (damped least squares on the analytic geometric Jacobian).
"""

from __future__ import annotations

import numpy as np

from rotclone_sim.errors import DemoError
from rotclone_sim.models.robots import NIRYO_ONE
from rotclone_sim.transforms import make_transform, rot_x, rot_y, rot_z

_HALF_PI = np.pi / 2

JOINT_ORIGINS = np.array(
    [
        [0.0, 0.0, 0.103],
        [0.0, 0.0, 0.080],
        [0.210, 0.0, 0.0],
        [0.0415, 0.030, 0.0],
        [0.0, 0.0, 0.180],
        [0.0164, -0.0055, 0.0],
    ]
)
"""(6, 3) joint origins in the parent joint frame [m] (URDF ``origin xyz``)."""
JOINT_RPY = np.array(
    [
        [0.0, 0.0, 0.0],
        [_HALF_PI, -_HALF_PI, 0.0],
        [0.0, 0.0, -_HALF_PI],
        [0.0, _HALF_PI, 0.0],
        [0.0, -_HALF_PI, 0.0],
        [0.0, _HALF_PI, 0.0],
    ]
)
"""(6, 3) joint origin roll, pitch, yaw [rad] (URDF ``origin rpy``)."""
TOOL_ORIGIN = np.array([0.0, 0.0, 0.0073])
"""Flange (URDF tool frame) origin in the hand frame [m]."""
TOOL_RPY = np.array([-_HALF_PI, -_HALF_PI, 0.0])
"""Flange orientation in the hand frame, roll, pitch, yaw [rad]."""


def rpy_matrix(rpy: np.ndarray) -> np.ndarray:
    """URDF rotation Rz(yaw) @ Ry(pitch) @ Rx(roll) of rpy (3,) [rad]; returns (3, 3)."""
    roll, pitch, yaw = rpy
    return rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)


_T_PARENT_JOINT = np.stack(
    [make_transform(rpy_matrix(r), p) for p, r in zip(JOINT_ORIGINS, JOINT_RPY, strict=True)]
)
"""(6, 4, 4) fixed pose of each joint frame (at zero angle) in its parent frame."""
_T_HAND_FLANGE = make_transform(rpy_matrix(TOOL_RPY), TOOL_ORIGIN)
"""(4, 4) pose of the flange in the hand (joint_6) frame."""


def joint_frames(q: np.ndarray) -> np.ndarray:
    """Poses of the six joint frames and the flange in the base frame.

    Args:
        q: (..., 6) joint angles [rad].

    Returns:
        (..., 7, 4, 4): frames of joint_1 .. joint_6 (each turned by its angle), then the
        flange.
    """
    q = np.asarray(q, dtype=float)
    rz = make_transform(rot_z(q), np.zeros((*q.shape, 3)))
    frames = []
    T = np.broadcast_to(np.eye(4), (*q.shape[:-1], 4, 4))
    for i in range(6):
        T = T @ _T_PARENT_JOINT[i] @ rz[..., i, :, :]
        frames.append(T)
    frames.append(T @ _T_HAND_FLANGE)
    return np.stack(frames, axis=-3)


def flange_pose(q: np.ndarray) -> np.ndarray:
    """Pose of the ``flange`` frame in the base frame.

    Args:
        q: (..., 6) joint angles [rad].

    Returns:
        (..., 4, 4) T_base_flange.
    """
    return joint_frames(q)[..., 6, :, :]


def tip_pose(q: np.ndarray) -> np.ndarray:
    """Pose of the fork tip frame in the base frame, (..., 4, 4), for q (..., 6) [rad]."""
    return flange_pose(q) @ NIRYO_ONE.T_flange_tip


def tip_jacobian(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Fork tip pose and its geometric Jacobian at one configuration.

    Args:
        q: (6,) joint angles [rad].

    Returns:
        T_base_tip (4, 4) and J (6, 6): rows 0-2 the tip's linear velocity [m/rad], rows
        3-5 its angular velocity [rad/rad], both in the base frame.
    """
    frames = joint_frames(q)
    T_tip = frames[6] @ NIRYO_ONE.T_flange_tip
    axes = frames[:6, :3, 2]
    origins = frames[:6, :3, 3]
    J = np.concatenate([np.cross(axes, T_tip[:3, 3] - origins).T, axes.T])
    return T_tip, J


def rotation_log(R: np.ndarray) -> np.ndarray:
    """Rotation vector (3,) [rad] of a rotation matrix R (3, 3) (log map, angle < pi)."""
    skew = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / 2.0
    sin = np.linalg.norm(skew)
    cos = (np.trace(R) - 1.0) / 2.0
    angle = np.arctan2(sin, cos)
    if sin < 1e-12:
        return skew  # angle ~ 0: the skew part is the rotation vector to first order
    return skew * (angle / sin)


def pose_error(T_target: np.ndarray, T: np.ndarray) -> np.ndarray:
    """Twist (6,) from T to T_target: position error [m], then rotation vector [rad].

    Both in the base frame; poses (4, 4).
    """
    dp = T_target[:3, 3] - T[:3, 3]
    dw = rotation_log(T_target[:3, :3] @ T[:3, :3].T)
    return np.concatenate([dp, dw])


def solve_tip_ik(
    T_base_tip_targets: np.ndarray,
    q_init: np.ndarray,
    pos_tol: float = 1e-10,
    rot_tol: float = 1e-10,
    damping: float = 1e-4,
    max_step: float = 0.2,
    max_iterations: int = 200,
) -> np.ndarray:
    """Continuous IK of the fork tip along a sequence of poses.

    Each waypoint starts from the previous solution (the first from ``q_init``) and is
    iterated with damped least squares, ``dq = J^T (J J^T + damping^2 I)^-1 e``, steps
    clipped to ``max_step`` and angles clipped to the joint limits, until the position
    error is below ``pos_tol`` and the rotation error below ``rot_tol``.

    Args:
        T_base_tip_targets: (T, 4, 4) fork tip poses in the Niryo base frame.
        q_init: (6,) start configuration [rad], within the joint limits.
        pos_tol: position tolerance [m].
        rot_tol: rotation tolerance [rad].
        damping: damping factor lambda of the least squares [m].
        max_step: largest joint step of one iteration [rad].
        max_iterations: iterations allowed per waypoint.

    Returns:
        (T, 6) joint angles [rad].

    Raises:
        DemoError: a waypoint is not reached within the limits and the iteration budget.
    """
    targets = np.asarray(T_base_tip_targets, dtype=float)
    lower, upper = NIRYO_ONE.lower, NIRYO_ONE.upper
    q = np.clip(np.asarray(q_init, dtype=float).copy(), lower, upper)
    out = np.empty((len(targets), 6))
    for k, T_target in enumerate(targets):
        for _ in range(max_iterations):
            T, J = tip_jacobian(q)
            e = pose_error(T_target, T)
            if np.linalg.norm(e[:3]) < pos_tol and np.linalg.norm(e[3:]) < rot_tol:
                break
            dq = J.T @ np.linalg.solve(J @ J.T + damping**2 * np.eye(6), e)
            dq *= min(1.0, max_step / np.max(np.abs(dq)))
            q = np.clip(q + dq, lower, upper)
        else:
            raise DemoError(
                f"Niryo One IK: waypoint {k} of {len(targets)} not reached (position "
                f"error {np.linalg.norm(e[:3]):.2e} m, rotation error "
                f"{np.linalg.norm(e[3:]):.2e} rad, at q = {np.round(q, 4).tolist()}); move "
                "the slice closer to the arm or start from a configuration nearer the path"
            )
        out[k] = q
    return out
