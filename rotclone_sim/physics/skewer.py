"""The skewer: the channels fork tines open in the flesh, the links that join flesh to tine,
and the laws that let the flesh follow, slide or be cut (physics model 6).

MuJoCo cannot pierce a flex (a thin tine only sinks into it), so the tines pass through the
slice (``models.fork.add_skewer``: no tine-slice contact) and their hold on the flesh is
modelled in the slice's own material coordinates (``physics.slice_material``), resolved
inside a cell:

- **A channel** is the flesh a tine has moved into along its own axis. Each step the tip's
  material point is located; where the tip has advanced along the tine into flesh this
  tine has not cut, material points are added to its channel every ``LINK_SPACING`` between
  the channel's front and the tip. Moving or turning a tine sideways never lengthens it.
- **A link** joins each channel point to the point of the tine it sits on: a spring (the
  flesh's stiffness per metre of channel, compliant) whose force is capped by the laws
  (``physics.tissue``): along the tine by the grip ``f_l`` per metre (beyond it the flesh
  slides: the link's place on the tine moves), across it by the fracture toughness
  ``G_c`` per metre (beyond it the tine cuts through that flesh: the link is gone and the
  tine never engages that flesh again). A channel point slid off the tine is released:
  its flesh lies past the tip and its place on the tine slides past the tip too. (The
  links are softer than the flesh where the stability limit binds, ``STABLE_STIFFNESS``:
  their stretch alone, as when they turn from the pierce's drag to the lift's load, carries
  flesh points past the tip that still hold.)
- **Forces**: the springs are explicit (``data.xfrc_applied``, by the trilinear weights; the
  opposite force and moment on the fork), their damping implicit (``physics.link_damping``).
  Whatever else carries the slice is a MuJoCo contact of the fork body.

Nothing is welded or moved by hand; call ``Skewer.step_update`` after every ``mj_step``.
"""

from __future__ import annotations

import mujoco
import numpy as np

from rotclone_sim.constants import TINE_LENGTH, TINE_OFFSETS, TINE_RADIUS
from rotclone_sim.errors import SceneError
from rotclone_sim.models.tomato import TomatoPreset
from rotclone_sim.physics.link_damping import LINK_DAMPING_RATIO, LinkDamping
from rotclone_sim.physics.skewer_links import link_step, node_stiffness
from rotclone_sim.physics.skewer_step import (
    EventKind,
    HoldStep,
    MotionTracker,
    SkewerEvent,
    TineMotion,
    centre_distance,
    hold_step,
)
from rotclone_sim.physics.slice_material import SliceMaterial, rows
from rotclone_sim.physics.tissue import cut_per_length, friction_per_length

LINK_SPACING = 0.00025
"""Channel points along a tine [m]: 32 over the 8 mm slice (one flex cell): 0.25 mm depth."""
STABLE_STIFFNESS = 1.0
"""The links are as stiff as the flesh around a tine (``Skewer.link_stiffness``) but, together
on a node, no stiffer than this times ``m_node / h^2``: ``h`` the stiffness step (the model's
2 ms unless a run says otherwise), ``m_node`` the node's mass, at most at ``FLESH_DENSITY``.
The limit is the model flesh's, not that of a run's step or of a mass a run gives the slice.
The springs are explicit (written after a step, applied in the next): at 3x, undamped, a
node rang at 5 mm/s at rest (measured in model 3)."""
FLESH_DENSITY = 1000.0
"""Density of tomato flesh [kg/m^3] (facts.md: about 1000-1050; 0.95-1.0 g/cm^3). A slice
denser than this (mass x2: 1830) keeps the links of flesh of this density: in model 3 the
stiffer links of heavier nodes rang past their caps in the tilt (mass x2 tore at 5.5 mm)."""
DRIVE_SPEED = 2.0e-3
"""A channel opens only where the fork drives a tine forward along itself faster than this
[m/s]. Opening flesh takes a crack as wide as the tine at the tip, ``G_c D`` (0.39 N a tine
for tomato): the arm pierces that hard, the slice's own relaxation onto a tine at rest does
not, nor does the jitter of a tracked path. (The shipped pierce covers all but its last
0.05 mm above this speed.)"""
GROW_REACH = 0.010
"""Where the fork drives its tips along the tines while every tip lies more than this [m]
outside the nodes' bounding box (so outside the flesh), no channel can start or grow: the
tips' material points are not located, and each channel starts where its tip is next
(as when the fork is far), the same channels as locating them: a tip reaches the flesh
only through steps nearer than this, where its last point outside is located. Only a tip
crossing it in one step (5 m/s at the 2 ms step) would start its channel one step late;
the shipped take moves a tip at most 0.25 mm and a node 0.74 mm a step (measured, the
nominal firm pickup)."""


