"""Procedural mesh primitives (trimesh) shared by the robot and prop meshes."""

from __future__ import annotations

import numpy as np
import trimesh

from rotclone_sim.transforms import make_transform


def _frame_along(axis: np.ndarray, center: np.ndarray) -> np.ndarray:
    """(4, 4) transform whose z is ``axis`` and origin ``center``."""
    return make_transform(trimesh.geometry.align_vectors([0, 0, 1], axis)[:3, :3], center)


def capsule_between(p0, p1, radius: float, sections: int = 32) -> trimesh.Trimesh:
    """Capsule [m] whose spherical ends are centred at ``p0`` and ``p1`` (3,)."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    axis = p1 - p0
    length = float(np.linalg.norm(axis))
    mesh = trimesh.creation.capsule(height=length, radius=radius, count=[sections, sections])
    mesh.apply_transform(_frame_along(axis / length, (p0 + p1) / 2))
    return mesh


def cylinder_along(center, axis, radius: float, length: float, sections: int = 48):
    """Closed cylinder [m] centred at ``center`` (3,) with its axis along ``axis`` (3,)."""
    axis = np.asarray(axis, float)
    mesh = trimesh.creation.cylinder(radius=radius, height=length, sections=sections)
    mesh.apply_transform(_frame_along(axis / np.linalg.norm(axis), np.asarray(center, float)))
    return mesh


def rounded_box(extents, radius: float, center=(0.0, 0.0, 0.0)) -> trimesh.Trimesh:
    """Box of full ``extents`` (3,) [m] with edges rounded by ``radius`` (convex hull)."""
    ext = np.asarray(extents, float) / 2 - radius
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    ball = trimesh.creation.icosphere(subdivisions=2, radius=radius)
    points = np.concatenate([ball.vertices + c * ext for c in corners])
    hull = trimesh.convex.convex_hull(points + np.asarray(center, float))
    assert isinstance(hull, trimesh.Trimesh)
    return hull


def union(meshes: list[trimesh.Trimesh]) -> trimesh.Trimesh:
    """Concatenate meshes into one visual mesh (overlaps are fine for rendering)."""
    mesh = trimesh.util.concatenate(meshes)
    assert isinstance(mesh, trimesh.Trimesh)
    return mesh
