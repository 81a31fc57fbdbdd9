"""The skewer: how fork tines pierce, hold and lose the flex tomato slice.

MuJoCo cannot pierce a flex (a thin tine only sinks into it), so piercing is modelled; the
forces follow the flesh (``rotclone_sim.physics.tissue``, constants in docs/physics.md):

- Every step the slice's own frame is fitted to its nodes, and each tine's embedded length
  ``L_i`` (its segment inside the slice) is measured in that frame, so nothing depends on
  how the slice is turned.
- The tines do not collide with the slice (``TINE_CONTYPE`` / ``TINE_CONAFFINITY``); the
  rest of the fork keeps its contacts with the slice's vertices.
- A *carrier* body rides on the tines: a child of the fork body at the tip frame with one
  slide joint along the tines. Its dry friction (``frictionloss``) is set every step to the
  hold of the flesh on the tines, ``f_l * sum(L_i)``: MuJoCo's own friction solve decides
  whether the captured material slides along them. A pierce that barely enters holds
  almost nothing.
- Every node body of the slice has a ``connect`` equality to the carrier, declared inactive.
  Each trilinear node stands for the material around it: half a cell across the slice, the
  whole thickness through it (axes of the slice frame). When a point of a tine inside the
  slice lies in a node's material and the tine is not moving across it faster than
  ``CUT_SPEED``, the node is captured by that tine: the connect's anchor is rewritten to the
  node's current place on the carrier and switched on (``data.eq_active``), so nothing snaps.
- A node whose material has slid past the tine tips, or whose tine has left the flesh, is
  released (``slip``) and may be captured again. When the force across a tine (summed
  over the nodes it holds) exceeds what the fracture toughness allows over its embedded
  length, ``G_c * L_i``, the flesh tears along it: its nodes are released (``tear``) and
  are never captured by that tine again.

Nothing is moved by hand and nothing is welded: the slice can be missed, slide off or tear
loose. ``Skewer`` rewrites ``model.eq_data`` of the capture connects and the carrier's
``dof_frictionloss``: one Skewer a model.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import mujoco
import numpy as np

from rotclone_sim.constants import TINE_LENGTH, TINE_OFFSETS
from rotclone_sim.errors import SceneError
from rotclone_sim.models.fork import T_MOUNT_TIP
from rotclone_sim.models.tomato import SLICE_CELLS, TomatoPreset, node_grid_shape
from rotclone_sim.physics.tissue import (
    RigidFit,
    embedded_lengths,
    friction_per_length,
    segment_box_intervals,
    union_length,
)
from rotclone_sim.transforms import quat_wxyz

CARRIER_NAME = "skewer_carrier"
"""Name of the carrier body inside the fork model (``fork/skewer_carrier`` once attached)."""
CARRIER_MASS = 1.0e-3
"""Carrier mass [kg], gravity-compensated; small against the slice (25 g)."""
TINE_CONTYPE = 2
"""contype of the tines: bit 2 only, so the slice (bit 1) passes through them."""
TINE_CONAFFINITY = 2
"""conaffinity of the tines. A board or table that the tines should touch needs bit 2 in its
conaffinity (for example 3)."""
CAPTURE_SOLREF = (0.004, 1.0)
"""Capture connects: time constant 2 timesteps, critically damped. On the node's small
effective mass softer settings act like weak springs (anchors drift mm in a tilt)."""
CAPTURE_SOLIMP = (0.95, 0.99, 0.001, 0.5, 2.0)
"""Capture connects: stiff impedance."""
CARRIER_ARMATURE = 0.02
"""Armature of the carrier slide [kg] (inertia without weight). MuJoCo softens the friction
constraint by the carrier's own inverse mass: with 1 g alone the friction acted as a viscous
drag (0.05 N at 5 cm/s, measured) and a firm slice crept off; with 20 g it sticks (0.2 mm/s
at half the hold limit)."""
FRICTION_SOLREF = (0.004, 1.0)
"""Carrier friction: stiff, so the captured material sticks below the hold limit."""
FRICTION_SOLIMP = (0.99, 0.999, 0.001, 0.5, 2.0)
"""Carrier friction impedance."""
SAMPLE_SPACING = 0.002
"""Spacing of the points along each tine tested against the slice [m] (cells are 13 mm
across and 8 mm thick)."""
CUT_SPEED = 0.005
"""A tine moving across the tissue faster than this [m/s] cuts through it instead of
engaging it: material is captured only where a tine rests in it or moves along itself."""

EventKind = Literal["capture", "slip", "tear"]


@dataclass(frozen=True)
class SkewerEvent:
    """One change of the skewer.

    Attributes:
        time: simulation time [s].
        kind: ``capture`` (node attached), ``slip`` (its cell slid past the tine tips) or
            ``tear`` (force across the tine above the tear limit).
        node: index of the node in the slice grid, (i, j, k).
        tine: tine whose point captured the node (0..3).
        force: force across the tine at release [N]; 0 for a capture.
    """

    time: float
    kind: EventKind
    node: tuple[int, int, int]
    tine: int
    force: float


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross product of (n, 3) arrays: ``np.cross``'s arithmetic without its
    axis handling (a tenth of its time on a few rows)."""
    a0, a1, a2 = a[:, 0], a[:, 1], a[:, 2]
    b0, b1, b2 = b[:, 0], b[:, 1], b[:, 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def _prefix(fork_body: str) -> str:
    """Namespace prefix of an attached fork body name (``fork/fork`` -> ``fork/``)."""
    return fork_body.rsplit("/", 1)[0] + "/" if "/" in fork_body else ""


def _node_names(slice_name: str) -> list[tuple[tuple[int, int, int], str]]:
    """Grid index and body name of every trilinear node of the slice."""
    nx, ny, nz = node_grid_shape()
    return [
        ((i, j, k), f"{slice_name}_{i}_{j}_{k}")
        for i in range(nx)
        for j in range(ny)
        for k in range(nz)
    ]


def add_skewer_constraints(
    root, preset: TomatoPreset, fork_body: str = "fork/fork", slice_name: str = "slice"
) -> None:
    """Add the carrier, the inactive capture connects and the tine collision bits.

    Call after the fork is attached and the slice added (``tomato.add_slice``).

    Args:
        root: dm_control ``mjcf.RootElement`` holding the fork body and the slice.
        preset: the slice (the carrier friction starts at 0: nothing is embedded).
        fork_body: full name of the fork body (``fork/fork`` when attached as ``fork``).
        slice_name: name of the slice flexcomp.
    """
    fork = root.find("body", fork_body)
    if fork is None:
        raise SceneError(
            f"add_skewer_constraints: no body {fork_body!r} in the model; pass "
            "fork_body as the attached fork's full body name, e.g. 'fork/fork'"
        )
    prefix = _prefix(fork_body)
    for i in range(len(TINE_OFFSETS)):
        tine = root.find("geom", f"{prefix}tine_{i}")
        if tine is None:
            raise SceneError(
                f"add_skewer_constraints: no geom {prefix}tine_{i}; the fork "
                "must come from rotclone_sim.models.fork.build_fork_mjcf"
            )
        tine.contype = TINE_CONTYPE
        tine.conaffinity = TINE_CONAFFINITY
    if root.find("flexcomp", slice_name) is None:
        raise SceneError(
            f"add_skewer_constraints: no flexcomp {slice_name!r}; call "
            "tomato.add_slice before adding the skewer"
        )
    carrier = fork.add(
        "body",
        name=CARRIER_NAME,
        pos=T_MOUNT_TIP[:3, 3],
        quat=quat_wxyz(T_MOUNT_TIP[:3, :3]),
        gravcomp=1,
    )
    carrier.add("inertial", pos=(0, 0, 0), mass=CARRIER_MASS, diaginertia=(1e-8, 1e-8, 1e-8))
    carrier.add(
        "joint",
        name=f"{CARRIER_NAME}_slide",
        type="slide",
        axis=(0, 0, 1),
        frictionloss=0.0,
        armature=CARRIER_ARMATURE,
        solreffriction=FRICTION_SOLREF,
        solimpfriction=FRICTION_SOLIMP,
    )
    for (i, j, k), body in _node_names(slice_name):
        root.equality.add(
            "connect",
            name=f"skewer_{slice_name}_{i}_{j}_{k}",
            body1=body,
            body2=carrier,
            anchor=(0, 0, 0),
            active="false",
            solref=CAPTURE_SOLREF,
            solimp=CAPTURE_SOLIMP,
        )


class Skewer:
    """Run-time state of the skewer: captures, slips and tears, one update a physics step.

    Args:
        model: compiled model built with ``add_skewer_constraints``.
        data: its data after ``mj_forward``, the slice at rest; the capture connects must be
            inactive (a fresh MjData).
        preset: the slice material (size, modulus, friction, toughness).
        fork_body: full name of the fork body.
        slice_name: name of the slice flexcomp.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        preset: TomatoPreset,
        fork_body: str = "fork/fork",
        slice_name: str = "slice",
    ) -> None:
        self.preset = preset
        self.friction_per_length = friction_per_length(preset.tissue_modulus, preset.steel_friction)
        self._fork = self._id(model, mujoco.mjtObj.mjOBJ_BODY, fork_body)
        self._carrier = self._id(model, mujoco.mjtObj.mjOBJ_BODY, _prefix(fork_body) + CARRIER_NAME)
        self._carrier_dof = model.body_dofadr[self._carrier]
        names = _node_names(slice_name)
        self._grid = [ijk for ijk, _ in names]
        self._nodes = np.array([self._id(model, mujoco.mjtObj.mjOBJ_BODY, b) for _, b in names])
        self._eqs = np.array(
            [
                self._id(model, mujoco.mjtObj.mjOBJ_EQUALITY, f"skewer_{slice_name}_{i}_{j}_{k}")
                for (i, j, k), _ in names
            ]
        )
        # Rest node positions in the slice's own frame (its wrapper body's), centred.
        wrapper = model.body_parentid[self._nodes[0]]
        R_wrapper = data.xmat[wrapper].reshape(3, 3)
        rest = (data.xpos[self._nodes] - data.xpos[wrapper]) @ R_wrapper
        self._rest = rest - rest.mean(axis=0)
        self._fit = RigidFit(self._rest)
        cell = (rest.max(axis=0) - rest.min(axis=0)) / np.array(SLICE_CELLS)
        # A node's material: half a cell around it across the slice, the whole thickness
        # through it (the slice is one cell thick), so a tine engages both faces together.
        self._reach = np.array([cell[0] / 2, cell[1] / 2, np.ptp(rest[:, 2])])
        n = int(round(TINE_LENGTH / SAMPLE_SPACING)) + 1
        z = np.linspace(-TINE_LENGTH, 0.0, n)
        self._samples_tip = np.array([(x, 0.0, zz) for x in TINE_OFFSETS for zz in z])
        self._tips_tip = np.array([(x, 0.0, 0.0) for x in TINE_OFFSETS])
        flat = {ijk: n for n, ijk in enumerate(self._grid)}
        top = node_grid_shape()[2] - 1
        self._partner = np.array([flat[(i, j, top - k)] for i, j, k in self._grid])
        """The node at the other face of each node's column (the slice is one cell thick)."""
        self._sample_tine = np.repeat(np.arange(len(TINE_OFFSETS)), n)
        self._node_dofs = model.body_dofadr[self._nodes][:, None] + np.arange(3)
        if np.any(model.body_dofnum[self._nodes] != 3):
            raise SceneError(
                "Skewer: slice nodes must have x, y, z slide joints; add the slice with "
                "tomato.add_slice"
            )
        self._eq_row = np.full(model.neq, -1)
        self._eq_row[self._eqs] = np.arange(len(self._eqs))
        self._far_reach = float(
            np.hypot(preset.diameter / 2, preset.thickness / 2)
            + np.hypot(0.5 * TINE_LENGTH, max(abs(o) for o in TINE_OFFSETS))
        )
        self._box_half = np.array([self._reach[0], self._reach[1], preset.thickness / 4])
        self._sign_rest = np.sign(self._rest[:, 2])
        self.reset(model, data)

    @staticmethod
    def _id(model: mujoco.MjModel, kind: mujoco.mjtObj, name: str) -> int:
        """Id of a named model element; SceneError when the model lacks it."""
        i = mujoco.mj_name2id(model, kind, name)
        if i < 0:
            raise SceneError(
                f"Skewer: the model has no {kind.name[6:].lower()} {name!r}; "
                "build it with skewer.add_skewer_constraints"
            )
        return i

    def reset(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Forget every capture and tear, switch the capture connects off, no friction."""
        data.eq_active[self._eqs] = 0
        model.dof_frictionloss[self._carrier_dof] = 0.0
        self.events: list[SkewerEvent] = []
        self._held = np.zeros(len(self._nodes), dtype=bool)
        self._tine = np.full(len(self._nodes), -1)
        self._torn = np.zeros((len(TINE_OFFSETS), len(self._nodes)), dtype=bool)
        self.embedded = np.zeros(len(TINE_OFFSETS))

    @property
    def captured_count(self) -> int:
        """Number of slice nodes held by the tines now."""
        return int(np.count_nonzero(self._held))

    @property
    def captured_nodes(self) -> list[tuple[int, int, int]]:
        """Grid indices of the nodes held now."""
        return [self._grid[n] for n in np.flatnonzero(self._held)]

    @property
    def hold_n(self) -> float:
        """Axial hold of the flesh on the tines now, ``f_l * sum(L_i)`` [N]."""
        return float(self.friction_per_length * self.embedded.sum())

    def tip_frame(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """World position (3,) and rotation (3, 3) of the fork tip frame."""
        R_fork = data.xmat[self._fork].reshape(3, 3)
        return data.xpos[self._fork] + R_fork @ T_MOUNT_TIP[:3, 3], R_fork @ T_MOUNT_TIP[:3, :3]

    def node_forces(self, data: mujoco.MjData) -> np.ndarray:
        """(n_nodes, 3) world force of each active capture connect on its node [N]."""
        forces = np.zeros((len(self._nodes), 3))
        # Equality rows come first (data.ne of them); a connect has three consecutive rows,
        # the x, y, z of its force on body1 in the world frame.
        node = self._eq_row[data.efc_id[: data.ne]]
        rows = np.flatnonzero(node >= 0)
        if rows.size:
            forces[node[rows[::3]]] = data.efc_force[rows].reshape(-1, 3)
        return forces

    def step_update(self, model: mujoco.MjModel, data: mujoco.MjData) -> list[SkewerEvent]:
        """Measure the embedded lengths, set the hold, release torn or slid-off nodes and
        capture newly pierced ones.

        Call once after every ``mj_step``. Returns the events of this step (also appended
        to ``events``).
        """
        tip, R_tip = self.tip_frame(data)
        nodes = data.xpos[self._nodes]
        axis = R_tip[:, 2]
        if not self._held.any() and self._far(tip - 0.5 * TINE_LENGTH * axis, nodes):
            self.embedded[:] = 0.0  # no tine can reach the slice: nothing to measure
            model.dof_frictionloss[self._carrier_dof] = 0.0
            return []
        R_slice, origin = self._fit(nodes)
        tips = tip + self._tips_tip @ R_tip.T
        self.embedded = self._embedded_lengths(
            tips, tips - TINE_LENGTH * axis, nodes, R_slice, origin
        )
        model.dof_frictionloss[self._carrier_dof] = self.hold_n
        new = self._release(data, tip, axis, nodes)
        if self.embedded.any():
            points = ((tip + self._samples_tip @ R_tip.T) - origin) @ R_slice
            new.extend(self._capture(model, data, points, (nodes - origin) @ R_slice, axis))
        self.events.extend(new)
        return new

    def _far(self, tine_middle: np.ndarray, nodes: np.ndarray) -> bool:
        """Whether every tine point lies farther from the slice than it can reach: the
        middle of the tines is beyond the slice's circumradius plus half a tine (and the
        widest tine offset) from the nodes' centroid."""
        return bool(np.linalg.norm(tine_middle - nodes.mean(axis=0)) > self._far_reach)

    def _embedded_lengths(
        self,
        tips: np.ndarray,
        roots: np.ndarray,
        nodes: np.ndarray,
        R_slice: np.ndarray,
        origin: np.ndarray,
    ) -> np.ndarray:
        """(n_tines,) length of each tine inside the flesh it has pierced [m].

        A tine holding nodes is inside their material: each held node stands for the
        flesh half a cell around it across the slice and from its face to the mid-plane
        through it, a box at the node's current place, so the length is that of the tine
        inside the union of its nodes' boxes and follows the material however the slice
        bends. The boxes lie in the slice frame, their normal along the node's column
        (top node minus bottom node) where the tine holds both. A tine holding nothing is
        cut with the slice's rest shape placed by the whole-slice fit (``R_slice``,
        ``origin``).
        """
        radius, half = self.preset.diameter / 2, self.preset.thickness / 2
        held = np.flatnonzero(self._held)
        tine = self._tine[held]
        lengths = np.zeros(len(TINE_OFFSETS))
        if len(np.unique(tine)) < len(TINE_OFFSETS):  # some tine holds nothing: the rest shape
            lengths = embedded_lengths(
                (roots - origin) @ R_slice, (tips - origin) @ R_slice, radius, half
            )
        if not held.size:
            return lengths
        # every held node at once (the boxes of all tines in one pass), then per tine the
        # union of its nodes' intervals
        sign = self._sign_rest[held]
        normal = np.repeat(R_slice[:, 2][None], len(held), axis=0)
        partner = self._partner[held]
        both = self._held[partner] & (self._tine[partner] == tine)
        column = nodes[held] - nodes[partner]
        column *= sign[:, None]  # bottom to top
        normal[both] = column[both] / np.linalg.norm(column[both], axis=1)[:, None]
        x = R_slice[:, 0] - (normal @ R_slice[:, 0])[:, None] * normal
        x /= np.linalg.norm(x, axis=1)[:, None]
        axes = np.stack([x, _cross(normal, x), normal], axis=-1)  # (n, 3, 3) columns
        inward = -sign[:, None] * normal * half / 2
        lo, hi = segment_box_intervals(
            roots[tine], tips[tine], nodes[held] + inward, axes, self._box_half
        )
        for i in np.unique(tine):
            mine = tine == i
            lengths[i] = union_length(lo[mine], hi[mine]) * TINE_LENGTH
        return lengths

    def _release(
        self, data: mujoco.MjData, tip: np.ndarray, axis: np.ndarray, nodes: np.ndarray
    ) -> list[SkewerEvent]:
        """Release the nodes slid past the tips, and every node of a tine whose across load
        beats ``G_c * L``; the latter stay torn from that tine."""
        held = np.flatnonzero(self._held)
        if not held.size:
            return []
        f = self.node_forces(data)[held]
        across = f - np.outer(f @ axis, axis)
        tines = self._tine[held]
        load = np.zeros((len(TINE_OFFSETS), 3))
        np.add.at(load, tines, across)
        tine_load = np.linalg.norm(load, axis=1)
        withdrawn = self.embedded <= 0.0  # the tine has left the flesh: its nodes slip off
        torn_tine = ~withdrawn & (tine_load > self.preset.toughness * self.embedded)
        # Past the tips by more than its material reaches along the tines: no tine point
        # lies in the node's material any more.
        past_tip = (nodes[held] - tip) @ axis > np.abs(axis) @ self._reach
        events = []
        for i in np.flatnonzero(torn_tine[tines] | withdrawn[tines] | past_tip):
            n, t = held[i], tines[i]
            kind: EventKind = "tear" if torn_tine[t] else "slip"
            data.eq_active[self._eqs[n]] = 0
            self._held[n] = False
            if kind == "tear":
                self._torn[t, n] = True
            events.append(SkewerEvent(data.time, kind, self._grid[n], int(t), float(tine_load[t])))
        return events

    def _in_cell(self, points: np.ndarray, nodes: np.ndarray) -> np.ndarray:
        """(n_points, n_nodes) whether each point lies in each node's material (slice frame)."""
        return np.all(np.abs(points[:, None, :] - nodes[None, :, :]) <= self._reach, axis=2)

    def _capture(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        points: np.ndarray,
        nodes: np.ndarray,
        axis: np.ndarray,
    ) -> list[SkewerEvent]:
        """Capture the free nodes whose material holds a point of a tine resting in the
        slice, never by a tine that tore from them. Points and nodes in the slice frame."""
        inside = (np.hypot(points[:, 0], points[:, 1]) < self.preset.diameter / 2) & (
            np.abs(points[:, 2]) < self.preset.thickness / 2
        )
        free = np.flatnonzero(~self._held)
        if not inside.any() or not free.size:
            return []
        points = points[inside]
        # only free nodes near the box of the points can hold one (a margin over the
        # exact test below, so no node it would accept is dropped)
        reach = self._reach + 1e-6
        near = np.all(
            (nodes[free] >= points.min(axis=0) - reach)
            & (nodes[free] <= points.max(axis=0) + reach),
            axis=1,
        )
        free = free[near]
        if not free.size:
            return []
        tines = self._sample_tine[inside]
        in_cell = self._in_cell(points, nodes[free]) & ~self._torn[tines][:, free]
        hit = np.flatnonzero(in_cell.any(axis=0))
        if not hit.size:
            return []
        # A tine moving across the tissue cuts through it: keep the nodes it rests in.
        sample = np.argmax(in_cell[:, hit], axis=0)
        world_points = self._samples_tip[inside][sample]
        tip, R_tip = self.tip_frame(data)
        world_points = tip + world_points @ R_tip.T
        v_fork = np.zeros(6)
        mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_BODY, self._fork, v_fork, 0)
        v_rel = (
            v_fork[3:]
            + np.cross(v_fork[:3], world_points - data.xpos[self._fork])
            - data.qvel[self._node_dofs[free[hit]]]
        )
        v_across = np.linalg.norm(v_rel - np.outer(v_rel @ axis, axis), axis=1)
        slow = v_across <= CUT_SPEED
        if not slow.any():
            return []
        mujoco.mj_kinematics(model, data)  # anchors from the current qpos, not the last step
        p_c = data.xpos[self._carrier]
        R_c = data.xmat[self._carrier].reshape(3, 3)
        events = []
        for col, smp in zip(hit[slow], sample[slow], strict=True):
            n = free[col]
            eq = self._eqs[n]
            model.eq_data[eq, 0:3] = 0.0
            model.eq_data[eq, 3:6] = R_c.T @ (data.xpos[self._nodes[n]] - p_c)
            data.eq_active[eq] = 1
            self._held[n] = True
            self._tine[n] = int(tines[smp])
            events.append(SkewerEvent(data.time, "capture", self._grid[n], int(self._tine[n]), 0.0))
        return events
