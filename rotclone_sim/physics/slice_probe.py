"""What a pickup measures of the slice: its centre of mass and bend, the fork body's
contacts on it, and how deep the fork body (palm, neck, handle) reaches into its flesh.

The penetration is measured against the flesh itself, not against contacts: points on the
surfaces of the fork body's collision geoms (``BODY_GEOMS``, every ``SURFACE_SPACING``)
are located in the slice's material coordinates (``physics.slice_material``) and the
deepest one inside the rest cylinder gives the penetration (0 when none is inside).
"""

from __future__ import annotations

import mujoco
import numpy as np

from rotclone_sim.physics.slice_material import SliceMaterial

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
        self._body_geoms = {
            mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, g) for g in BODY_GEOMS
        }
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
        self._force = np.zeros(6)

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
        v = self.vertices(data)
        centred = v - v.mean(axis=0)
        normal = np.linalg.svd(centred, full_matrices=False)[2][2]
        return float(np.abs(centred @ normal).max())

    def fork_penetration(self, data: mujoco.MjData) -> float:
        """How deep the fork body reaches into the flesh now [m]: the deepest of its surface
        points inside the slice's rest cylinder, in the slice's material coordinates; 0 when
        none is inside."""
        R = data.xmat[self._fork].reshape(3, 3)
        points = self._surface @ R.T + data.xpos[self._fork]
        nodes = self.material.node_positions(data)
        margin = 0.002
        near = np.all(
            (points > nodes.min(axis=0) - margin) & (points < nodes.max(axis=0) + margin), axis=1
        )
        if not near.any():
            return 0.0
        depth = self.material.depth(self.material.locate(points[near], nodes))
        return float(np.nanmax(depth, initial=0.0).clip(0.0))

    def contact_forces(self, model: mujoco.MjModel, data: mujoco.MjData) -> tuple[float, float]:
        """The fork body's contacts on the slice now: the sum of their downward parts [N]
        (>= 0) and the largest normal force of any contact on the slice [N]."""
        down, worst = 0.0, 0.0
        for i in range(data.ncon):
            c = data.contact[i]
            if self.flex not in c.flex:
                continue
            mujoco.mj_contactForce(model, data, i, self._force)
            worst = max(worst, abs(self._force[0]))
            fork_geom = next((g for g in c.geom if g in self._body_geoms), None)
            if fork_geom is None:
                continue
            world = c.frame.reshape(3, 3).T @ self._force[:3]  # force on geom/flex 2 by 1
            on_slice = world if c.geom[0] == fork_geom else -world
            down += max(0.0, -on_slice[2])
        return down, worst
