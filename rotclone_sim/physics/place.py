"""What a pick-and-place measures after the pickup, and the rule of its outcome ``placed``.

A place run is a pickup (``physics.outcome``, measured up to the end of the take) followed by
the place phase (``motion.place``: carry, turn the prongs vertical above the plate, hold,
retreat) and a still ``SETTLE_S``. Over the last ``AVERAGE_S`` of the run ``PlaceMeasure``
averages the fork's upward force on the slice (the skewer's links and the fork body's
contacts, as the pickup does) and the support of the plate, the board and the table (MuJoCo
contact sensors ``SUPPORT_SENSORS``), each over the slice's weight, and the largest speed of
the slice's centre of mass. The outcome (``PLACE_OUTCOMES``, the first that applies):

- ``unstable``: MuJoCo warned or the state diverged;
- ``not_carried``: the pickup did not hold the slice at the end of the take (carried
  fraction below ``HELD_FRACTION``): whatever then lies on the plate was not placed there;
- ``kept``: the fork still carries at least ``RELEASED_FRACTION`` of the weight;
- ``off_plate``: it left the fork but the plate does not bear ``RESTING_FRACTION`` of its
  weight, or the board or table bears ``RELEASED_FRACTION`` or more (it landed elsewhere);
- ``moving``: on the plate but its centre of mass still moves faster than ``SETTLED_SPEED``;
- ``placed``: it left the fork, rests on the plate alone and has stopped.

Reported with it: the landing point's distance from the target (the centre of mass, in the
plate's plane), the slice's tilt (its face normal from the vertical, by a rigid fit of its
nodes), whether it landed face down and whether it is folded (``FOLDED_BEND``), and when it
left the fork (the last channel point released) after the turn began, with the tines'
angle from the horizontal then.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import mujoco
import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from rotclone_sim.models.plate import PLATE_GEOM
from rotclone_sim.models.tomato import TomatoPreset
from rotclone_sim.motion.place import PlaceMotion
from rotclone_sim.motion.takes import min_jerk
from rotclone_sim.physics.outcome import AVERAGE_S, FORK_SENSOR, HELD_FRACTION, PickupResult
from rotclone_sim.physics.skewer import Skewer
from rotclone_sim.physics.slice_probe import SliceProbe
from rotclone_sim.physics.statics import N_TINES
from rotclone_sim.physics.tissue import STANDARD_GRAVITY, friction_per_length

PLACE_OUTCOMES = ("placed", "kept", "off_plate", "moving", "not_carried", "unstable")
RELEASED_FRACTION = 0.05
"""Most of the weight the fork may still bear for the slice to have left it. A released
slice measures 0.000 (no channel point left, no contact with the fork body) and one still on
the tines 1.00 (the 45 deg turn, measured: ``tests/test_place.py``); the bound is half the
pickup's 10 % margin below held, so that a fork body still touching the slice with more
than 5 % of its weight is not counted as a release."""
RESTING_FRACTION = HELD_FRACTION
"""Least of the weight the plate must bear [fraction]: the pickup's held fraction, the same
margin. A slice at rest on the plate or board measures 0.99-1.01 of its weight (measured)."""
SETTLED_SPEED = 0.005
"""Largest speed of the slice's centre of mass over the last ``AVERAGE_S`` for it to have
stopped [m/s]. A slice at rest on the plate measures under 0.6 mm/s; one carried on the
fork swings at up to 0.22 m/s, and one left hanging after the 45 deg turn still moves at
7 mm/s in the last 0.5 s (measured on the fork rig, ``tests/test_place.py``)."""
FOLDED_BEND = 0.004
"""A slice whose nodes lie further than this from its rest shape moved rigidly onto them
(the best rigid fit) is folded [m]: half the nominal 8 mm thickness. Flat on the plate a
slice measures 0.05-0.16 mm, one hanging from the tines 0.4 mm (measured on the fork rig);
folding a slice's flap over onto itself moves its nodes by a good part of its diameter."""
SETTLE_S = 1.0
"""The run goes on this long after the place phase ends [s] (the last ``AVERAGE_S`` of it
is the window of the outcome)."""
SUPPORT_SENSORS = {"plate": "plate_on_slice", "board": "board_on_slice", "table": "table_on_slice"}
"""The contact sensors of the surfaces the slice may rest on: the net force of the surface
(the geom ``PLATE_GEOM``, the body ``board`` with its tiles, the geom ``table``) on the
slice's wrapper, world frame."""


