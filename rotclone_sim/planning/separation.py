"""Samples of an executed path at which no pair of geoms can touch, proven without MuJoCo.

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

A pair is proven apart at a sample where some tried direction gives a gap above
``max(margin_A, margin_B) + SEPARATION_SLACK``: first the world axes (the geoms' bounding
boxes, one per geom and sample), then the closest points of the two geoms' axis segments
(the exact distance of two capsules), the centres, each geom's own axes (box faces,
cylinder caps) and their cross products (box edges). A sample is proven free where every
collidable pair is; the others go to MuJoCo's contacts, which decide every reported
collision. The geoms' poses come from the arm's hinge chain here (the same rule as
``mj_kinematics``: tests/test_separation.py compares them).
"""

from __future__ import annotations

import math

import mujoco
import numba
import numpy as np

SEPARATION_SLACK = 1e-5
"""[m] a proven pair's gap exceeds its contact margin by more than this: 10x MuJoCo's
convex-collider tolerance (``opt.ccd_tolerance``, 1e-6 m); the poses here agree with
``mj_kinematics`` to 4e-14 m and the gaps exceed ``mj_geomDistance`` by at most 1e-12 m
(rounding), both measured (tests/test_separation.py)."""

BOX, CAPSULE, CYLINDER, SPHERE, ELLIPSOID, UNBOUNDED = 0, 1, 2, 3, 4, 5
"""Shape codes of the kernel (a mesh is its bounding box)."""
_SHAPE_OF = {
    mujoco.mjtGeom.mjGEOM_BOX: BOX,
    mujoco.mjtGeom.mjGEOM_MESH: BOX,
    mujoco.mjtGeom.mjGEOM_CAPSULE: CAPSULE,
    mujoco.mjtGeom.mjGEOM_CYLINDER: CYLINDER,
    mujoco.mjtGeom.mjGEOM_SPHERE: SPHERE,
    mujoco.mjtGeom.mjGEOM_ELLIPSOID: ELLIPSOID,
}