class Skewer:
    """The channels of the four tines and their links, updated once a physics step.

    Args:
        model: compiled model with the fork (``fork/fork``, site ``fork/tip``) and a
            trilinear flex slice (``tomato.add_slice``).
        data: its data after ``mj_forward``, the slice at rest.
        preset: the slice's flesh (modulus, steel friction, toughness).
        link_stiffness: stiffness of the flesh around a tine per metre of channel
            [N/m / m]; None: the flesh modulus ``E`` (a rod held in an elastic medium meets
            a force per length and displacement of the order of E).
        stiffness_step: the step ``h`` of the links' stability limit [s] (None: the
            model's step).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        preset: TomatoPreset,
        link_stiffness: float | None = None,
        stiffness_step: float | None = None,
    ) -> None:
        self.preset = preset
        self.grip_per_length = friction_per_length(preset.tissue_modulus, preset.steel_friction)
        """Most axial force one metre of channel takes before the flesh slides [N/m]."""
        self.cut_per_length = cut_per_length(preset.toughness)
        """Most across force one metre of channel takes before the tine cuts it [N/m]."""
        self.link_stiffness = float(
            preset.tissue_modulus if link_stiffness is None else link_stiffness
        )
        self.material = SliceMaterial(model, data)
        self._node_rows = rows(self.material.nodes)
        self._fork = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "fork/fork")
        self._tip_site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "fork/tip")
        if self._fork < 0 or self._tip_site < 0:
            raise SceneError("Skewer: the model has no body fork/fork or site fork/tip")
        self._tine_x = np.array(TINE_OFFSETS, float)
        """(4,) the tines' offsets from the tip frame's origin along its x [m]."""
        self._node_mass = self.material.node_masses(model)
        h = model.opt.timestep if stiffness_step is None else stiffness_step
        flesh = min(1.0, FLESH_DENSITY / preset.density)
        self.damping = LinkDamping(model, self.material, self._node_mass)
        """The links' damping: the slice nodes' dof damping against the tines."""
        self._stable = STABLE_STIFFNESS * self._node_mass * flesh / h**2
        """(n_nodes,) most link stiffness a node takes at this step [N/m]."""
        self._far = float(np.hypot(self.material.radius, self.material.half_thickness)) + (
            np.hypot(TINE_LENGTH, max(abs(o) for o in TINE_OFFSETS))
        )
        self.reset(data)

    def reset(self, data: mujoco.MjData) -> None:
        """Forget every channel and cut; no skewer forces."""
        self.events: list[SkewerEvent] = []
        n = len(TINE_OFFSETS)
        self.tine = np.zeros(0, int)
        """(n_links,) tine of each channel point."""
        self._per_tine = [0] * n
        """Channel points of each tine (``_count``)."""
        self.embedded_length = 0.0
        """Total engaged channel length [m] (``length``'s sum)."""
        self.u = np.zeros((0, 3))
        """(n_links, 3) material coordinates of each channel point."""
        self.anchor = np.zeros((0, 3))
        """(n_links, 3) where each channel point sits on its tine, in the tip frame [m]: z is
        minus the distance from the tips, x and y its offset from the tine's axis."""
        self.length = np.zeros(0)
        """(n_links,) channel length each point stands for [m]."""
        self._idx = np.zeros((0, 8), int)
        self._w = np.zeros((0, 8))
        self._k, self._node_stiffness = np.zeros(0), np.zeros(len(self._stable))
        self._cut = [np.zeros((0, 3)) for _ in range(n)]
        self._entry: list[np.ndarray | None] = [None] * n
        """Per tine: where its channel would start (the tip's last material point outside
        the flesh), then the channel's front (its deepest point)."""
        self.force = np.zeros((0, 3))
        """(n_links, 3) force of each link on the flesh, world frame [N]."""
        self.node_force = np.zeros((len(self.material.nodes), 3))
        """(n_nodes, 3) skewer force on each node of the slice, world frame [N]: the springs
        and ``damping.force``; the fork takes the opposite."""
        self.damping.off()
        data.xfrc_applied[self._node_rows] = 0.0
        data.xfrc_applied[self._fork] = 0.0
        self._none_written = True
        self._motion = MotionTracker()
        self._viewed: mujoco.MjData | None = None

    @property
    def embedded(self) -> np.ndarray:
        """(4,) engaged channel length of each tine [m]."""
        return np.bincount(self.tine, self.length, minlength=len(TINE_OFFSETS))

    @property
    def captured_count(self) -> int:
        """Channel points engaged now."""
        return len(self.tine)

    def tip_frame(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """World position (3,) and rotation (3, 3) of the fork tip frame (z along the tines,
        out of the tips)."""
        return data.site_xpos[self._tip_site].copy(), data.site_xmat[self._tip_site].reshape(3, 3)

    def lift_n(self) -> float:
        """Upward force of the links on the slice now [N]: springs and damping."""
        return float(self.force[:, 2].sum() + self.damping.force[:, 2].sum())

    def step_update(self, model: mujoco.MjModel, data: mujoco.MjData) -> list[SkewerEvent]:
        """Apply the laws to every link, grow the channels, and write the forces for the
        next step. Returns the events of this step (also appended to ``events``)."""
        tip, R_tip, nodes = self._read(data)
        if not len(self.tine) and centre_distance(tip, nodes) > self._far:
            self._entry = [None] * len(TINE_OFFSETS)
            self._write_none(data)
            return []
        dt = self._motion.dt(data.time)
        step = self._step(data, tip, R_tip, nodes, dt)
        new: list[SkewerEvent] = []
        if not len(self.tine):
            self._write_none(data)
        elif step.dropped:
            new += self._drop(
                data, step, R_tip, nodes, TineMotion(tip, step.R_step, self._motion.before[0], dt)
            )
        else:
            self._apply(data, *step[10:16])
        self._motion.advance(data.time)
        driven = step.driven.tolist()
        if True in driven:
            new += self._grow(data, step.tips, R_tip, nodes, driven)
        else:  # nothing can grow: a channel starts anew where driving does
            self._restart_empty_channels()
        self.events.extend(new)
        return new

    def _read(self, data) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The tip frame's position (3,) and rotation (3, 3), the nodes' positions (n_nodes,
        3) now: views of ``data`` taken once (the nodes copied where one is pinned; the
        fork's centre of mass ``_fork_com`` beside them)."""
        if data is not self._viewed:
            self._viewed, self._fork_com = data, data.xipos[self._fork]
            self._views = (
                data.site_xpos[self._tip_site], data.site_xmat[self._tip_site].reshape(3, 3),
                self.material.node_view(data),
            )  # fmt: skip
        tip, R_tip, nodes = self._views
        return tip, R_tip, self.material.node_positions(data) if nodes is None else nodes

    def _step(self, data, tip, R_tip, nodes, dt: float) -> HoldStep:
        """``skewer_step.hold_step`` on the links now, ``dt`` [s] after the last frame: the
        tips, the trial springs within the grip beside the damping, the links the laws drop
        (slides write ``anchor`` in place), the kept links' forces where none is dropped,
        and the driven tips."""
        return HoldStep(*hold_step(
            tip, R_tip, self._tine_x, nodes, self._idx, self._w, self.tine, self.anchor,
            self._k, self._node_stiffness, self.grip_per_length, self.cut_per_length,
            self.length, TINE_LENGTH, self.damping.force, self._fork_com, self._node_mass,
            LINK_DAMPING_RATIO, self.material.grid_velocities(data), self.material.R_rest,
            *self._motion.before, dt, *self._motion.now, DRIVE_SPEED,
        ))  # fmt: skip

    def _drop(self, data, step: HoldStep, R_tip, nodes, motion) -> list[SkewerEvent]:
        """Drop the links the laws tore or slid off, then the kept links' forces from their
        trial springs (at this step's stiffness: the rest restiffen from the next) over the
        fork's ``motion`` (``TineMotion``)."""
        k, keep = self._k, ~(step.torn | step.slipped)
        events = self._remove(data, step.torn, step.slipped, step.across_per_m)
        if not len(self.tine):
            self._write_none(data)
            return events
        k = k[keep]
        self._apply(data, *link_step(
            step.r_along[keep], step.r_across[keep], k, self._idx, self._w, step.tips,
            self.tine, self.anchor, R_tip, step.lo[keep], step.hi[keep],
            self.cut_per_length * self.length, self._fork_com,
            self.grip_per_length * self.length,
            node_stiffness(k, self._idx, self._w, len(self._stable)), self._node_mass,
            LINK_DAMPING_RATIO, self.material.node_velocities(data), nodes, *motion,
        ))  # fmt: skip
        return events

    def _apply(self, data, force, node_force, applied, fork_applied, rate, damping) -> None:
        """Write the links' forces (``link_step``'s results) for the next step."""
        self.force, self.node_force = force, node_force
        self.damping.set(rate, damping)
        data.xfrc_applied[self._node_rows, :3] = applied
        data.xfrc_applied[self._fork] = fork_applied
        self._none_written = False

    def _remove(self, data, torn, slipped, across_per_m) -> list[SkewerEvent]:
        """Drop torn and slipped links (n_links,) bool; torn flesh is remembered as cut for
        its tine."""
        events = []
        kinds: tuple[tuple[EventKind, np.ndarray], ...] = (
            ("tear", torn),
            ("slip", slipped & ~torn),
        )
        for kind, mask in kinds:
            for i in np.unique(self.tine[mask]):
                mine = mask & (self.tine == i)
                if kind == "tear":
                    self._cut[i] = np.vstack([self._cut[i], self.u[mine]])
                force = float(across_per_m[mine].max()) if kind == "tear" else 0.0
                events.append(
                    SkewerEvent(data.time, kind, int(i), float(self.length[mine].sum()), force)
                )
        self._select(~(torn | slipped))
        self._restart_empty_channels()
        return events

    def _restart_empty_channels(self) -> None:
        """A tine with no channel points starts a new channel where its tip is next."""
        for i, count in enumerate(self._per_tine):
            if not count:
                self._entry[i] = None

    def _count(self) -> None:
        """Count each tine's channel points and the channel length again (after the links
        changed)."""
        self._per_tine = np.bincount(self.tine, minlength=len(TINE_OFFSETS)).tolist()
        self.embedded_length = float(self.length.sum())

    def _select(self, keep: np.ndarray) -> None:
        """Keep only the links ``keep`` (n_links,) bool."""
        self.tine, self.u, self.anchor = self.tine[keep], self.u[keep], self.anchor[keep]
        self.length, self._idx, self._w = self.length[keep], self._idx[keep], self._w[keep]
        self._count()
        self._stiffen()

    def _stiffen(self) -> None:
        """Each link's stiffness [N/m]: the flesh's per metre times its length, scaled down
        where the links on one node together would pass ``STABLE_STIFFNESS``."""
        k = self.link_stiffness * self.length
        load = node_stiffness(k, self._idx, self._w, len(self._stable))
        scale = np.minimum(1.0, self._stable / np.maximum(load, 1e-300))
        touched = np.where(self._w > 0.0, scale[self._idx], 1.0)
        self._k = k * touched.min(axis=1) if len(k) else k
        self._node_stiffness = node_stiffness(self._k, self._idx, self._w, len(self._stable))

    def _write_none(self, data) -> None:
        """No links: no skewer forces on the flesh or the fork (written once until forces
        are written again)."""
        if self._none_written:
            return
        self._none_written = True
        self.force = np.zeros((0, 3))
        self.node_force = np.zeros((len(self._stable), 3))
        self.damping.off()
        data.xfrc_applied[self._node_rows, :3] = 0.0
        data.xfrc_applied[self._fork] = 0.0

    def _grow(self, data, tips, R_tip, nodes, driven: list[bool]) -> list[SkewerEvent]:
        """Add channel points where the fork drives a tip (``driven``, per tine) along its
        tine into uncut flesh."""
        if self.material.outside(tips, nodes, GROW_REACH):
            self._entry = [None] * len(TINE_OFFSETS)
            return []
        fit = self.material.rigid_fit(nodes)
        tip_u = self.material.locate(tips, nodes, fit)
        axis_rest = fit[0].T @ R_tip[:, 2]  # the tines, at rest
        located = np.isfinite(tip_u).all(axis=1)
        inside = (self.material.depth(np.where(located[:, None], tip_u, 0.5)) > 0.0).tolist()
        events = []
        for i in range(len(TINE_OFFSETS)):
            now = tip_u[i]
            if not located[i]:
                self._entry[i] = None
                continue
            if not inside[i] or self._entry[i] is None:
                self._entry[i] = now  # outside: where a channel would start
                continue
            if not driven[i]:
                if not self._per_tine[i]:
                    self._entry[i] = now  # a new channel would start here
                continue
            added = self._extend(i, now, tips[i], R_tip, nodes, axis_rest)
            if added > 0:
                events.append(SkewerEvent(data.time, "capture", i, added, 0.0))
        return events

    def _extend(self, i, now, tip, R_tip, nodes, axis_rest) -> float:
        """Channel points of tine ``i`` from its front (or where it entered) to the tip's
        material point ``now``; the length added [m]. The advance is measured in the flesh
        (its rest metric) along the tine (``axis_rest``: the tine's direction in the rest
        frame): flesh bulging sideways past a tine is not channel."""
        front_u = self._entry[i]
        rest = self.material.rest_point(np.stack([front_u, now]))
        step = rest[1] - rest[0]
        advance = float(step @ axis_rest)
        if advance < LINK_SPACING:
            return 0.0
        if np.linalg.norm(step - advance * axis_rest) > TINE_RADIUS:
            self._entry[i] = now  # the tip moved across the flesh: a cut, not a channel
            return 0.0
        n = int(advance // LINK_SPACING)
        u = front_u + ((np.arange(n) + 1.0) / n)[:, None] * (now - front_u)
        inside = self.material.depth(u) > 0.0
        if self._cut[i].size:
            cut = self.material.rest_point(self._cut[i])
            gap = np.linalg.norm(self.material.rest_point(u)[:, None, :] - cut[None], axis=2)
            inside &= gap.min(axis=1) > TINE_RADIUS
        self._entry[i] = now  # the new front
        if not inside.any():
            return 0.0
        u = u[inside]
        p = self.material.positions(u, nodes)
        idx, w = self.material.weights(u)
        self.tine = np.concatenate([self.tine, np.full(len(u), i)])
        self.u = np.vstack([self.u, u])
        self.anchor = np.vstack([self.anchor, (p - tip) @ R_tip])  # in the tip frame
        self.length = np.concatenate([self.length, np.full(len(u), advance / n)])
        self._idx, self._w = np.vstack([self._idx, idx]), np.vstack([self._w, w])
        self.force = np.vstack([self.force, np.zeros((len(u), 3))])  # no force until next step
        self._count()
        self._stiffen()
        return float(len(u) * advance / n)
