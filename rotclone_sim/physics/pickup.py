"""Pickup in physics: the arm follows a joint path through its actuators, the fork skewers
the soft slice (``rotclone_sim.physics.skewer``), and the forces say whether it came up.

The arm starts at rest at the path's first configuration; the slice settles on the board
for ``settle_s``; then the position actuators track the path (velocity feedforward,
``rotclone_sim.physics.servo``) and hold its last configuration for ``hold_s``.

The outcome is measured: the fork's carried fraction of the slice's weight is the upward
force of the fork on the slice (a MuJoCo contact sensor between the fork's subtree and the
slice's wrapper body, ``reduce="netforce"``) plus the skewer's capture forces (the
``efc_force`` rows of its connects), over the weight, averaged over the last
``AVERAGE_S`` of the hold. Outcomes (``OUTCOMES``): ``held`` (at least ``HELD_FRACTION``
carried and the centre of mass over the tines' footprint), ``hanging`` (carried, but off
the footprint), ``dropped`` (it left the board but the fork does not carry it), ``missed``
(it never left the board), ``unstable`` (MuJoCo warned or diverged). Success is ``held``.
"""

from __future__ import annotations

import bisect
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import mujoco
import numpy as np

from rotclone_sim.constants import BOARD_TOP_Z, TINE_LENGTH, TINE_OFFSETS, TINE_RADIUS
from rotclone_sim.errors import ConfigError
from rotclone_sim.models.robots import get_robot
from rotclone_sim.models.scenes import build_scene, compile_scene
from rotclone_sim.models.tomato import TomatoPreset, resolve_preset
from rotclone_sim.physics.servo import feedforward_ctrl
from rotclone_sim.physics.skewer import Skewer, SkewerEvent, add_skewer_constraints

PHYSICS_MODEL_VERSION = 2
"""Version of the pickup physics (skewer laws, outcome rule). Baselines record it and a
baseline of another version is refused. 1: capture at any depth, fixed hold and tear
limits, success by geometry. 2: hold and tear per embedded length, outcome from forces."""
HELD_FRACTION = 0.9
"""Carried fraction of the weight that counts as held (the benchmark's definition). A
slice on the fork measures 0.97-1.03 and one on the board 0.00 (tests/test_pickup.py), so
the rule separates the two by a wide margin."""
AVERAGE_S = 0.5
"""Window at the end of the hold over which the carried fraction is averaged [s]."""
LEFT_BOARD_M = 0.002
"""Rise of the slice's lowest vertex above the board that counts as having left it [m]
(the vertices rest 0.25 mm into the board, measured)."""
OUTCOMES = ("held", "hanging", "dropped", "missed", "unstable")
BEND_EVERY = 10
"""Steps between two measurements of the slice's bend (it changes slowly)."""

FrameCallback = Callable[[mujoco.MjModel, mujoco.MjData], None]


