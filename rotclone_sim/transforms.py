"""Rigid transforms as 4x4 numpy arrays; rotations about the principal axes.

Frames are named in variables as ``T_a_b``: the pose of frame b expressed in frame a,
so ``T_a_c = T_a_b @ T_b_c``. Arrays may carry leading batch dimensions: ``(..., 4, 4)``.
"""

from __future__ import annotations

import numpy as np


def rot_x(angle: float | np.ndarray) -> np.ndarray:
    """Rotation about x by ``angle`` [rad]; returns (..., 3, 3)."""
    c, s = np.cos(angle), np.sin(angle)
    o, z = np.ones_like(c), np.zeros_like(c)
    return np.stack([o, z, z, z, c, -s, z, s, c], axis=-1).reshape(*np.shape(c), 3, 3)


def rot_y(angle: float | np.ndarray) -> np.ndarray:
    """Rotation about y by ``angle`` [rad]; returns (..., 3, 3)."""
    c, s = np.cos(angle), np.sin(angle)
    o, z = np.ones_like(c), np.zeros_like(c)
    return np.stack([c, z, s, z, o, z, -s, z, c], axis=-1).reshape(*np.shape(c), 3, 3)


def rot_z(angle: float | np.ndarray) -> np.ndarray:
    """Rotation about z by ``angle`` [rad]; returns (..., 3, 3)."""
    c, s = np.cos(angle), np.sin(angle)
    o, z = np.ones_like(c), np.zeros_like(c)
    return np.stack([c, -s, z, s, c, z, z, z, o], axis=-1).reshape(*np.shape(c), 3, 3)


def make_transform(rotation: np.ndarray, translation: np.ndarray) -> np.ndarray:
    """Homogeneous transform from rotation (..., 3, 3) and translation (..., 3) [m]."""
    rotation = np.asarray(rotation, dtype=float)
    translation = np.asarray(translation, dtype=float)
    shape = np.broadcast_shapes(rotation.shape[:-2], translation.shape[:-1])
    T = np.zeros((*shape, 4, 4))
    T[..., :3, :3] = rotation
    T[..., :3, 3] = translation
    T[..., 3, 3] = 1.0
    return T


def invert(T: np.ndarray) -> np.ndarray:
    """Inverse of rigid transforms (..., 4, 4)."""
    R = T[..., :3, :3]
    Rt = np.swapaxes(R, -1, -2)
    return make_transform(Rt, -np.einsum("...ij,...j->...i", Rt, T[..., :3, 3]))


def rotation_angle_between(Ra: np.ndarray, Rb: np.ndarray) -> np.ndarray:
    """Geodesic angle [rad] between rotations (..., 3, 3); returns (...)."""
    cos = (np.einsum("...ij,...ij->...", Ra, Rb) - 1.0) / 2.0
    # arccos is ill-conditioned near 0: use the skew part for small angles.
    R = np.einsum("...ji,...jk->...ik", Ra, Rb)
    skew = np.stack(
        [R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]],
        axis=-1,
    )
    sin = np.linalg.norm(skew, axis=-1) / 2.0
    return np.arctan2(sin, np.clip(cos, -1.0, 1.0))


def quat_wxyz(R: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of a single rotation matrix (3, 3), w >= 0."""
    import mujoco

    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(R, dtype=float).ravel())
    return q if q[0] >= 0 else -q


def continuous_signs(quats: np.ndarray) -> np.ndarray:
    """Signs (T,) that put a sequence of unit quaternions (T, 4) on one path: each signed
    quaternion on the same hemisphere as the signed one before it, the first kept. (Flipping
    each against its unsigned neighbour breaks where two flips follow each other: about a
    half turn, w ~ 0, ``quat_wxyz`` flips on rounding alone.)"""
    flips = np.sign(np.sum(quats[1:] * quats[:-1], axis=1))
    flips[flips == 0] = 1.0
    return np.concatenate([[1.0], np.cumprod(flips)])
