"""What a run of the skewer physics measures and how its outcome is decided: the same for
the arm's pickup (``physics.pickup``) and the fork rig (``physics.rig``).

The carried fraction is the upward force of the fork on the slice, the skewer's links
(``Skewer.lift_n``) plus a MuJoCo contact sensor between the fork's subtree and the slice's
wrapper body (``reduce="netforce"``), over the weight, averaged over the last ``AVERAGE_S``
of the run. Outcomes (``OUTCOMES``): ``held`` (at least ``HELD_FRACTION`` carried),
``dropped`` (it left the board but the fork does not carry it), ``missed`` (it never left
the board), ``unstable`` (MuJoCo warned or diverged). Success is ``held``.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import mujoco
import numpy as np

from rotclone_sim.constants import BOARD_TOP_Z, TINE_LENGTH, TINE_OFFSETS, TINE_RADIUS
from rotclone_sim.models.fork import add_skewer
from rotclone_sim.physics.skewer import Skewer, SkewerEvent
from rotclone_sim.physics.slice_probe import SliceProbe
from rotclone_sim.physics.tissue import STANDARD_GRAVITY

HELD_FRACTION = 0.9
"""Carried fraction of the weight that counts as held (the benchmark's definition). A
slice on the fork measures 0.99-1.01 and one on the board 0.00 (tests/test_pickup.py), so
the rule separates the two by a wide margin."""
AVERAGE_S = 0.5
"""Window at the end of the run over which the forces are averaged [s]."""
LEFT_BOARD_M = 0.002
"""Rise of the slice's lowest vertex above the board that counts as having left it [m]
(the vertices rest 0.25 mm into the board, measured)."""
OUTCOMES = ("held", "dropped", "missed", "unstable")
EVERY = 10
"""Steps between two measurements of the slice's bend, its largest contact force and the
fork body's penetration (they change slowly; 20 ms at the 2 ms step)."""
FORK_SENSOR = "fork_on_slice"
"""Contact sensor: net force of the fork's subtree on the slice's wrapper, world frame."""


def add_fork_physics(root) -> None:
    """Make a scene's fork a skewer (``fork.add_skewer``: the tines' collision bits) and
    add the ``FORK_SENSOR`` contact sensor that the outcome's force balance reads.

    Args:
        root: dm_control ``mjcf.RootElement`` with the fork attached under the prefix
            ``fork`` and a flex slice (``tomato.add_slice``: body ``slice_wrapper``).
    """
    add_skewer(root)
    root.sensor.add(
        "contact",
        name=FORK_SENSOR,
        subtree1="fork/fork",
        subtree2="slice_wrapper",
        data="force",
        reduce="netforce",
    )


@dataclass(frozen=True)
class Balance:
    """The forces on the slice, averaged over the last ``AVERAGE_S`` of the run [N].

    Attributes:
        links_up_n: upward force of the skewer's links.
        contact_up_n: upward net force of the fork body's contacts.
        contact_down_n: the downward parts of the fork body's contacts (>= 0).
        expected_n: ``m (g + a_z)``, the slice's weight plus its measured vertical inertia.
    """

    links_up_n: float
    contact_up_n: float
    contact_down_n: float
    expected_n: float

    @property
    def net_ratio(self) -> float:
        """Net upward force of the fork over ``m (g + a_z)`` (1 in a steady hold)."""
        return (self.links_up_n + self.contact_up_n) / self.expected_n

    def to_json(self) -> dict:
        return {**dataclasses.asdict(self), "net_ratio": self.net_ratio}


@dataclass(frozen=True)
class PickupResult:
    """What happened to the slice.

    Attributes:
        outcome: one of ``OUTCOMES`` (see the module docstring).
        success: the outcome is ``held``.
        carried_fraction: upward force of the fork on the slice over its weight, averaged
            over the last ``AVERAGE_S``.
        over_footprint: the centre of mass projects onto the tines' rectangle at the end
            (a slice lying on the tines; one hanging below them from its channels need not).
        max_embedded_m: largest total channel length of the four tines over the run [m].
        embedded_at_end_m: total channel length at the end [m].
        embedded_at_lift_m: total channel length when the slice left the board [m] (what
            then carries it), or None.
        slice_height_m: slice centre of mass above the board top at the end [m].
        slice_to_tip_m: slice centre of mass to the fork tip at the end [m].
        captured_at_end: channel points engaged at the end.
        stayed_captured: some channel point was engaged at every step of the hold.
        left_board_s: time the slice's lowest vertex rose 2 mm above the board [s], or None.
        peak_bend_m: largest deviation of a slice vertex from the plane fitted through all
            of them, over the run [m] (0 for a flat slice).
        slips, tears, captures: skewer events of each kind (one per tine and step).
        max_contact_force_n: largest normal force of a contact on the slice [N].
        fork_penetration_m: deepest reach of the fork body (palm, neck, handle) into the
            slice's flesh over the run, in its material coordinates [m].
        balance: the forces on the slice over the averaging window (``Balance``).
        max_tracking_error_rad: largest |q - q_ref| of the arm while tracking [rad] (0 on
            the rig).
        warnings: MuJoCo warnings raised, by name (a warning fails the run).
        sim_time_s: simulated time [s]; wall_s: wall time of the physics [s].
        slice_xy: where the slice centre lay at the start (x, y) [m].
        events: every skewer event.
    """

    outcome: str
    success: bool
    carried_fraction: float
    over_footprint: bool
    max_embedded_m: float
    embedded_at_end_m: float
    embedded_at_lift_m: float | None
    slice_height_m: float
    slice_to_tip_m: float
    captured_at_end: int
    stayed_captured: bool
    left_board_s: float | None
    peak_bend_m: float
    slips: int
    tears: int
    captures: int
    max_contact_force_n: float
    fork_penetration_m: float
    balance: Balance
    max_tracking_error_rad: float
    warnings: dict[str, int]
    sim_time_s: float
    wall_s: float
    slice_xy: tuple[float, float]
    events: tuple[SkewerEvent, ...] = field(repr=False)

    @property
    def real_time_factor(self) -> float:
        return self.sim_time_s / self.wall_s if self.wall_s > 0 else float("nan")

    def to_json(self) -> dict:
        skip = {"balance", "slice_xy", "events"}
        doc = {
            f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name not in skip
        }
        doc["balance"] = self.balance.to_json()
        doc["slice_xy"] = list(self.slice_xy)
        doc["real_time_factor"] = self.real_time_factor
        doc["events"] = [
            {
                "time_s": e.time,
                "kind": e.kind,
                "tine": e.tine,
                "length_m": e.length,
                "force_n_per_m": e.force,
            }
            for e in self.events
        ]
        return doc


def over_footprint(com: np.ndarray, tip: np.ndarray, R_tip: np.ndarray) -> bool:
    """Whether a point projects onto the tines' rectangle in their plane: across within the
    outer tines' edges, along between the roots and the tips (tip frame: z along the tines,
    y the face normal)."""
    x, _, z = R_tip.T @ (com - tip)
    half_width = max(abs(o) for o in TINE_OFFSETS) + TINE_RADIUS
    return bool(abs(x) <= half_width and -TINE_LENGTH <= z <= 0.0)


class Measurements:
    """What a run measures, updated after every physics step (``after_step``), turned into
    a ``PickupResult`` at the end (``result``).

    Args:
        model, data: the run's model and data (after ``mj_forward``, the slice at rest).
        skewer: the run's skewer; end_s: when the run ends [s]; hold_from_s: when the hold
            starts [s] (the skewer must hold something from then on).
    """

    def __init__(self, model, data, skewer: Skewer, end_s: float, hold_from_s: float) -> None:
        self.skewer, self.probe = skewer, SliceProbe(model, data)
        self._sensor_z = model.sensor(FORK_SENSOR).adr[0] + 2
        self._vertex_z = self.probe.vertices(data)[:, 2]  # a view: follows the data
        self._left_z = BOARD_TOP_Z + LEFT_BOARD_M  # the lowest vertex above it: left the board
        self._average_from = end_s - AVERAGE_S
        self._hold_from = hold_from_s
        self._dt = model.opt.timestep
        self._step = 0
        mass = float(self.probe.node_mass.sum())
        self.weight = mass * STANDARD_GRAVITY
        self._sums = np.zeros(5)  # steps, links, contact, contact down, m (g + a_z)
        self._v_before: float | None = None
        self.stayed = True
        self.left_board: float | None = None
        """When the slice left the board [s]."""
        self.at_lift: float | None = None
        """Channel length when it left [m]."""
        self.peak_bend = self.max_force = self.deepest = self.max_embedded = 0.0

    def after_step(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Record the step just taken (call after ``Skewer.step_update``)."""
        self.max_embedded = max(self.max_embedded, self.skewer.embedded_length)
        if data.time >= self._hold_from and self.skewer.captured_count == 0:
            self.stayed = False
        if data.time >= self._average_from - 1e-9:
            self._average(model, data)
        if self.left_board is None and np.minimum.reduce(self._vertex_z) > self._left_z:
            self.left_board = float(data.time)
            self.at_lift = self.skewer.embedded_length
        if self._step % EVERY == 0:
            self.peak_bend = max(self.peak_bend, self.probe.bend(data))
            self.max_force = max(self.max_force, self.probe.contact_forces(data)[1])
            self.deepest = max(self.deepest, self.probe.fork_penetration(data))
        self._step += 1

    def _average(self, model, data) -> None:
        """The forces of the step just taken (its start state): links, the contact sensor,
        the contacts' downward parts, and m (g + a_z) from the slice's velocity change."""
        mass = float(model.body_mass[self.probe.nodes].sum())  # a load test may raise it
        v_z = float(self.probe.com_velocity(data)[2])
        if self._v_before is not None:
            down, _ = self.probe.contact_forces(data)
            a_z = (v_z - self._v_before) / self._dt
            self._sums += (
                1.0,
                self.skewer.lift_n(),
                data.sensordata[self._sensor_z],
                down,
                mass * (STANDARD_GRAVITY + a_z),
            )
            self.weight = mass * STANDARD_GRAVITY
        self._v_before = v_z

    def balance(self) -> Balance:
        n = max(self._sums[0], 1.0)
        return Balance(*(float(x) for x in self._sums[1:] / n))

    def result(self, data, slice_xy, wall_s: float, tracking_error: float = 0.0) -> PickupResult:
        """The outcome and the figures of the finished run."""
        com = self.probe.com(data)
        tip, R_tip = self.skewer.tip_frame(data)
        warnings = {
            mujoco.mjtWarning(i).name: int(n) for i, n in enumerate(data.warning.number) if n
        }
        balance = self.balance()
        carried = (balance.links_up_n + balance.contact_up_n) / self.weight
        if warnings or not np.isfinite(data.qpos).all():
            outcome = "unstable"
        elif carried >= HELD_FRACTION:
            outcome = "held"
        else:
            outcome = "dropped" if self.left_board is not None else "missed"
        events = tuple(self.skewer.events)
        return PickupResult(
            outcome=outcome,
            success=outcome == "held",
            carried_fraction=float(carried),
            over_footprint=over_footprint(com, tip, R_tip),
            max_embedded_m=self.max_embedded,
            embedded_at_end_m=float(self.skewer.length.sum()),
            embedded_at_lift_m=self.at_lift,
            slice_height_m=float(com[2] - BOARD_TOP_Z),
            slice_to_tip_m=float(np.linalg.norm(com - tip)),
            captured_at_end=self.skewer.captured_count,
            stayed_captured=self.stayed,
            left_board_s=self.left_board,
            peak_bend_m=self.peak_bend,
            slips=sum(e.kind == "slip" for e in events),
            tears=sum(e.kind == "tear" for e in events),
            captures=sum(e.kind == "capture" for e in events),
            max_contact_force_n=self.max_force,
            fork_penetration_m=self.deepest,
            balance=balance,
            max_tracking_error_rad=tracking_error,
            warnings=warnings,
            sim_time_s=float(data.time),
            wall_s=wall_s,
            slice_xy=(float(slice_xy[0]), float(slice_xy[1])),
            events=events,
        )