@dataclass(frozen=True)
class PickupResult:
    """What happened to the slice.

    Attributes:
        outcome: one of ``OUTCOMES`` (see the module docstring).
        success: the outcome is ``held``.
        carried_fraction: upward force of the fork on the slice over its weight, averaged
            over the last ``AVERAGE_S`` of the hold.
        over_footprint: the centre of mass lies over the tines' footprint at the end.
        max_embedded_m: largest total embedded tine length over the run [m].
        slice_height_m: slice centre of mass above the board top after the hold [m].
        slice_to_tip_m: slice centre of mass to the fork tip after the hold [m].
        captured_at_end: slice nodes held by the tines at the end.
        stayed_captured: some node was held at every step of the hold.
        left_board_s: time the slice's lowest vertex rose 2 mm above the board [s], or None.
        peak_bend_m: largest deviation of a slice vertex from the plane fitted through all
            of them, over the run [m] (0 for a flat slice).
        slips, tears, captures: skewer events of each kind.
        max_contact_force_n: largest normal force of a contact on the slice [N].
        max_tracking_error_rad: largest |q - q_ref| of the arm while tracking [rad].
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
        doc = {
            k: getattr(self, k)
            for k in (
                "outcome",
                "success",
                "carried_fraction",
                "over_footprint",
                "max_embedded_m",
                "slice_height_m",
                "slice_to_tip_m",
                "captured_at_end",
                "stayed_captured",
                "left_board_s",
                "peak_bend_m",
                "slips",
                "tears",
                "captures",
                "max_contact_force_n",
                "max_tracking_error_rad",
                "warnings",
                "sim_time_s",
                "wall_s",
            )
        }
        doc["slice_xy"] = list(self.slice_xy)
        doc["real_time_factor"] = self.real_time_factor
        doc["events"] = [
            {
                "time_s": e.time,
                "kind": e.kind,
                "node": list(e.node),
                "tine": e.tine,
                "force_n": e.force,
            }
            for e in self.events
        ]
        return doc


FORK_SENSOR = "fork_on_slice"
"""Contact sensor: net force of the fork's subtree on the slice's wrapper, world frame."""


def build_pickup_model(
    robot: str, slice_xy: tuple[float, float], tomato: str | TomatoPreset
) -> mujoco.MjModel:
    """The composed scene with the flex slice at ``slice_xy``, the skewer and the fork-slice
    contact sensor added."""
    root = build_scene(robot, slice_xy, slice_kind="flex", tomato=tomato)
    add_skewer_constraints(root, resolve_preset(tomato))
    root.sensor.add(
        "contact",
        name=FORK_SENSOR,
        subtree1="fork/fork",
        subtree2="slice_wrapper",
        data="force",
        reduce="netforce",
    )
    return compile_scene(root)


def over_footprint(com: np.ndarray, tip: np.ndarray, R_tip: np.ndarray) -> bool:
    """Whether a point projects onto the tines' rectangle in their plane: across within the
    outer tines' edges, along between the roots and the tips (tip frame: z along the tines,
    y the face normal)."""
    x, _, z = R_tip.T @ (com - tip)
    half_width = max(abs(o) for o in TINE_OFFSETS) + TINE_RADIUS
    return bool(abs(x) <= half_width and -TINE_LENGTH <= z <= 0.0)


class _SliceProbe:
    """Reads the slice's state: centre of mass, vertices, contact forces."""

    def __init__(self, model: mujoco.MjModel):
        flex = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_FLEX, "slice")
        self.vert = slice(
            model.flex_vertadr[flex], model.flex_vertadr[flex] + model.flex_vertnum[flex]
        )
        self.flex = flex
        first = model.flex_nodeadr[flex]
        self.nodes = model.flex_nodebodyid[first : first + model.flex_nodenum[flex]]
        self.node_mass = model.body_mass[self.nodes]
        self._force = np.zeros(6)

    def com(self, data: mujoco.MjData) -> np.ndarray:
        return self.node_mass @ data.xpos[self.nodes] / self.node_mass.sum()

    def vertices(self, data: mujoco.MjData) -> np.ndarray:
        return data.flexvert_xpos[self.vert]

    def bend(self, data: mujoco.MjData) -> float:
        """Largest vertex distance from the least-squares plane through the vertices [m]."""
        v = self.vertices(data)
        centred = v - v.mean(axis=0)
        normal = np.linalg.svd(centred, full_matrices=False)[2][2]
        return float(np.abs(centred @ normal).max())

    def max_contact_force(self, model: mujoco.MjModel, data: mujoco.MjData) -> float:
        worst = 0.0
        for i in range(data.ncon):
            if self.flex in data.contact.flex[i]:
                mujoco.mj_contactForce(model, data, i, self._force)
                worst = max(worst, abs(self._force[0]))
        return worst


