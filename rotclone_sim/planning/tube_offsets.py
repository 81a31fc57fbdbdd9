"""The tube's geometry: a waypoint's offset (dx, dy, dz [m] in the slice frame, a1, a2
[rad]: the tilt of the fork axis as a rotation vector a1 e1 + a2 e2), the tip poses it
gives, and the fixed lattice of offsets the tube DP samples.

e1 = normalise(z_world x fork axis) and e2 = fork axis x e1, so a tilt turns the fork axis
(the tip's z) and keeps the roll about it. The lattice (``LATTICE_M``, ``LATTICE_DEG``) has
its points on the five axes (one coordinate non-zero): a narrower tube's samples are a
subset of a wider one's.
"""

from __future__ import annotations

import math

import numpy as np

LATTICE_M = 0.002
"""Lattice spacing of the position offsets [m]."""
LATTICE_DEG = 2.5
"""Lattice spacing of the tilt offsets [deg]."""


def tilt_axes(T_slice_tip: np.ndarray) -> np.ndarray:
    """(..., 2, 3) the tilt axes e1, e2 of tip poses (..., 4, 4) (module docstring)."""
    f = T_slice_tip[..., :3, 2]
    e1 = np.cross(np.array([0.0, 0.0, 1.0]), f)
    norm = np.linalg.norm(e1, axis=-1, keepdims=True)
    e1 = np.where(norm > 1e-9, e1 / np.maximum(norm, 1e-12), np.array([1.0, 0.0, 0.0]))
    return np.stack([e1, np.cross(f, e1)], axis=-2)


def offset_poses(
    T_slice_tip: np.ndarray, offsets: np.ndarray, axes: np.ndarray | None = None
) -> np.ndarray:
    """Tip poses (..., 4, 4) moved by offsets (..., 5) (module docstring), slice frame;
    ``axes`` (..., 2, 3) the poses' ``tilt_axes``, when already computed."""
    if axes is None:
        axes = tilt_axes(T_slice_tip)
    rotvec = np.einsum("...k,...kj->...j", offsets[..., 3:], axes)
    from scipy.spatial.transform import Rotation  # here: a grid sweep never loads it

    R = Rotation.from_rotvec(rotvec.reshape(-1, 3)).as_matrix().reshape(*rotvec.shape, 3)
    out = np.broadcast_to(T_slice_tip, (*offsets.shape[:-1], 4, 4)).copy()
    out[..., :3, :3] = R @ T_slice_tip[..., :3, :3]
    out[..., :3, 3] += offsets[..., :3]
    return out


def star_lattice(eps_m: float, delta_deg: float) -> np.ndarray:
    """(S, 5) the lattice points with at most one non-zero coordinate inside the tube
    (eps_m [m], delta_deg [deg]): zero first, then per axis +-k spacings, k = 1, 2, ..."""
    rows = [np.zeros(5)]
    steps = (LATTICE_M,) * 3 + (math.radians(LATTICE_DEG),) * 2
    counts = (math.floor(eps_m / LATTICE_M + 1e-9),) * 3 + (
        math.floor(delta_deg / LATTICE_DEG + 1e-9),
    ) * 2
    for k in range(1, max(counts) + 1):
        for axis in range(5):
            if k <= counts[axis]:
                for sign in (1, -1):
                    row = np.zeros(5)
                    row[axis] = sign * k * steps[axis]
                    rows.append(row)
    return np.array(rows)