class SeparationProof:
    """Proves samples of arm paths free of contact for the collidable ``pairs`` of a model.

    Args:
        model: the planning model; its body positions are read at every call (a moved
            board is seen), the rest here.
        qadr: (n,) qpos address of each path column; every joint moving a geom of
            ``pairs`` must be one of them, a hinge, one a body.
        pairs: (P, 2) geom ids that MuJoCo may report in contact.
    """

    def __init__(self, model: mujoco.MjModel, qadr: np.ndarray, pairs: np.ndarray):
        self.model = model
        self.geoms, local = np.unique(pairs, return_inverse=True)
        """(G,) geom ids of the pairs; ``_pairs`` (P, 2) indexes them."""
        self._pairs = local.reshape(pairs.shape).astype(np.int64)
        self._body_column = np.full(model.nbody, -1, dtype=np.int64)
        column_of = {int(a): k for k, a in enumerate(qadr)}
        for j in range(model.njnt):
            body, adr = model.jnt_bodyid[j], int(model.jnt_qposadr[j])
            if model.jnt_type[j] != mujoco.mjtJoint.mjJNT_HINGE or adr not in column_of:
                raise ValueError(f"SeparationProof: joint {j} is not a hinge of the path")
            if self._body_column[body] >= 0:
                raise ValueError(f"SeparationProof: body {body} has two joints")
            self._body_column[body] = column_of[adr]
        types = model.geom_type[self.geoms]
        shape = np.array([_SHAPE_OF.get(mujoco.mjtGeom(t), UNBOUNDED) for t in types])
        mesh = (types == mujoco.mjtGeom.mjGEOM_MESH)[:, None]
        aabb = model.geom_aabb[self.geoms]  # (G, 6) centre and half-sizes, geom frame
        geom_mat = _matrices(model.geom_quat[self.geoms])
        centre = model.geom_pos[self.geoms] + np.where(
            mesh, np.einsum("gij,gj->gi", geom_mat, aabb[:, :3]), 0.0
        )
        moved = self._body_column >= 0
        for b in range(1, model.nbody):  # parents come first
            moved[b] |= moved[model.body_parentid[b]]
        body = model.geom_bodyid[self.geoms]
        self._shapes = (
            body, centre, geom_mat, shape.astype(np.int64),
            np.where(mesh, aabb[:, 3:], model.geom_size[self.geoms]), moved[body],
        )  # fmt: skip
        """The geoms as the kernels read them: body, centre (G, 3) and axes (G, 3, 3) in
        the body frame, shape code, sizes (G, 3) [m], whether the arm moves it."""
        self._body_mat = _matrices(model.body_quat)
        margin = model.geom_margin[self.geoms]
        self._threshold = margin[self._pairs].max(axis=1) + SEPARATION_SLACK
        joint = np.maximum(model.body_jntadr, 0)  # bodies without a joint: column -1
        self._joint_pos, self._joint_axis = model.jnt_pos[joint], model.jnt_axis[joint]
        self._joint_ref = model.qpos0[model.jnt_qposadr[joint]]

    def unproven(self, path: np.ndarray, skip: np.ndarray) -> np.ndarray:
        """Increasing indices of the samples of ``path`` (S, n) [rad] not proven free,
        leaving out those where the boolean mask ``skip`` (S,) is set."""
        out = np.empty(len(path), dtype=np.int64)
        count = _unproven_samples(
            np.ascontiguousarray(path, dtype=float), skip, self._chain(), self._shapes,
            self._pairs, self._threshold, out,
        )  # fmt: skip
        return out[:count]

    def gaps(self, q: np.ndarray) -> np.ndarray:
        """(P,) the best lower bound [m] found on each pair's distance at one
        configuration q (n,) [rad], every direction tried (negative: no proof)."""
        out = np.empty(len(self._pairs))
        _pair_gaps(np.asarray(q, dtype=float), self._chain(), self._shapes, self._pairs, out)
        return out

    def geom_poses(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World centres (G, 3) [m] and axes (G, 3, 3) (columns) of the pairs' geoms
        (``geoms``, in that order) at one configuration q (n,) [rad]."""
        pos, mat = np.empty((len(self.geoms), 3)), np.empty((len(self.geoms), 3, 3))
        box = np.empty((len(self.geoms), 3, 2))
        _pose(np.asarray(q, dtype=float), self._chain(), self._shapes, True, pos, mat, box)
        return pos, mat

    def _chain(self) -> tuple:
        """The arm's hinge chain as the kernels read it; body positions from the model
        now (``set_slice_xy`` moves the board)."""
        body_pos = self.model.body_pos
        return (self._body_column, self.model.body_parentid, body_pos, self._body_mat,
                self._joint_pos, self._joint_axis, self._joint_ref)  # fmt: skip


def _matrices(quats: np.ndarray) -> np.ndarray:
    """(N, 3, 3) rotation matrices of unit quaternions (N, 4) (w, x, y, z), MuJoCo's."""
    out = np.empty((len(quats), 9))
    for q, mat in zip(quats, out, strict=True):
        mujoco.mju_quat2Mat(mat, q)
    return out.reshape(-1, 3, 3)


@numba.njit(cache=True, inline="always")
def _hinge(xpos, xmat, b, axis, anchor, angle):
    """Turns body b's world frame (``xpos[b]`` (3,), ``xmat[b]`` (3, 3), in place) by
    ``angle`` [rad] about its local ``axis`` (3,) (unit) through its local ``anchor`` (3,)."""
    ux = xmat[b, 0, 0] * axis[0] + xmat[b, 0, 1] * axis[1] + xmat[b, 0, 2] * axis[2]
    uy = xmat[b, 1, 0] * axis[0] + xmat[b, 1, 1] * axis[1] + xmat[b, 1, 2] * axis[2]
    uz = xmat[b, 2, 0] * axis[0] + xmat[b, 2, 1] * axis[1] + xmat[b, 2, 2] * axis[2]
    dx = xmat[b, 0, 0] * anchor[0] + xmat[b, 0, 1] * anchor[1] + xmat[b, 0, 2] * anchor[2]
    dy = xmat[b, 1, 0] * anchor[0] + xmat[b, 1, 1] * anchor[1] + xmat[b, 1, 2] * anchor[2]
    dz = xmat[b, 2, 0] * anchor[0] + xmat[b, 2, 1] * anchor[1] + xmat[b, 2, 2] * anchor[2]
    c, s = math.cos(angle), math.sin(angle)
    t = 1.0 - c
    r00, r01, r02 = c + t * ux * ux, t * ux * uy - s * uz, t * ux * uz + s * uy
    r10, r11, r12 = t * ux * uy + s * uz, c + t * uy * uy, t * uy * uz - s * ux
    r20, r21, r22 = t * ux * uz - s * uy, t * uy * uz + s * ux, c + t * uz * uz
    # the body origin sits at -d from the anchor: turn that offset
    xpos[b, 0] += dx - (r00 * dx + r01 * dy + r02 * dz)
    xpos[b, 1] += dy - (r10 * dx + r11 * dy + r12 * dz)
    xpos[b, 2] += dz - (r20 * dx + r21 * dy + r22 * dz)
    for k in range(3):
        m0, m1, m2 = xmat[b, 0, k], xmat[b, 1, k], xmat[b, 2, k]
        xmat[b, 0, k] = r00 * m0 + r01 * m1 + r02 * m2
        xmat[b, 1, k] = r10 * m0 + r11 * m1 + r12 * m2
        xmat[b, 2, k] = r20 * m0 + r21 * m1 + r22 * m2


@numba.njit(cache=True)
def _body_frames(q, chain, xpos, xmat):
    """World frames (xpos (B, 3), xmat (B, 3, 3)) of every body at one configuration q (n,)
    [rad]: each body's offset from its parent, then its hinge (``mj_kinematics``'s rule)."""
    column, parent, body_pos, body_mat, joint_pos, joint_axis, joint_ref = chain
    for i in range(3):
        xpos[0, i] = 0.0
        for k in range(3):
            xmat[0, i, k] = 1.0 if i == k else 0.0
    for b in range(1, parent.shape[0]):
        p = parent[b]
        for i in range(3):
            xpos[b, i] = xpos[p, i]
            for k in range(3):
                xpos[b, i] += xmat[p, i, k] * body_pos[b, k]
                xmat[b, i, k] = (
                    xmat[p, i, 0] * body_mat[b, 0, k]
                    + xmat[p, i, 1] * body_mat[b, 1, k]
                    + xmat[p, i, 2] * body_mat[b, 2, k]
                )
        if column[b] >= 0:
            _hinge(xpos, xmat, b, joint_axis[b], joint_pos[b], q[column[b]] - joint_ref[b])


@numba.njit(cache=True, inline="always")
def _support(shape, size, mat, g, nx, ny, nz):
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
def _gap(shape, size, pos, mat, a, b, nx, ny, nz):
    """Lower bound [m] on the distance of geoms a and b from direction (nx, ny, nz), any
    length (-inf for a zero direction)."""
    norm = math.sqrt(nx * nx + ny * ny + nz * nz)
    if norm < 1e-12:
        return -np.inf
    nx, ny, nz = nx / norm, ny / norm, nz / norm
    dx, dy, dz = pos[b, 0] - pos[a, 0], pos[b, 1] - pos[a, 1], pos[b, 2] - pos[a, 2]
    apart = abs(nx * dx + ny * dy + nz * dz)
    half_a = _support(shape, size, mat, a, nx, ny, nz)
    return apart - half_a - _support(shape, size, mat, b, nx, ny, nz)


@numba.njit(cache=True)
def _closest_direction(pos, mat, a, la, b, lb):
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
def _box_gap(box, a, b):
    """The gap [m] of the world bounding boxes (``box`` (G, 3, 2)) of geoms a and b along
    the world axis that separates them most."""
    best = -np.inf
    for i in range(3):
        best = max(best, box[b, i, 0] - box[a, i, 1], box[a, i, 0] - box[b, i, 1])
    return best


@numba.njit(cache=True, inline="always")
def _boxes_apart(box, a, b, threshold):
    """Whether the world bounding boxes of geoms a and b are more than ``threshold`` [m]
    apart along some world axis (``_box_gap`` above it, stopping at the first such axis)."""
    for i in range(3):
        if box[b, i, 0] - box[a, i, 1] > threshold or box[a, i, 0] - box[b, i, 1] > threshold:
            return True
    return False


@numba.njit(cache=True)
def _lower_bound(shape, size, pos, mat, box, a, b, enough):
    """The largest gap [m] of geoms a and b over the tried directions: the world axes
    (their bounding boxes ``box``), their axis segments' closest points, their centres,
    their own axes and the cross products of those (the module docstring); it stops
    once a gap exceeds ``enough`` [m]."""
    best = _box_gap(box, a, b)
    if best > enough:
        return best
    la = size[a, 1] if shape[a] == CAPSULE or shape[a] == CYLINDER else 0.0
    lb = size[b, 1] if shape[b] == CAPSULE or shape[b] == CYLINDER else 0.0
    if la > 0.0 or lb > 0.0:
        nx, ny, nz = _closest_direction(pos, mat, a, la, b, lb)
        best = max(best, _gap(shape, size, pos, mat, a, b, nx, ny, nz))
        if best > enough:
            return best
    dx, dy, dz = pos[b, 0] - pos[a, 0], pos[b, 1] - pos[a, 1], pos[b, 2] - pos[a, 2]
    best = max(best, _gap(shape, size, pos, mat, a, b, dx, dy, dz))
    box_a, box_b = shape[a] == BOX, shape[b] == BOX  # three axes each; else the z axis
    for i in range(3):
        if best > enough:
            return best
        for g in (a, b):
            if shape[g] == BOX or i == 2:
                nx, ny, nz = mat[g, 0, i], mat[g, 1, i], mat[g, 2, i]
                best = max(best, _gap(shape, size, pos, mat, a, b, nx, ny, nz))
    for i in range(3):
        for j in range(3):
            if best > enough:
                return best
            if (box_a or i == 2) and (box_b or j == 2):
                ux, uy, uz = mat[a, 0, i], mat[a, 1, i], mat[a, 2, i]
                vx, vy, vz = mat[b, 0, j], mat[b, 1, j], mat[b, 2, j]
                nx, ny, nz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
                best = max(best, _gap(shape, size, pos, mat, a, b, nx, ny, nz))
    return best


@numba.njit(cache=True, inline="always")
def _place_geom(g, xpos, xmat, shapes, pos, mat, box):
    """Geom g's world centre ``pos[g]``, axes ``mat[g]`` and bounding box ``box[g]``
    (3, 2) from its body's frame."""
    geom_body, geom_centre, geom_mat, shape, size, _ = shapes
    body = geom_body[g]
    for i in range(3):
        pos[g, i] = xpos[body, i]
        for k in range(3):
            pos[g, i] += xmat[body, i, k] * geom_centre[g, k]
        for k in range(3):
            mat[g, i, k] = (
                xmat[body, i, 0] * geom_mat[g, 0, k]
                + xmat[body, i, 1] * geom_mat[g, 1, k]
                + xmat[body, i, 2] * geom_mat[g, 2, k]
            )
    for i in range(3):  # the support along world axis i
        half = _support(shape, size, mat, g, 1.0 * (i == 0), 1.0 * (i == 1), 1.0 * (i == 2))
        box[g, i, 0], box[g, i, 1] = pos[g, i] - half, pos[g, i] + half


@numba.njit(cache=True, inline="always")
def _pose(q, chain, shapes, every_geom, pos, mat, box):
    """The geoms' world centres pos (G, 3), axes mat (G, 3, 3) and bounding boxes box
    (G, 3, 2) at one configuration q (n,) [rad]: those the arm moves, or ``every_geom``."""
    n_body, moving = chain[1].shape[0], shapes[5]
    xpos, xmat = np.empty((n_body, 3)), np.empty((n_body, 3, 3))
    _body_frames(q, chain, xpos, xmat)
    for g in range(moving.shape[0]):
        if moving[g] or every_geom:
            _place_geom(g, xpos, xmat, shapes, pos, mat, box)


@numba.njit(cache=True)
def _pair_gaps(q, chain, shapes, pairs, out):
    """Writes each pair's ``_lower_bound`` (every direction) at q (n,) [rad] to out (P,)."""
    shape, size = shapes[3], shapes[4]
    n_geom = shape.shape[0]
    pos, mat, box = np.empty((n_geom, 3)), np.empty((n_geom, 3, 3)), np.empty((n_geom, 3, 2))
    _pose(q, chain, shapes, True, pos, mat, box)
    for p in range(pairs.shape[0]):
        out[p] = _lower_bound(shape, size, pos, mat, box, pairs[p, 0], pairs[p, 1], np.inf)


@numba.njit(cache=True)
def _unproven_samples(path, skip, chain, shapes, pairs, threshold, out):
    """Writes to ``out`` the samples of ``path`` (S, n) [rad] not proven free (some pair's
    ``_lower_bound`` at most its ``threshold`` (P,) [m]), ``skip`` (S,) left out;
    returns their count."""
    shape, size = shapes[3], shapes[4]
    n_geom = shape.shape[0]
    pos, mat, box = np.empty((n_geom, 3)), np.empty((n_geom, 3, 3)), np.empty((n_geom, 3, 2))
    count, placed = 0, False
    for k in range(path.shape[0]):
        if skip[k]:
            continue
        _pose(path[k], chain, shapes, not placed, pos, mat, box)
        placed = True
        for p in range(pairs.shape[0]):
            a, b, t = pairs[p, 0], pairs[p, 1], threshold[p]
            if _boxes_apart(box, a, b, t):
                continue
            if _lower_bound(shape, size, pos, mat, box, a, b, t) <= t:
                out[count] = k
                count += 1
                break
    return count