def run_pickup(
    q_ref: np.ndarray,
    t_ref: np.ndarray,
    robot: str = "ur5",
    slice_xy: tuple[float, float] = (0.45, 0.10),
    tomato: str | TomatoPreset = "firm",
    hold_s: float = 1.0,
    settle_s: float = 0.3,
    on_frame: FrameCallback | None = None,
    frame_dt: float = 1 / 30,
    model: mujoco.MjModel | None = None,
) -> PickupResult:
    """Run one pickup in physics.

    Args:
        q_ref: (T, 6) joint path [rad] of the arm's joints; t_ref: (T,) its times [s].
        robot: 'ur5' or 'niryo_one'.
        slice_xy: where the slice actually lies (x, y) [m].
        tomato: the slice: a preset or its name ('firm' or 'ripe').
        hold_s: hold at the last configuration [s]; settle_s: slice settling first [s].
        on_frame: called with (model, data) every ``frame_dt`` of simulated time, only to
            read (render); it must not change the state.
        model: a model from ``build_pickup_model`` for these arguments, to reuse it.
    """
    q_ref = np.asarray(q_ref, float)
    t_ref = np.asarray(t_ref, float) - float(t_ref[0])
    if q_ref.ndim != 2 or q_ref.shape[1] != 6 or len(t_ref) != len(q_ref) or len(q_ref) < 2:
        raise ConfigError(f"q_ref: shape {q_ref.shape}; give (T, 6) with T = len(t_ref) >= 2")
    if not (np.isfinite(q_ref).all() and np.all(np.diff(t_ref) > 0)):
        raise ConfigError("q_ref/t_ref: NaN or non-increasing times; give a planned path")
    if not (np.isfinite(hold_s) and hold_s >= 0 and np.isfinite(settle_s) and settle_s >= 0):
        raise ConfigError(f"hold_s/settle_s: {hold_s}, {settle_s}; give durations >= 0 [s]")
    spec = get_robot(robot)
    preset = resolve_preset(tomato)
    model = model or build_pickup_model(robot, slice_xy, tomato)
    data = mujoco.MjData(model)
    qadr = np.array([model.jnt_qposadr[model.joint(n).id] for n in spec.joint_names])
    joint_ids = [model.joint(n).id for n in spec.joint_names]
    act = np.array([a for a in range(model.nu) if model.actuator_trnid[a, 0] in joint_ids])
    data.qpos[qadr] = q_ref[0]
    data.ctrl[act] = q_ref[0]
    mujoco.mj_forward(model, data)
    skewer = Skewer(model, data, preset)
    probe = _SliceProbe(model)
    sensor = model.sensor(FORK_SENSOR)
    sensor_rows = slice(sensor.adr[0], sensor.adr[0] + 3)
    qdot_ref = np.gradient(q_ref, t_ref, axis=0)
    times = t_ref.tolist()  # bisect on a list: np.searchsorted's index, a tenth of its time
    gain = feedforward_ctrl(model, np.zeros(6), np.ones(6), act)  # kv / kp of each actuator
    vertex_z = probe.vertices(data)[:, 2]  # a view: follows the data every step
    t_track = settle_s
    t_end = settle_s + t_ref[-1] + hold_s
    dt = model.opt.timestep
    n_steps = int(round(t_end / dt))
    hold_start = settle_s + t_ref[-1]
    stayed, left_board, peak_bend, max_force, max_err = True, None, 0.0, 0.0, 0.0
    max_embedded, carried_sum, carried_n = 0.0, 0.0, 0
    average_from = t_end - min(AVERAGE_S, hold_s)
    next_frame = 0.0
    wall0 = time.perf_counter()
    for step in range(n_steps):
        tau = data.time - t_track
        if 0.0 <= tau <= t_ref[-1]:
            k = min(bisect.bisect_right(times, tau), len(t_ref) - 1)
            w = (tau - t_ref[k - 1]) / (t_ref[k] - t_ref[k - 1])
            q_now = (1 - w) * q_ref[k - 1] + w * q_ref[k]
            v_now = (1 - w) * qdot_ref[k - 1] + w * qdot_ref[k]
            max_err = max(max_err, float(np.abs(data.qpos[qadr] - q_now).max()))
        else:
            q_now = q_ref[0] if tau < 0 else q_ref[-1]
            v_now = np.zeros(6)
        data.ctrl[act] = q_now + gain * v_now  # feedforward_ctrl, gains taken once
        mujoco.mj_step(model, data)
        skewer.step_update(model, data)
        max_embedded = max(max_embedded, float(skewer.embedded.sum()))
        if data.time >= hold_start and skewer.captured_count == 0:
            stayed = False
        if data.time >= average_from - 1e-9:
            # sensors and constraint forces of the step just taken (its start state)
            lift = data.sensordata[sensor_rows][2] + skewer.node_forces(data)[:, 2].sum()
            carried_sum += lift / preset.weight
            carried_n += 1
        if left_board is None and vertex_z.min() > BOARD_TOP_Z + LEFT_BOARD_M:
            left_board = float(data.time)
        if step % BEND_EVERY == 0:
            peak_bend = max(peak_bend, probe.bend(data))
            max_force = max(max_force, probe.max_contact_force(model, data))
        if on_frame is not None and data.time >= next_frame:
            on_frame(model, data)
            next_frame += frame_dt
        if not np.isfinite(data.qpos).all():
            break
    wall = time.perf_counter() - wall0
    com = probe.com(data)
    tip, R_tip = skewer.tip_frame(data)
    height = float(com[2] - BOARD_TOP_Z)
    to_tip = float(np.linalg.norm(com - tip))
    warnings = {mujoco.mjtWarning(i).name: int(n) for i, n in enumerate(data.warning.number) if n}
    carried = carried_sum / carried_n if carried_n else 0.0
    footprint = over_footprint(com, tip, R_tip)
    if warnings or not np.isfinite(data.qpos).all():
        outcome = "unstable"
    elif carried >= HELD_FRACTION:
        outcome = "held" if footprint else "hanging"
    else:
        outcome = "dropped" if left_board is not None else "missed"
    events = tuple(skewer.events)
    return PickupResult(
        outcome=outcome,
        success=outcome == "held",
        carried_fraction=float(carried),
        over_footprint=footprint,
        max_embedded_m=max_embedded,
        slice_height_m=height,
        slice_to_tip_m=to_tip,
        captured_at_end=skewer.captured_count,
        stayed_captured=stayed,
        left_board_s=left_board,
        peak_bend_m=peak_bend,
        slips=sum(e.kind == "slip" for e in events),
        tears=sum(e.kind == "tear" for e in events),
        captures=sum(e.kind == "capture" for e in events),
        max_contact_force_n=max_force,
        max_tracking_error_rad=max_err,
        warnings=warnings,
        sim_time_s=float(data.time),
        wall_s=wall,
        slice_xy=(float(slice_xy[0]), float(slice_xy[1])),
        events=events,
    )