def add_support_sensors(root) -> None:
    """Add the contact sensors ``SUPPORT_SENSORS`` to a dm_control ``mjcf.RootElement``
    holding the slice (``slice_wrapper``), the plate, the board body and the table."""
    surfaces = {"plate": {"geom1": PLATE_GEOM}, "board": {"body1": "board"}}
    for surface, sensor in SUPPORT_SENSORS.items():
        root.sensor.add(
            "contact",
            name=sensor,
            **surfaces.get(surface, {"geom1": surface}),
            subtree2="slice_wrapper",
            data="force",
            reduce="netforce",
        )


def _row_grip_per_length(preset: TomatoPreset) -> float:
    """The grip of the tine row per metre of each tine's channel [N/m]: ``n f_l``."""
    return N_TINES * friction_per_length(preset.tissue_modulus, preset.steel_friction)


def _check_channel(channel_m: float) -> None:
    if not (math.isfinite(channel_m) and channel_m >= 0.0):
        raise ValueError(
            f"channel_m = {channel_m!r}: the channel measured at the turn must be a finite "
            "length >= 0 [m]"
        )


def release_turn_deg(preset: TomatoPreset, channel_m: float) -> float:
    """The static model's turn from flat [deg] at which a slice hanging from four channels
    ``channel_m`` [m] long each slides off: its weight's share along the tines,
    ``m g sin(beta)``, beats the grip ``n f_l L`` (docs/physics.md; 90 where it never does).
    Raises ValueError for a channel that is not a finite length >= 0."""
    _check_channel(channel_m)
    ratio = _row_grip_per_length(preset) * channel_m / (preset.mass * STANDARD_GRAVITY)
    return 90.0 if ratio >= 1.0 else math.degrees(math.asin(ratio))


def sliding_release_turn_deg(
    preset: TomatoPreset, channel_m: float, motion: PlaceMotion
) -> float | None:
    """The turn [deg] at which the slice leaves the fork in ``motion``'s turn by the sliding
    model (docs/physics.md): it sticks until its weight's share along the tines beats the
    grip (``release_turn_deg``), then slides rigidly towards the tips,
    ``s'' = g sin(beta(t)) - n f_l (L - s) / m``, its grip shrinking as its channel points
    pass the tips, and leaves when ``s = L``. None where it stays on through the hold. (The
    turn's own accelerations are left out: at most 0.03 m/s^2, the slice within 30 mm of
    the tip at the min-jerk law's peak 1 rad/s.) Raises ValueError for a channel that is not
    a finite length >= 0."""
    stick_deg = release_turn_deg(preset, channel_m)
    if stick_deg >= motion.turn_deg:
        return None
    grip = _row_grip_per_length(preset)

    def turn_rad(t: float) -> float:
        return math.radians(motion.turn_deg) * float(min_jerk(np.clip(t / motion.turn_s, 0, 1)))

    start = brentq(lambda t: turn_rad(t) - math.radians(stick_deg), 0.0, motion.turn_s)

    def slide(t, y):
        pull = STANDARD_GRAVITY * math.sin(turn_rad(t)) - grip * (channel_m - y[0]) / preset.mass
        return [y[1], max(pull, 0.0) if y[1] <= 0.0 else pull]

    def off(t, y):
        return y[0] - channel_m

    off.terminal = True  # type: ignore[attr-defined]
    end = motion.turn_s + motion.hold_s
    sol = solve_ivp(slide, (start, end), [0.0, 0.0], events=off, rtol=1e-9, atol=1e-12)
    if not len(sol.t_events[0]):
        return None
    return math.degrees(turn_rad(float(sol.t_events[0][0])))


