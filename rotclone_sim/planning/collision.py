"""Contact-based feasibility of arm configurations, from MuJoCo's own collision detection.

The planning scene is the composed scene with the rigid slice proxy (``slice_kind="rigid"``).
Allowed-contact rule: the fork head (tines ``fork/tine_*``, ``fork/palm`` and ``fork/neck``,
the 35 mm of handle before the bend) may touch the slice, since the pickup needs it. Every
other contact is a collision: arm links among themselves (MuJoCo skips parent-child pairs),
arm or fork against the table or board, and the fork handle or arm against the slice. The
rule is built into collision bitmasks, so any contact MuJoCo reports is a collision: bit 4
marks the slice, which only arm links and the fork handle accept.

Between waypoints (``first_collision_between``): every sample of the executed path that
``separation.SeparationProof`` cannot prove free (some pair of geoms within
``SEPARATION_SLACK`` of contact by every tried lower bound on its distance) is checked with
MuJoCo's contacts, in order, up to the first contact.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from rotclone_sim.constants import BOARD_TOP_Z, SLICE_DIAMETER, SLICE_THICKNESS
from rotclone_sim.models.robots import get_robot
from rotclone_sim.models.scenes import build_scene, compile_scene
from rotclone_sim.planning.separation import SeparationProof

SLICE_BIT = 4
FORK_HEAD_GEOMS = (
    "fork/tine_0",
    "fork/tine_1",
    "fork/tine_2",
    "fork/tine_3",
    "fork/palm",
    "fork/neck",
)
ENVIRONMENT_GEOMS = ("table", "board")


@dataclass(frozen=True)
class Collision:
    """The first contact found on a path.

    Attributes:
        waypoint: index into the path.
        kind: 'self_collision', 'table_collision' (table or board) or 'slice_collision'.
        geoms: the names of the two geoms in contact.
    """

    waypoint: int
    kind: str
    geoms: tuple[str, str]


def planning_model(
    robot: str = "ur5", slice_size: tuple[float, float] = (SLICE_DIAMETER, SLICE_THICKNESS)
) -> mujoco.MjModel:
    """The composed scene with a rigid slice (``slice_size``: diameter, thickness [m]) and
    the allowed-contact bitmasks applied."""
    root = build_scene(robot, slice_kind="rigid", visuals="procedural", slice_size=slice_size)
    model = compile_scene(root)
    slice_geom = model.geom("slice_proxy").id
    model.geom_contype[slice_geom] = SLICE_BIT
    model.geom_conaffinity[slice_geom] = SLICE_BIT
    exempt = {model.geom(n).id for n in (*FORK_HEAD_GEOMS, *ENVIRONMENT_GEOMS)} | {slice_geom}
    for g in range(model.ngeom):
        if (model.geom_contype[g] or model.geom_conaffinity[g]) and g not in exempt:
            model.geom_conaffinity[g] |= SLICE_BIT
    return model


class CollisionChecker:
    """Checks arm configurations of one robot against the planning scene.

    Args:
        robot: 'ur5' or 'niryo_one'.
        slice_size: diameter and thickness of the rigid slice [m].
    """

    def __init__(
        self,
        robot: str = "ur5",
        slice_size: tuple[float, float] = (SLICE_DIAMETER, SLICE_THICKNESS),
    ):
        self.model = planning_model(robot, slice_size)
        self.data = mujoco.MjData(self.model)
        spec = get_robot(robot)
        self._qadr = np.array(
            [self.model.jnt_qposadr[self.model.joint(n).id] for n in spec.joint_names]
        )
        self._board = self.model.body("board").id
        self.slice_xy = tuple(self.model.body_pos[self._board, :2])
        self._geom_names = [self.model.geom(g).name for g in range(self.model.ngeom)]
        self.pairs = collidable_pairs(self.model)
        self._separation = SeparationProof(self.model, self._qadr, self.pairs)

    def set_slice_xy(self, slice_xy: tuple[float, float]) -> None:
        """Move the board and slice (x, y) [m]; the model is edited in place."""
        self.model.body_pos[self._board] = (slice_xy[0], slice_xy[1], BOARD_TOP_Z / 2)
        self.slice_xy = (float(slice_xy[0]), float(slice_xy[1]))

    def contacts(self, q: np.ndarray) -> list[tuple[str, str]]:
        """Geom-name pairs in contact at one configuration q (6,) [rad]."""
        self._collide(q)
        d = self.data
        names = self._geom_names
        return [(names[g1], names[g2]) for g1, g2 in d.contact.geom[: d.ncon]]

    def first_collision(self, path: np.ndarray) -> Collision | None:
        """The first colliding waypoint of a path (T, 6) [rad], or None if it is free:
        MuJoCo's contacts at each waypoint that ``SeparationProof`` cannot prove free, in
        order, up to the first contact."""
        for k in self._separation.unproven(path, np.zeros(len(path), dtype=bool)):
            if hit := self.collision_at(path[k], int(k)):
                return hit
        return None

    def collision_at(self, q: np.ndarray, waypoint: int) -> Collision | None:
        """The first contact at one configuration q (6,) [rad], reported at ``waypoint``;
        None if it is free (one collision query either way)."""
        if not self._collide(q):
            return None
        g1, g2 = self.data.contact.geom[0]
        pair = (self._geom_names[g1], self._geom_names[g2])
        return Collision(waypoint, collision_kind(pair), pair)

    def first_collision_between(
        self, waypoints: np.ndarray, dense: np.ndarray, samples: np.ndarray
    ) -> Collision | None:
        """The first contact strictly between consecutive waypoints of an executed path.

        Args:
            waypoints: (T, 6) configurations at the planning waypoints [rad].
            dense: (S, 6) the executed path [rad]; ``dense[samples[i]]`` is waypoint i.
            samples: (T,) increasing sample index of each waypoint.
        Returns:
            the first colliding sample's contact, with ``waypoint`` the index of the
            waypoint before it; None if every sample between the waypoints is free.
        """
        if len(waypoints) < 2:
            return None
        path = dense[: samples[-1] + 1]
        at_waypoint = np.zeros(len(path), dtype=bool)
        at_waypoint[samples] = True
        for s in self._separation.unproven(path, at_waypoint):
            if hit := self.collision_at(path[s], int(np.searchsorted(samples, s) - 1)):
                return hit
        return None

    def collides(self, q: np.ndarray) -> bool:
        """Whether one configuration q (6,) [rad] has any contact."""
        return self._collide(q) > 0

    def _collide(self, q: np.ndarray) -> int:
        self.data.qpos[self._qadr] = q
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_collision(self.model, self.data)
        return self.data.ncon


def collision_kind(pair: tuple[str, str]) -> str:
    """The failure reason of a contact between two named geoms."""
    if any(name in ENVIRONMENT_GEOMS for name in pair):
        return "table_collision"
    if "slice_proxy" in pair:
        return "slice_collision"
    return "self_collision"


def collidable_pairs(model: mujoco.MjModel) -> np.ndarray:
    """(P, 2) geom ids (g1 < g2) that ``mj_collision`` may report and that can move
    relative to each other: compatible bitmasks, different weld bodies not both fixed to
    the world, no parent-child pair (MuJoCo's filter), no excluded body pair."""
    weld, parent = model.body_weldid, model.body_parentid
    excluded = {int(sig) for sig in model.exclude_signature}
    filter_parent = not model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_FILTERPARENT
    active = np.flatnonzero(model.geom_contype | model.geom_conaffinity)
    out = []
    for i, g1 in enumerate(active):
        for g2 in active[i + 1 :]:
            b1, b2 = model.geom_bodyid[g1], model.geom_bodyid[g2]
            w1, w2 = weld[b1], weld[b2]
            compatible = (model.geom_contype[g1] & model.geom_conaffinity[g2]) or (
                model.geom_contype[g2] & model.geom_conaffinity[g1]
            )
            related = w1 and w2 and (w1 == weld[parent[w2]] or w2 == weld[parent[w1]])
            signature = (min(b1, b2) << 16) + max(b1, b2)
            if (
                compatible
                and w1 != w2
                and (w1 or w2)
                and not (filter_parent and related)
                and signature not in excluded
            ):
                out.append((g1, g2))
    return np.array(out, dtype=int).reshape(-1, 2)