def perturbed_slice_xy(
    target_xy: tuple[float, float], seed: int, error_m: float
) -> tuple[float, float]:
    """Where the slice really lies: ``error_m`` [m] from the target in a direction drawn
    from ``seed`` (an integer >= 0; the same seed, the same direction). ``error_m = 0``:
    the target itself."""
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ConfigError(f"seed: {seed!r}; give an integer >= 0")
    if not (np.isfinite(error_m) and error_m >= 0):
        raise ConfigError(f"slice_error_m: {error_m!r}; give a distance >= 0 [m]")
    angle = np.random.default_rng(seed).uniform(0.0, 2 * np.pi)
    return (
        float(target_xy[0] + error_m * np.cos(angle)),
        float(target_xy[1] + error_m * np.sin(angle)),
    )


def pickup(
    plan,
    tomato: str | TomatoPreset = "firm",
    seed: int = 0,
    slice_error_m: float = 0.0,
    hold_s: float = 1.0,
    on_frame: FrameCallback | None = None,
    frame_dt: float = 1 / 30,
) -> PickupResult:
    """Execute a plan (``rotclone_sim.planning.planner.Plan``) on the UR5 in physics.

    The slice lies at the plan's target, moved by ``slice_error_m`` in a seeded direction
    (``perturbed_slice_xy``); the physics itself is deterministic.
    """
    if plan.best is None:
        raise ConfigError(f"plan at {plan.target_xy}: no feasible rotation; nothing to run")
    slice_xy = perturbed_slice_xy(plan.target_xy, seed, slice_error_m)
    return run_pickup(
        plan.path_q,
        plan.path_t,
        "ur5",
        slice_xy,
        tomato,
        hold_s,
        on_frame=on_frame,
        frame_dt=frame_dt,
    )


def replay_demo(
    demo,
    tomato: str | TomatoPreset = "firm",
    hold_s: float = 1.0,
    on_frame: FrameCallback | None = None,
    frame_dt: float = 1 / 30,
) -> PickupResult:
    """Replay a recording (a ``Demonstration``) on its own robot, with the
    slice where the recording says."""
    return run_pickup(
        demo.q,
        demo.t,
        demo.robot,
        tuple(demo.slice_center[:2]),
        tomato,
        hold_s,
        on_frame=on_frame,
        frame_dt=frame_dt,
    )
