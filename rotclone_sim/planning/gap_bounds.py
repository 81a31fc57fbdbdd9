"""Lower bounds on the distance of two convex geoms, from their support functions.

For two convex shapes A and B, symmetric about their centres c_A and c_B, and any unit
direction n, the gap

    g(n) = |n . (c_B - c_A)| - h_A(n) - h_B(n)

is a lower bound on their distance, where h(n) is the shape's support half-width along n:

- box of half-sizes s and axes R_k: sum_k |n . R_k| s_k;
- capsule of radius r and half-length l along u: |n . u| l + r;
- cylinder: |n . u| l + r sqrt(1 - (n . u)^2);
- sphere: r; ellipsoid: sqrt(sum_k (s_k n . R_k)^2);
- mesh: the box of its ``geom_aabb``, which holds the convex hull MuJoCo collides;
- plane, height field, SDF: infinite (never proven: MuJoCo decides).

``lower_bound`` tries, in order, the world axes (the geoms' bounding boxes), the closest
points of the two geoms' axis segments (the exact distance of two capsules), the centres,
each geom's own axes (box faces, cylinder caps) and their cross products (box edges).
The geoms are given posed: world centres ``pos`` (G, 3), axes ``mat`` (G, 3, 3) (columns)
and bounding boxes ``box`` (G, 3, 2), with shape codes ``shape`` (G,) and sizes ``size``
(G, 3) [m].
"""

from __future__ import annotations

import math

import mujoco
import numba
import numpy as np

BOX, CAPSULE, CYLINDER, SPHERE, ELLIPSOID, UNBOUNDED = 0, 1, 2, 3, 4, 5
"""Shape codes of the kernel (a mesh is its bounding box)."""
SHAPE_OF = {
    mujoco.mjtGeom.mjGEOM_BOX: BOX,
    mujoco.mjtGeom.mjGEOM_MESH: BOX,
    mujoco.mjtGeom.mjGEOM_CAPSULE: CAPSULE,
    mujoco.mjtGeom.mjGEOM_CYLINDER: CYLINDER,
    mujoco.mjtGeom.mjGEOM_SPHERE: SPHERE,
    mujoco.mjtGeom.mjGEOM_ELLIPSOID: ELLIPSOID,
}


@numba.njit(cache=True, inline="always")
def support(shape, size, mat, g, nx, ny, nz):
    """Half-width [m] of geom g (sizes ``size[g]``, axes the columns of ``mat[g]``) along
    the unit direction (nx, ny, nz)."""
    a0 = abs(nx * mat[g, 0, 0] + ny * mat[g, 1, 0] + nz * mat[g, 2, 0])
    a1 = abs(nx * mat[g, 0, 1] + ny * mat[g, 1, 1] + nz * mat[g, 2, 1])
    a2 = abs(nx * mat[g, 0, 2] + ny * mat[g, 1, 2] + nz * mat[g, 2, 2])
    kind = shape[g]
    if kind == BOX:
        return a0 * size[g, 0] + a1 * size[g, 1] + a2 * size[g, 2]
    if kind == CAPSULE:
        return a2 * size[g, 1] + size[g, 0]
    if kind == CYLINDER:
        return a2 * size[g, 1] + size[g, 0] * math.sqrt(max(0.0, 1.0 - a2 * a2))
    if kind == SPHERE:
        return size[g, 0]
    if kind == ELLIPSOID:
        return math.sqrt((a0 * size[g, 0]) ** 2 + (a1 * size[g, 1]) ** 2 + (a2 * size[g, 2]) ** 2)
    return np.inf


@numba.njit(cache=True, inline="always")
def gap(shape, size, pos, mat, a, b, nx, ny, nz):
    """Lower bound [m] on the distance of geoms a and b from direction (nx, ny, nz), any
    length (-inf for a zero direction)."""
    norm = math.sqrt(nx * nx + ny * ny + nz * nz)
    if norm < 1e-12:
        return -np.inf
    nx, ny, nz = nx / norm, ny / norm, nz / norm
    dx, dy, dz = pos[b, 0] - pos[a, 0], pos[b, 1] - pos[a, 1], pos[b, 2] - pos[a, 2]
    apart = abs(nx * dx + ny * dy + nz * dz)
    half_a = support(shape, size, mat, a, nx, ny, nz)
    return apart - half_a - support(shape, size, mat, b, nx, ny, nz)


