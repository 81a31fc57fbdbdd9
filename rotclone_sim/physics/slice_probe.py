"""What a pickup measures of the slice: its centre of mass and bend, the fork body's
contacts on it, and how deep the fork body (palm, neck, handle) reaches into its flesh.

The penetration is measured against the flesh itself, not against contacts: points on the
surfaces of the fork body's collision geoms (``BODY_GEOMS``, every ``SURFACE_SPACING``)
are located in the slice's material coordinates (``physics.slice_material``) and the
deepest one inside the rest cylinder gives the penetration (0 when none is inside).
"""

from __future__ import annotations

import mujoco
import numba
import numpy as np

from rotclone_sim.errors import SceneError
from rotclone_sim.physics.slice_material import SliceMaterial, point_mean

BODY_GEOMS = ("fork/palm", "fork/neck", "fork/handle")
"""The fork body's collision geoms: the parts that must stay outside the flesh."""
SURFACE_SPACING = 0.001
"""Spacing of the sample points on the fork body's surfaces [m]."""


def _box_surface(half: np.ndarray, step: float) -> np.ndarray:
    """(n, 3) points on the faces of a box of half extents ``half``, about ``step`` apart."""
    axes = [np.linspace(-h, h, max(2, int(np.ceil(2 * h / step)) + 1)) for h in half]
    points = []
    for face in range(3):
        a, b = [axes[i] for i in range(3) if i != face]
        grid = np.stack(np.meshgrid(a, b, indexing="ij"), axis=-1).reshape(-1, 2)
        for sign in (-1.0, 1.0):
            p = np.insert(grid, face, sign * half[face], axis=1)
            points.append(p)
    return np.vstack(points)


def _capsule_surface(radius: float, half_length: float, step: float) -> np.ndarray:
    """(n, 3) points on a capsule along z: rings along the cylinder and over the caps."""
    around = max(8, int(np.ceil(2 * np.pi * radius / step)))
    angle = np.linspace(0, 2 * np.pi, around, endpoint=False)
    ring = np.stack([np.cos(angle), np.sin(angle)], axis=1)
    points = []
    for z in np.linspace(-half_length, half_length, int(np.ceil(2 * half_length / step)) + 1):
        points.append(np.column_stack([radius * ring, np.full(around, z)]))
    for polar in np.linspace(0.0, np.pi / 2, max(2, int(np.ceil(radius * np.pi / 2 / step)))):
        r, h = radius * np.cos(polar), radius * np.sin(polar)
        for sign in (-1.0, 1.0):
            points.append(np.column_stack([r * ring, np.full(around, sign * (half_length + h))]))
    return np.vstack(points)


class SliceProbe:
    """Reads the slice's state in a pickup model (``pickup.build_pickup_model``).

    Args:
        model: the compiled model; data: its data after ``mj_forward``, the slice at rest.
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self.material = SliceMaterial(model, data)
        flex = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_FLEX, "slice")
        self.flex = flex
        self.vert = slice(
            model.flex_vertadr[flex], model.flex_vertadr[flex] + model.flex_vertnum[flex]
        )
        self.nodes = self.material.nodes
        self.node_mass = np.where(
            np.isfinite(self.material.node_masses(model)), model.body_mass[self.nodes], 0.0
        )
        self._fork = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "fork/fork")
        if model.opt.cone != mujoco.mjtCone.mjCONE_ELLIPTIC:
            raise SceneError(
                "SliceProbe: the model's cone is not elliptic; build it with "
                "tomato.PHYSICS_OPTIONS (a contact's normal force is then its first row)"
            )
        self._body_geoms = np.array(
            [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, g) for g in BODY_GEOMS]
        )
        samples = []
        for g in self._body_geoms:
            size = model.geom_size[g]
            if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX:
                local = _box_surface(size, SURFACE_SPACING)
            else:
                local = _capsule_surface(size[0], size[1], SURFACE_SPACING)
            R = np.zeros(9)
            mujoco.mju_quat2Mat(R, model.geom_quat[g])
            samples.append(local @ R.reshape(3, 3).T + model.geom_pos[g])
        self._surface = np.vstack(samples)
        """(n, 3) sample points of the fork body's surfaces in the fork body's frame [m]."""

    def com(self, data: mujoco.MjData) -> np.ndarray:
        """(3,) the slice's centre of mass [m]."""
        return self.node_mass @ data.xpos[self.nodes] / self.node_mass.sum()

    def com_velocity(self, data: mujoco.MjData) -> np.ndarray:
        """(3,) velocity of the slice's centre of mass [m/s]."""
        return self.node_mass @ self.material.node_velocities(data) / self.node_mass.sum()

    def vertices(self, data: mujoco.MjData) -> np.ndarray:
        """(n_vert, 3) the flex vertices now [m] (a view)."""
        return data.flexvert_xpos[self.vert]

    def bend(self, data: mujoco.MjData) -> float:
        """Largest vertex distance from the least-squares plane through the vertices [m]."""
        return _plane_distance(self.vertices(data))

    def fork_penetration(self, data: mujoco.MjData) -> float:
        """How deep the fork body reaches into the flesh now [m]: the deepest of its surface
        points inside the slice's rest cylinder, in the slice's material coordinates; 0 when
        none is inside."""
        nodes = self.material.node_positions(data)
        margin = 0.002
        near = _points_in_box(
            self._surface,
            data.xmat[self._fork].reshape(3, 3),
            data.xpos[self._fork],
            nodes.min(axis=0) - margin,
            nodes.max(axis=0) + margin,
        )
        if not len(near):
            return 0.0
        fit = self.material.rigid_fit(nodes)
        near = near[self.material.depth_bound(near, nodes, fit) > 0.0]  # the rest: outside
        if not len(near):
            return 0.0
        depth = self.material.depth(self.material.locate(near, nodes, fit))
        return float(np.nanmax(depth, initial=0.0).clip(0.0))

    def contact_forces(self, data: mujoco.MjData) -> tuple[float, float]:
        """The fork body's contacts on the slice now: the sum of their downward parts [N]
        (>= 0) and the largest normal force of any contact on the slice [N]. (The cone is
        elliptic: a contact's force in its frame is its constraint rows' forces, the
        normal first, as ``mj_contactForce`` reads them.)"""
        if not data.ncon:
            return 0.0, 0.0
        contact = data.contact
        down, worst = _slice_contact_forces(
            contact.flex, contact.geom, contact.efc_address, contact.dim, contact.frame,
            data.efc_force, self.flex, self._body_geoms,
        )  # fmt: skip
        return down, worst