def place_outcome(
    warned: bool,
    carried_before: float,
    carried: float,
    supports: tuple[float, float, float],
    max_speed: float,
) -> str:
    """The outcome of a place run (the module docstring's rule, in its order).

    Args:
        warned: MuJoCo warned or the state diverged.
        carried_before: the pickup's carried fraction at the end of the take.
        carried: the fork's share of the weight over the last ``AVERAGE_S``.
        supports: the plate's, the board's and the table's shares over it.
        max_speed: the slice's largest speed over it [m/s].
    """
    plate, board, table = supports
    if warned:
        return "unstable"
    if carried_before < HELD_FRACTION:
        return "not_carried"
    if carried >= RELEASED_FRACTION:
        return "kept"
    if plate < RESTING_FRACTION or max(board, table) >= RELEASED_FRACTION:
        return "off_plate"
    if max_speed > SETTLED_SPEED:
        return "moving"
    return "placed"


@dataclass(frozen=True)
class PlaceResult:
    """What happened to the slice at the plate (module docstring).

    Attributes:
        outcome: one of ``PLACE_OUTCOMES``; placed: the outcome is ``placed``.
        target_xy: where the slice's centre should land (x, y) [m].
        carried_before: the pickup's carried fraction at the end of the take.
        carried_fraction: the fork's upward force over the weight, last ``AVERAGE_S``.
        plate_support, board_support, table_support: each surface's upward force on the
            slice over its weight, last ``AVERAGE_S``.
        max_speed_m_s: the largest speed of its centre of mass, last ``AVERAGE_S`` [m/s].
        landing_offset_m: (dx, dy) of its centre of mass from the target at the end [m].
        tilt_deg: its face normal's angle from the vertical at the end [deg] (0: flat).
        face_down: its top face (the one the fork pierced) looks down.
        bend_m: its nodes' largest distance from its rest shape fitted rigidly onto them at
            the end [m] (0: not bent at all).
        folded: ``bend_m`` beyond ``FOLDED_BEND``.
        release_s: when it left the fork (the last channel point released, after the
            turn began) after the turn's start [s], or None.
        release_turn_deg: the tines' angle below the horizontal then [deg], or None.
        channel_at_turn_m: the mean channel length of a tine when the turn began [m] (0
            where no finite length was measured: an unstable run).
        static_release_deg: the static model's release turn for that channel
            (``release_turn_deg``; 90: it holds the slice even on vertical tines).
        pickup: the pickup's result at the end of the take.
        warnings: MuJoCo warnings, by name.
    """

    outcome: str
    placed: bool
    target_xy: tuple[float, float]
    carried_before: float
    carried_fraction: float
    plate_support: float
    board_support: float
    table_support: float
    max_speed_m_s: float
    landing_offset_m: tuple[float, float]
    tilt_deg: float
    face_down: bool
    bend_m: float
    folded: bool
    release_s: float | None
    release_turn_deg: float | None
    channel_at_turn_m: float
    static_release_deg: float
    pickup: PickupResult
    warnings: dict[str, int]

    @property
    def landing_error_m(self) -> float:
        """The landing point's distance from the target [m]."""
        return float(math.hypot(*self.landing_offset_m))

    def to_json(self) -> dict:
        doc = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        doc.update(
            target_xy=list(self.target_xy),
            landing_offset_m=list(self.landing_offset_m),
            landing_error_m=self.landing_error_m,
            pickup=self.pickup.to_json(),
        )
        return doc


