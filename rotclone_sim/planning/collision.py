"""Contact-based feasibility of arm configurations, from MuJoCo's own collision detection.

The planning scene is the composed scene with the rigid slice proxy (``slice_kind="rigid"``).
Allowed-contact rule: the fork head (tines ``fork/tine_*``, ``fork/palm`` and ``fork/neck``,
the 35 mm of handle before the bend) may touch the slice, since the pickup needs it. Every
other contact is a collision: arm links among themselves (MuJoCo skips parent-child pairs),
arm or fork against the table or board, and the fork handle or arm against the slice. The
rule is built into collision bitmasks, so any contact MuJoCo reports is a collision: bit 4
marks the slice, which only arm links and the fork handle accept.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from rotclone_sim.constants import BOARD_TOP_Z
from rotclone_sim.models.robots import get_robot
from rotclone_sim.models.scenes import build_scene, compile_scene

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


def planning_model(robot: str = "ur5") -> mujoco.MjModel:
    """The composed scene with a rigid slice and the allowed-contact bitmasks applied."""
    model = compile_scene(build_scene(robot, slice_kind="rigid", visuals="procedural"))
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
    """

    def __init__(self, robot: str = "ur5"):
        self.model = planning_model(robot)
        self.data = mujoco.MjData(self.model)
        spec = get_robot(robot)
        self._qadr = np.array(
            [self.model.jnt_qposadr[self.model.joint(n).id] for n in spec.joint_names]
        )
        self._board = self.model.body("board").id
        self.slice_xy = tuple(self.model.body_pos[self._board, :2])
        self._geom_names = [self.model.geom(g).name for g in range(self.model.ngeom)]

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
        """The first colliding waypoint of a path (T, 6) [rad], or None if it is free.

        Stops at the first waypoint with a contact.
        """
        for k, q in enumerate(path):
            if self._collide(q):
                pair = self.contacts(q)[0]
                return Collision(k, collision_kind(pair), pair)
        return None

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
