"""The UR5's collision primitives cover its visual meshes: no visual vertex of a link sticks
out of that link's capsules and cylinders by more than ``LIMIT`` [m].

Runs on the procedural shells always, and on the real ur_description meshes when
``make meshes`` has filled the cache (otherwise that case is skipped, with the reason).
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from rotclone_sim.models.robots import UR5
from rotclone_sim.models.scenes import build_scene, compile_scene
from rotclone_sim.models.ur5_visuals import cache_manifest

LIMIT = 0.005
"""Largest allowed distance of a visual vertex outside its link's collision geoms [m]."""
BODIES = (
    "base",
    "shoulder_link",
    "upper_arm_link",
    "forearm_link",
    "wrist_1_link",
    "wrist_2_link",
    "wrist_3_link",
)


def _in_frame(model: mujoco.MjModel, g: int, points: np.ndarray, inverse: bool) -> np.ndarray:
    """(N, 3) points moved from geom ``g``'s frame into its body frame (or back)."""
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, model.geom_quat[g])
    R = R.reshape(3, 3)
    p = model.geom_pos[g]
    return (points - p) @ R if inverse else points @ R.T + p


def _distance_outside(kind: int, size: np.ndarray, p: np.ndarray) -> np.ndarray:
    """(N,) signed distance [m] of points ``p`` (geom frame) to a capsule or cylinder
    or box surface: positive outside, negative inside."""
    r, h = size[0], size[1]
    if kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
        axis = np.clip(p[:, 2], -h, h)
        return np.linalg.norm(p - np.c_[np.zeros((len(p), 2)), axis], axis=1) - r
    if kind == mujoco.mjtGeom.mjGEOM_CYLINDER:
        dr = np.linalg.norm(p[:, :2], axis=1) - r
        dz = np.abs(p[:, 2]) - h
        outside = np.linalg.norm(np.c_[np.maximum(dr, 0), np.maximum(dz, 0)], axis=1)
        return np.where((dr > 0) | (dz > 0), outside, np.maximum(dr, dz))
    if kind == mujoco.mjtGeom.mjGEOM_BOX:
        q = np.abs(p) - size
        return np.linalg.norm(np.maximum(q, 0), axis=1) + np.minimum(q.max(axis=1), 0)
    raise AssertionError(f"collision geom type {kind}: add its distance here")


def stick_out(model: mujoco.MjModel) -> dict[str, float]:
    """Body -> largest distance [m] of any of its visual vertices outside its collision
    geoms (0 when all are inside)."""
    out = {}
    for name in BODIES:
        b = model.body(name).id
        geoms = [g for g in range(model.ngeom) if model.geom_bodyid[g] == b]
        visual = [g for g in geoms if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH]
        collide = [g for g in geoms if model.geom_contype[g] or model.geom_conaffinity[g]]
        assert visual and collide, name
        verts = []
        for g in visual:
            m = model.geom_dataid[g]
            adr, n = model.mesh_vertadr[m], model.mesh_vertnum[m]
            verts.append(_in_frame(model, g, model.mesh_vert[adr : adr + n], inverse=False))
        points = np.concatenate(verts)
        d = np.min(
            [
                _distance_outside(
                    model.geom_type[g], model.geom_size[g], _in_frame(model, g, points, True)
                )
                for g in collide
            ],
            axis=0,
        )
        out[name] = float(max(d.max(), 0.0))
    return out


def _model(visuals: str) -> mujoco.MjModel:
    return compile_scene(build_scene(UR5.name, slice_kind=None, visuals=visuals))


def test_procedural_shells_stay_inside_the_collision_geoms():
    worst = stick_out(_model("procedural"))
    assert max(worst.values()) < LIMIT, {k: round(v * 1000, 1) for k, v in worst.items()}


@pytest.mark.skipif(
    cache_manifest() is None, reason="no UR5 mesh cache (run `make meshes`): real meshes untested"
)
def test_real_meshes_stay_inside_the_collision_geoms():
    worst = stick_out(_model("real"))
    assert max(worst.values()) < LIMIT, {k: round(v * 1000, 1) for k, v in worst.items()}
