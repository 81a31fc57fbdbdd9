"""Samples of an executed path at which no pair of geoms can touch, proven without MuJoCo.

A pair is proven apart at a sample where some tried direction gives a gap
(``gap_bounds.lower_bound``, a lower bound on the pair's distance) above
``max(margin_A, margin_B) + SEPARATION_SLACK``. A sample is proven free where every
collidable pair is; the others go to MuJoCo's contacts, which decide every reported
collision. The geoms' poses come from the arm's hinge chain here (the same rule as
``mj_kinematics``: tests/test_separation.py compares them).

Along a path a pair's proof carries over (conservative advancement): ``reach.pair_reach``
bounds how fast each hinge can change the pair's distance, so a pair proven at sample r
with a gap g stays proven up to the first later sample where the summed bound over the
samples after r reaches g - threshold (``reach.first_reaching``); its gap is computed
again there. A sample where no pair is due is proven without posing anything. The
unproven samples come out in order, as the caller reads them (``SeparationProof.unproven``),
so a check that stops at its first contact proves nothing beyond it.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import mujoco
import numba
import numpy as np

from rotclone_sim.planning.gap_bounds import SHAPE_OF, UNBOUNDED, box_gap, lower_bound, support
from rotclone_sim.planning.reach import first_reaching, pair_reach

MAX_BATCH = 64
"""The most unproven samples one call of the kernel finds (``SeparationProof.unproven``): a
speed setting only."""

SEPARATION_SLACK = 1e-5
"""[m] a proven pair's gap exceeds its contact margin by more than this: 10x MuJoCo's
convex-collider tolerance (``opt.ccd_tolerance``, 1e-6 m); the poses here agree with
``mj_kinematics`` to 4e-14 m and the gaps exceed ``mj_geomDistance`` by at most 1e-12 m
(rounding), both measured (tests/test_separation.py)."""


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
        shape = np.array([SHAPE_OF.get(mujoco.mjtGeom(t), UNBOUNDED) for t in types])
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
        self.reach = pair_reach(model, self._body_column, len(qadr), self._shapes, self._pairs)
        """(P, n) [m/rad] a bound on how fast path column i changes each pair's distance
        (``pair_reach``, from the arm's body offsets as built: only the board moves)."""

    def unproven(self, path: np.ndarray, skip: np.ndarray) -> Iterator[int]:
        """The samples of ``path`` (S, n) [rad] not proven free, in increasing order,
        leaving out those where the boolean mask ``skip`` (S,) is set. The proof runs only
        as far as the caller reads: it finds 1, 2, 4, ... (up to ``MAX_BATCH``) unproven
        samples a call and starts afresh after the last one, so a check that stops at its
        first contact proves nothing beyond it."""
        path = np.ascontiguousarray(path, dtype=float)
        if not len(path):
            return
        steps = np.abs(np.diff(path, axis=0))
        travelled = np.concatenate([np.zeros((1, path.shape[1])), np.add.accumulate(steps)])
        start, batch, chain = 0, 1, self._chain()
        while start < len(path):
            out = np.empty(batch, dtype=np.int64)
            count = _unproven_samples(
                path, travelled, skip, start, chain, self._shapes, self._pairs,
                self._threshold, self.reach, out,
            )  # fmt: skip
            yield from out[:count].tolist()
            if count < batch:
                return
            start, batch = int(out[-1]) + 1, min(2 * batch, MAX_BATCH)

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
        half = support(shape, size, mat, g, 1.0 * (i == 0), 1.0 * (i == 1), 1.0 * (i == 2))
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
    """Writes each pair's ``lower_bound`` (every direction) at q (n,) [rad] to out (P,)."""
    shape, size = shapes[3], shapes[4]
    n_geom = shape.shape[0]
    pos, mat, box = np.empty((n_geom, 3)), np.empty((n_geom, 3, 3)), np.empty((n_geom, 3, 2))
    _pose(q, chain, shapes, True, pos, mat, box)
    for p in range(pairs.shape[0]):
        out[p] = lower_bound(shape, size, pos, mat, box, pairs[p, 0], pairs[p, 1], np.inf)


@numba.njit(cache=True)
def _unproven_samples(path, travelled, skip, start, chain, shapes, pairs, threshold, reach, out):
    """Writes to ``out`` the samples of ``path`` (S, n) [rad] from ``start`` on not proven
    free (some pair's ``lower_bound`` at most its ``threshold`` (P,) [m]), ``skip`` (S,)
    left out, up to ``len(out)`` of them; returns their count. A pair proven at a sample is
    tried again only at the first sample where its travel bound (``reach`` (P, n) [m/rad]
    times each joint's travel, ``travelled`` (S, n) [rad] summed |dq| along the path)
    reaches its gap's excess over the threshold (the module docstring); samples where no
    pair is due are proven without posing anything."""
    shape, size, moving = shapes[3], shapes[4], shapes[5]
    n_geom, n_body, n_sample = shape.shape[0], chain[1].shape[0], path.shape[0]
    pos, mat, box = np.empty((n_geom, 3)), np.empty((n_geom, 3, 3)), np.empty((n_geom, 3, 2))
    xpos, xmat = np.empty((n_body, 3)), np.empty((n_body, 3, 3))
    due = np.zeros(pairs.shape[0], dtype=np.int64)  # the sample each pair is tried again at
    placed = np.full(n_geom, -1)  # the sample each geom was last posed at
    count, k = 0, start
    while k < n_sample and count < out.shape[0]:
        if skip[k]:
            k += 1
            continue
        framed, proven, soonest = False, True, n_sample
        for p in range(pairs.shape[0]):
            if due[p] > k:
                soonest = min(soonest, due[p])
                continue
            if not framed:
                _body_frames(path[k], chain, xpos, xmat)
                framed = True
            a, b, t = pairs[p, 0], pairs[p, 1], threshold[p]
            if placed[a] < 0 or (moving[a] and placed[a] != k):  # not posed at k yet
                _place_geom(a, xpos, xmat, shapes, pos, mat, box)
                placed[a] = k
            if placed[b] < 0 or (moving[b] and placed[b] != k):  # a helper for both: 1.8x slower
                _place_geom(b, xpos, xmat, shapes, pos, mat, box)
                placed[b] = k
            gap = box_gap(box, a, b)  # the cheapest direction first
            if gap <= t:
                gap = lower_bound(shape, size, pos, mat, box, a, b, t)
            if gap <= t:
                out[count] = k
                count += 1
                proven = False
                break
            due[p] = first_reaching(travelled, reach[p], k, gap - t)
            soonest = min(soonest, due[p])
        k = soonest if proven else k + 1
    return count