@numba.njit(cache=True, error_model="numpy")
def _plane_distance(points):
    """Largest distance [m] of points (n, 3) from their least-squares plane (its normal: the
    eigenvector of the smallest eigenvalue of their scatter)."""
    mean = point_mean(points)
    scatter = np.zeros((3, 3))
    for i in range(points.shape[0]):
        for a in range(3):
            for b in range(3):
                scatter[a, b] += (points[i, a] - mean[a]) * (points[i, b] - mean[b])
    normal = np.linalg.eigh(scatter)[1][:, 0]
    worst = 0.0
    for i in range(points.shape[0]):
        d = 0.0
        for a in range(3):
            d += (points[i, a] - mean[a]) * normal[a]
        worst = max(worst, abs(d))
    return worst


@numba.njit(cache=True, error_model="numpy")
def _slice_contact_forces(flex, geom, efc_address, dim, frame, efc_force, slice_flex, body):
    """(down, worst) of ``SliceProbe.contact_forces`` from MuJoCo's contact arrays: flex,
    geom (ncon, 2), efc_address, dim (ncon,), frame (ncon, 9), efc_force (nefc,), the
    slice's flex id and the fork body's geom ids (m,)."""
    down = worst = 0.0
    for i in range(flex.shape[0]):
        adr = efc_address[i]
        if adr < 0 or (flex[i, 0] != slice_flex and flex[i, 1] != slice_flex):
            continue  # not on the slice, or no constraint rows: no force
        worst = max(worst, abs(efc_force[adr]))
        side = 0.0  # +1: the fork body is geom 1 (the force is on the slice), -1: geom 2
        for g in body:
            if geom[i, 0] == g:
                side = 1.0
            elif geom[i, 1] == g:
                side = -1.0
        if side == 0.0:
            continue
        up = 0.0  # the force on geom 2 by geom 1, world z
        for r in range(min(dim[i], 3)):
            up += frame[i, 3 * r + 2] * efc_force[adr + r]
        down += max(0.0, -side * up)
    return down, worst


@numba.njit(cache=True)
def _points_in_box(local, R, position, lo, hi):
    """(m, 3) the points ``R @ local[i] + position`` (local (n, 3), a body frame) that lie in
    the axis-aligned box ``lo``..``hi`` (3,) [m]."""
    out = np.empty_like(local)
    m = 0
    for i in range(local.shape[0]):
        inside = True
        for a in range(3):
            x = position[a] + R[a, 0] * local[i, 0] + R[a, 1] * local[i, 1] + R[a, 2] * local[i, 2]
            out[m, a] = x
            inside = inside and lo[a] < x < hi[a]
        m += inside
    return out[:m]
