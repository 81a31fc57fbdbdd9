"""Pickup in physics: the arm follows a joint path through its actuators, the fork skewers
the soft slice (``rotclone_sim.physics.skewer``), and the result says whether the slice came up.

The arm starts at rest at the path's first configuration; the slice settles on the board
for ``settle_s``; then the position actuators track the path (velocity feedforward,
``rotclone_sim.physics.servo``) and hold its last configuration for ``hold_s``. Success: after the
hold the slice's centre of mass is at least ``MIN_HEIGHT`` above the board and within
``MAX_TIP_DISTANCE`` of the fork tip, it stayed captured through the hold, and MuJoCo
raised no warning.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import mujoco
import numpy as np

from rotclone_sim.constants import BOARD_TOP_Z
from rotclone_sim.errors import ConfigError
from rotclone_sim.models.robots import get_robot
from rotclone_sim.models.scenes import build_scene, compile_scene
from rotclone_sim.models.tomato import get_preset
from rotclone_sim.physics.servo import feedforward_ctrl
from rotclone_sim.physics.skewer import Skewer, SkewerEvent, add_skewer_constraints

MIN_HEIGHT = 0.05
"""Slice centre of mass above the board top after the hold [m]."""
MAX_TIP_DISTANCE = 0.03
"""Slice centre of mass to the fork tip after the hold [m]."""
BEND_EVERY = 10
"""Steps between two measurements of the slice's bend (it changes slowly)."""

FrameCallback = Callable[[mujoco.MjModel, mujoco.MjData], None]


@dataclass(frozen=True)
class PickupResult:
    """What happened to the slice.

    Attributes:
        success: see the module docstring.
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

    success: bool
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
                "success",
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


def build_pickup_model(robot: str, slice_xy: tuple[float, float], tomato: str) -> mujoco.MjModel:
    """The composed scene with the flex slice at ``slice_xy`` and the skewer added."""
    root = build_scene(robot, slice_xy, slice_kind="flex", tomato=tomato)
    add_skewer_constraints(root, get_preset(tomato))
    return compile_scene(root)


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
    tomato: str = "firm",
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
        tomato: preset name ('firm' or 'ripe').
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
    preset = get_preset(tomato)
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
    tip = model.site("fork/tip").id
    qdot_ref = np.gradient(q_ref, t_ref, axis=0)
    t_track = settle_s
    t_end = settle_s + t_ref[-1] + hold_s
    dt = model.opt.timestep
    n_steps = int(round(t_end / dt))
    hold_start = settle_s + t_ref[-1]
    stayed, left_board, peak_bend, max_force, max_err = True, None, 0.0, 0.0, 0.0
    next_frame = 0.0
    wall0 = time.perf_counter()
    for step in range(n_steps):
        tau = data.time - t_track
        if 0.0 <= tau <= t_ref[-1]:
            k = min(int(np.searchsorted(t_ref, tau, side="right")), len(t_ref) - 1)
            w = (tau - t_ref[k - 1]) / (t_ref[k] - t_ref[k - 1])
            q_now = (1 - w) * q_ref[k - 1] + w * q_ref[k]
            v_now = (1 - w) * qdot_ref[k - 1] + w * qdot_ref[k]
            max_err = max(max_err, float(np.abs(data.qpos[qadr] - q_now).max()))
        else:
            q_now = q_ref[0] if tau < 0 else q_ref[-1]
            v_now = np.zeros(6)
        data.ctrl[act] = feedforward_ctrl(model, q_now, v_now, act)
        mujoco.mj_step(model, data)
        skewer.step_update(model, data)
        if data.time >= hold_start and skewer.captured_count == 0:
            stayed = False
        if left_board is None and probe.vertices(data)[:, 2].min() > BOARD_TOP_Z + 0.002:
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
    height = float(com[2] - BOARD_TOP_Z)
    to_tip = float(np.linalg.norm(com - data.site_xpos[tip]))
    warnings = {mujoco.mjtWarning(i).name: int(n) for i, n in enumerate(data.warning.number) if n}
    success = (
        height >= MIN_HEIGHT
        and to_tip <= MAX_TIP_DISTANCE
        and stayed
        and not warnings
        and np.isfinite(data.qpos).all()
    )
    events = tuple(skewer.events)
    return PickupResult(
        success=bool(success),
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
    tomato: str = "firm",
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
    tomato: str = "firm",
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