class PlaceMeasure:
    """The place phase's measurements, updated after every physics step (``after_step``),
    turned into a ``PlaceResult`` at the end (``result``).

    Args:
        model, data: the run's model (with ``SUPPORT_SENSORS`` and ``FORK_SENSOR``) and data.
        skewer: the run's skewer.
        turn_from_s: when the turn starts [s]; end_s: when the run ends [s].
    """

    def __init__(self, model, data, skewer: Skewer, turn_from_s: float, end_s: float) -> None:
        self.skewer, self.probe = skewer, SliceProbe(model, data)
        self._fork_z = model.sensor(FORK_SENSOR).adr[0] + 2
        self._support_z = [model.sensor(s).adr[0] + 2 for s in SUPPORT_SENSORS.values()]
        self._turn_from, self._average_from = turn_from_s, end_s - AVERAGE_S
        self.weight = float(self.probe.node_mass.sum()) * STANDARD_GRAVITY
        self._sums = np.zeros(5)  # steps, fork (links + contact), plate, board, table
        self.max_speed = 0.0
        self.release_s: float | None = None
        self.release_turn_deg: float | None = None
        self._on_fork = False
        self.channel_at_turn: float | None = None

    def after_step(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Record the step just taken (call after ``Skewer.step_update``)."""
        if data.time >= self._turn_from:
            if self.channel_at_turn is None:
                self.channel_at_turn = float(self.skewer.embedded.mean())
            if self.skewer.captured_count:
                self._on_fork, self.release_s, self.release_turn_deg = True, None, None
            elif self._on_fork and self.release_s is None:
                axis = self.skewer.tip_frame(data)[1][:, 2]
                self.release_s = float(data.time - self._turn_from)
                self.release_turn_deg = float(np.degrees(np.arcsin(np.clip(-axis[2], -1, 1))))
        if data.time < self._average_from - 1e-9:
            return
        fork = self.skewer.lift_n() + data.sensordata[self._fork_z]
        supports = [data.sensordata[a] for a in self._support_z]
        self._sums += (1.0, fork, *supports)
        speed = float(np.linalg.norm(self.probe.com_velocity(data)))
        self.max_speed = max(self.max_speed, speed)

    def result(
        self, data, pickup: PickupResult, target_xy: tuple[float, float], preset: TomatoPreset
    ) -> PlaceResult:
        """The outcome (module docstring) and the figures of the finished run."""
        n = max(self._sums[0], 1.0)
        carried, plate, board, table = (float(x) for x in self._sums[1:] / n / self.weight)
        com = self.probe.com(data)
        measured = self.channel_at_turn
        channel = measured if measured is not None and math.isfinite(measured) else 0.0
        material = self.skewer.material
        nodes = material.node_positions(data)
        R, t = material.rigid_fit(nodes)
        bend = float(np.linalg.norm(nodes - (material.rest @ R.T + t), axis=1).max())
        normal = R[:, 2]  # the grid's z (the slice's axis) in the world: the face normal
        warnings = {
            mujoco.mjtWarning(i).name: int(k) for i, k in enumerate(data.warning.number) if k
        }
        outcome = place_outcome(
            bool(warnings) or not np.isfinite(data.qpos).all(),
            pickup.carried_fraction,
            carried,
            (plate, board, table),
            self.max_speed,
        )
        return PlaceResult(
            outcome=outcome,
            placed=outcome == "placed",
            target_xy=(float(target_xy[0]), float(target_xy[1])),
            carried_before=pickup.carried_fraction,
            carried_fraction=carried,
            plate_support=plate,
            board_support=board,
            table_support=table,
            max_speed_m_s=self.max_speed,
            landing_offset_m=(float(com[0] - target_xy[0]), float(com[1] - target_xy[1])),
            tilt_deg=float(np.degrees(np.arccos(min(1.0, abs(float(normal[2])))))),
            face_down=bool(normal[2] < 0.0),
            bend_m=bend,
            folded=bend > FOLDED_BEND,
            release_s=self.release_s,
            release_turn_deg=self.release_turn_deg,
            channel_at_turn_m=channel,
            static_release_deg=release_turn_deg(preset, channel),
            pickup=pickup,
            warnings=warnings,
        )