@numba.njit(cache=True)
def closest_direction(pos, mat, a, la, b, lb):
    """From the closest point of segment a (centre ``pos[a]``, half-length ``la`` [m] along
    ``mat[a]``'s z axis) to that of segment b: a vector (3 floats); a zero half-length is
    the centre point."""
    d1x, d1y, d1z = la * mat[a, 0, 2], la * mat[a, 1, 2], la * mat[a, 2, 2]
    d2x, d2y, d2z = lb * mat[b, 0, 2], lb * mat[b, 1, 2], lb * mat[b, 2, 2]
    rx, ry, rz = pos[a, 0] - pos[b, 0], pos[a, 1] - pos[b, 1], pos[a, 2] - pos[b, 2]
    aa, ee = d1x * d1x + d1y * d1y + d1z * d1z, d2x * d2x + d2y * d2y + d2z * d2z
    bb = d1x * d2x + d1y * d2y + d1z * d2z
    cc, ff = d1x * rx + d1y * ry + d1z * rz, d2x * rx + d2y * ry + d2z * rz
    s = 0.0
    if aa > 0.0 and ee > 0.0 and aa * ee - bb * bb > 1e-12 * aa * ee:
        s = min(1.0, max(-1.0, (bb * ff - cc * ee) / (aa * ee - bb * bb)))
    elif aa > 0.0 and ee == 0.0:
        s = min(1.0, max(-1.0, -cc / aa))
    t = (bb * s + ff) / ee if ee > 0.0 else 0.0
    if t < -1.0 or t > 1.0:
        t = min(1.0, max(-1.0, t))
        s = min(1.0, max(-1.0, (bb * t - cc) / aa)) if aa > 0.0 else 0.0
    return (
        t * d2x - s * d1x - rx,
        t * d2y - s * d1y - ry,
        t * d2z - s * d1z - rz,
    )


@numba.njit(cache=True, inline="always")
def box_gap(box, a, b):
    """The gap [m] of the world bounding boxes (``box`` (G, 3, 2)) of geoms a and b along
    the world axis that separates them most."""
    best = -np.inf
    for i in range(3):
        best = max(best, box[b, i, 0] - box[a, i, 1], box[a, i, 0] - box[b, i, 1])
    return best


@numba.njit(cache=True)
def lower_bound(shape, size, pos, mat, box, a, b, enough):
    """The largest gap [m] of geoms a and b over the tried directions: the world axes
    (their bounding boxes ``box``), their axis segments' closest points, their centres,
    their own axes and the cross products of those (the module docstring); it stops
    once a gap exceeds ``enough`` [m]."""
    best = box_gap(box, a, b)
    if best > enough:
        return best
    la = size[a, 1] if shape[a] == CAPSULE or shape[a] == CYLINDER else 0.0
    lb = size[b, 1] if shape[b] == CAPSULE or shape[b] == CYLINDER else 0.0
    if la > 0.0 or lb > 0.0:
        nx, ny, nz = closest_direction(pos, mat, a, la, b, lb)
        best = max(best, gap(shape, size, pos, mat, a, b, nx, ny, nz))
        if best > enough:
            return best
    dx, dy, dz = pos[b, 0] - pos[a, 0], pos[b, 1] - pos[a, 1], pos[b, 2] - pos[a, 2]
    best = max(best, gap(shape, size, pos, mat, a, b, dx, dy, dz))
    box_a, box_b = shape[a] == BOX, shape[b] == BOX  # three axes each; else the z axis
    for i in range(3):
        if best > enough:
            return best
        for g in (a, b):
            if shape[g] == BOX or i == 2:
                nx, ny, nz = mat[g, 0, i], mat[g, 1, i], mat[g, 2, i]
                best = max(best, gap(shape, size, pos, mat, a, b, nx, ny, nz))
    for i in range(3):
        for j in range(3):
            if best > enough:
                return best
            if (box_a or i == 2) and (box_b or j == 2):
                ux, uy, uz = mat[a, 0, i], mat[a, 1, i], mat[a, 2, i]
                vx, vy, vz = mat[b, 0, j], mat[b, 1, j], mat[b, 2, j]
                nx, ny, nz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
                best = max(best, gap(shape, size, pos, mat, a, b, nx, ny, nz))
    return best
