"""Contact-based feasibility of arm configurations, from MuJoCo's own collision detection.

The planning scene is the composed scene with the rigid slice proxy (``slice_kind="rigid"``).
Allowed-contact rule: the fork head (tines ``fork/tine_*``, ``fork/palm`` and ``fork/neck``,
the 35 mm of handle before the bend) may touch the slice, since the pickup needs it. Every
other contact is a collision: arm links among themselves (MuJoCo skips parent-child pairs),
arm or fork against the table or board, and the fork handle or arm against the slice. The
rule is built into collision bitmasks, so any contact MuJoCo reports is a collision: bit 4
marks the slice, which only arm links and the fork handle accept.

Between waypoints (``first_collision_between``): a segment is proven free when, for every
pair of geoms that can touch, the distances at its two ends add up to more than how far the
two geoms can move towards each other along it. A joint that moves both geoms of a pair
(an ancestor of both bodies) moves them together and leaves their distance as it is; each
other joint j moves a point of the one geom it moves by at most V_j r_j, with V_j the
total variation of joint j over the executed samples of the segment [rad] and r_j a
configuration-independent bound on the point's distance from joint j's axis [m] (the chain
of offsets from the joint anchor to the geom, plus the geom's bounding radius). So the
pair's distance changes by at most the sum of V_j r_j over those joints (``pair_reach``).
Where only pairs whose capsules (the distance model's stand-ins for cylinders) overlap
leave a segment unproven, their real distances are read (``_refined``) and the segment
tried again. Only the other segments are checked sample by sample.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import mujoco
import numpy as np

from rotclone_sim.constants import BOARD_TOP_Z, SLICE_DIAMETER, SLICE_THICKNESS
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
DISTANCE_SLACK = 1e-9
"""[m] taken off every distance of the distance model (rounding): its distances read at
most 2e-16 m more than ``mj_geomDistance`` of the real geoms (measured at 6000 random free
configurations, the board at four places; tests/test_collision.py checks the bound)."""
CLEARANCE_MARGIN = 0.05
"""Distances up to this [m] are measured at the waypoints; farther pairs count as this far."""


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
        self._distance_model = distance_model(self.model)
        self._distance_data = mujoco.MjData(self._distance_model)
        self.pairs = collidable_pairs(self.model)
        self._pair_of = np.full((self.model.ngeom, self.model.ngeom), -1)
        """(ngeom, ngeom) index into ``pairs`` of each geom pair, both orders; -1: none."""
        self._pair_of[self.pairs[:, 0], self.pairs[:, 1]] = np.arange(len(self.pairs))
        self._pair_of[self.pairs[:, 1], self.pairs[:, 0]] = np.arange(len(self.pairs))
        box = int(mujoco.mjtGeom.mjGEOM_BOX)
        self._box_pairs = np.flatnonzero((self.model.geom_type[self.pairs] == box).all(axis=1))
        """Pairs of two boxes: their margin contacts can read far too much (measured: 2 cm),
        so their distances come from ``mj_geomDistance``."""
        joints = [self.model.joint(n).id for n in spec.joint_names]
        self.reach = reach_bounds(self.model, joints)
        self.pair_reach = pair_reach(self.reach, self.pairs)

    def set_slice_xy(self, slice_xy: tuple[float, float]) -> None:
        """Move the board and slice (x, y) [m]; the model is edited in place."""
        for model in (self.model, self._distance_model):
            model.body_pos[self._board] = (slice_xy[0], slice_xy[1], BOARD_TOP_Z / 2)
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
            if hit := self.collision_at(q, k):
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

    def clearances(self, path: np.ndarray) -> np.ndarray:
        """(T, P) lower bound on the distance [m] of each pair of ``pairs`` at each
        configuration of a path (T, 6) [rad], capped at ``CLEARANCE_MARGIN`` (negative:
        penetration): the contacts of ``distance_model`` (its cylinders are capsules),
        ``mj_geomDistance`` for pairs of boxes, less ``DISTANCE_SLACK``. The contacts of
        all configurations are gathered and reduced to their pairs' minima at once (one
        ``np.minimum.at`` a configuration took a third of the time, measured)."""
        model, data = self._distance_model, self._distance_data
        boxes = [tuple(self.pairs[i].tolist()) for i in self._box_pairs]
        box_distance = np.empty((len(path), len(boxes)))
        geom1, geom2, dist, count = [], [], [], []
        for k, q in enumerate(path):
            data.qpos[self._qadr] = q
            mujoco.mj_kinematics(model, data)
            mujoco.mj_collision(model, data)
            contact = data.contact  # its arrays are views of data: copied
            geom1.append(contact.geom1.copy())
            geom2.append(contact.geom2.copy())
            dist.append(contact.dist.copy())
            count.append(data.ncon)
            for j, (a, b) in enumerate(boxes):
                box_distance[k, j] = mujoco.mj_geomDistance(
                    model, data, a, b, CLEARANCE_MARGIN, None
                )
        pair = self._pair_of[np.concatenate(geom1), np.concatenate(geom2)]
        if (pair < 0).any():  # collidable_pairs must cover what mj_collision reports
            raise RuntimeError("clearances: a contact outside collidable_pairs")
        out = np.full((len(path), len(self.pairs)), CLEARANCE_MARGIN)
        at = np.repeat(np.arange(len(path)), count)
        np.minimum.at(out, (at, pair), np.concatenate(dist))
        out[:, self._box_pairs] = box_distance
        return out - DISTANCE_SLACK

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
        steps = np.abs(np.diff(dense[: samples[-1] + 1], axis=0))  # (samples[-1], 6)
        variation = np.add.reduceat(steps, samples[:-1], axis=0)  # (T-1, 6) [rad]
        bound = variation @ self.pair_reach  # (T-1, P) [m]
        d = self._refined(waypoints, self.clearances(waypoints), bound)
        unsafe = np.flatnonzero((d[:-1] + d[1:] <= bound).any(axis=1))
        for i in unsafe:
            for s in range(samples[i] + 1, samples[i + 1]):
                if hit := self.collision_at(dense[s], int(i)):
                    return hit
        return None

    def _refined(self, waypoints: np.ndarray, d: np.ndarray, bound: np.ndarray) -> np.ndarray:
        """The clearances d (T, P) [m] of ``waypoints`` (T, 6) [rad], with the real geoms'
        distance where a pair's capsules overlap at an end of a segment that only such
        pairs leave unproven (``bound`` (T-1, P) [m]: how far each pair can close on each
        segment). The capsule of a short wide cylinder reaches far past it: the shoulder
        and the table overlap as capsules in every configuration (measured: -38 mm as
        capsules, +22 mm as cylinders), which left no segment provably free. The real
        distance is ``mj_geomDistance`` less ``model.opt.ccd_tolerance`` (its convex
        solver's tolerance, 1e-6 m by default); a segment that a pair with clear ends
        leaves unproven is checked sample by sample anyway, so it is not refined."""
        unproven = d[:-1] + d[1:] <= bound  # (T-1, P)
        overlap = (d <= 0.0)[:-1] | (d <= 0.0)[1:]
        only_overlaps = unproven.any(axis=1) & ~(unproven & ~overlap).any(axis=1)
        if not only_overlaps.any():
            return d
        d = d.copy()
        ends = np.zeros(len(d), dtype=bool)
        ends[:-1] |= only_overlaps
        ends[1:] |= only_overlaps
        model, data = self.model, self.data
        for k in np.flatnonzero(ends):
            pairs = np.flatnonzero(d[k] <= 0.0)
            data.qpos[self._qadr] = waypoints[k]
            mujoco.mj_kinematics(model, data)
            for i in pairs:
                a, b = self.pairs[i]
                exact = mujoco.mj_geomDistance(model, data, a, b, CLEARANCE_MARGIN, None)
                d[k, i] = max(d[k, i], exact - model.opt.ccd_tolerance - DISTANCE_SLACK)
        return d

    def collides(self, q: np.ndarray) -> bool:
        """Whether one configuration q (6,) [rad] has any contact."""
        return self._collide(q) > 0

    def _collide(self, q: np.ndarray) -> int:
        self.data.qpos[self._qadr] = q
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_collision(self.model, self.data)
        return self.data.ncon


def distance_model(model: mujoco.MjModel) -> mujoco.MjModel:
    """A copy of the planning model whose contacts give lower bounds on the distances of
    its geoms up to ``CLEARANCE_MARGIN``: every geom's margin that, the midphase off (its
    bounding volumes are the compiled ones, without the margin: most pairs within it then
    go unreported, measured), and each cylinder replaced by the capsule of its radius and
    half-height, which contains it: MuJoCo's general convex collider read cylinder
    distances up to 7 mm too far (measured against ``mj_geomDistance``), its capsule
    colliders are exact."""
    out = copy.deepcopy(model)
    out.geom_margin[:] = CLEARANCE_MARGIN
    out.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_MIDPHASE
    cylinder = out.geom_type == int(mujoco.mjtGeom.mjGEOM_CYLINDER)
    out.geom_type[cylinder] = mujoco.mjtGeom.mjGEOM_CAPSULE
    radius, half = out.geom_size[cylinder, 0], out.geom_size[cylinder, 1]
    out.geom_rbound[cylinder] = radius + half
    out.geom_aabb[cylinder, 5] = radius + half  # the box about it, z half-size
    return out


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


def reach_bounds(model: mujoco.MjModel, joints: list[int]) -> np.ndarray:
    """(J, ngeom) bound [m] on the distance of any point of each geom from each joint's
    axis, valid in every configuration: |joint anchor| + the body offsets from the joint's
    body down to the geom's body + |geom position| + the geom's bounding radius; 0 for
    geoms the joint does not move."""
    out = np.zeros((len(joints), model.ngeom))
    for r, j in enumerate(joints):
        top = model.jnt_bodyid[j]
        for g in range(model.ngeom):
            b, chain = model.geom_bodyid[g], 0.0
            while b != top and b != 0:
                chain += float(np.linalg.norm(model.body_pos[b]))
                b = model.body_parentid[b]
            if b == top:
                out[r, g] = (
                    np.linalg.norm(model.jnt_pos[j])
                    + chain
                    + np.linalg.norm(model.geom_pos[g])
                    + model.geom_rbound[g]
                )
    return out


def pair_reach(reach: np.ndarray, pairs: np.ndarray) -> np.ndarray:
    """(J, P) how far each joint's motion can bring the geoms of each pair together, per
    radian [m]: ``reach`` (J, ngeom, from ``reach_bounds``) of the geom it moves where a
    joint moves one geom of the pair only; 0 where it moves both (together) or neither."""
    a, b = reach[:, pairs[:, 0]], reach[:, pairs[:, 1]]
    return np.where(b > 0, 0.0, a) + np.where(a > 0, 0.0, b)
