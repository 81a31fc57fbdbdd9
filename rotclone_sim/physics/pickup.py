"""Pickup in physics: the arm follows a joint path through its actuators, the fork skewers
the soft slice (``rotclone_sim.physics.skewer``), and the forces say whether it came up
(``rotclone_sim.physics.outcome``).

The arm starts at rest at the path's first configuration; the slice settles on the board
for ``settle_s`` and then sleeps until the fork touches it (``sleep_after``); then the
position actuators track the path (velocity feedforward, ``rotclone_sim.physics.servo``) and
hold its last configuration for ``hold_s``.
"""

from __future__ import annotations

import bisect
import math
import time
from collections.abc import Callable

import mujoco
import numpy as np

from rotclone_sim.errors import ConfigError
from rotclone_sim.models.robots import get_robot
from rotclone_sim.models.scenes import build_scene, compile_scene
from rotclone_sim.models.tomato import TomatoPreset, resolve_preset
from rotclone_sim.physics.outcome import (
    Measurements,
    PickupResult,
    add_fork_physics,
)
from rotclone_sim.physics.servo import feedforward_ctrl
from rotclone_sim.physics.skewer import Skewer
from rotclone_sim.physics.slice_material import rows

PHYSICS_MODEL_VERSION = 9
"""Version of the pickup physics (skewer laws, outcome rule). Baselines record it and a
baseline of another version is refused. 1: capture at any depth, fixed hold and tear
limits, success by geometry. 2: hold and tear per embedded length, outcome from forces.
3: channels in the slice's material coordinates (only flesh a tine was driven into along
itself), compliant links capped by the grip and cut laws, the fork body kept out of the
flesh, the take re-authored (the tips rise as the tines come flat, a slower lift).
4: the links' stability limit taken at most at the flesh's density (``skewer.FLESH_DENSITY``),
so a slice given more mass keeps the links of flesh; slices up to 1000 kg/m^3 (the presets:
913) run as in model 3. 5: flesh slides off a tine when its link's place slides past the tip
(with the flesh point past it), not as soon as the link's compliance stretches the flesh
point past the tip: the channel no longer shortens when the links turn from the pierce's
drag to the lift's load. 6: the board under the flex slice is tiled (``models.board``) so
that MuJoCo keeps all its contacts with the slice (it keeps 50 a geom): the slice no longer
sinks 0.2-0.7 mm into the board by its mesh, and a channel is as long on a refined flex;
the links on a node are damped at 0.3 of its critical rate together (each link at 0.3 of
its own summed to sqrt(N) times critical and rang). 7: the fork rig's driven orientation stays
on one quaternion hemisphere along the take (``transforms.continuous_signs``): model 6's rig
swung the fork by up to 10 mm and several degrees for 20 ms wherever the path's quaternion
flipped sign near the tines-down half turn (16-34 points of each shipped take); the arm's
pickups are unchanged. 8: the tilt take's tips rise along the tines' normal
(``motion.takes.tilt_offset``), not straight up, so the tilt no longer draws the tines 1.7 mm
back out of their channels; the tilt and place demos re-recorded (the tips end 1.76 mm
further along -x). 9: the settled slice sleeps (MuJoCo's ``mjENBL_SLEEP``, ``sleep_after``) until
the fork touches it: its board contacts are no longer computed while the arm approaches; the
vertices stay within 0.13 um of model 8's when the fork arrives and the nominal carried
fractions move by 3e-12 (measured); the rig, the deposit and the place runs do not sleep."""
SLEEP_TOLERANCE = 1e-3
"""Largest dof speed at which the settled slice may sleep [m/s] (MuJoCo's default). Awake on
the board the slice's nodes ring at 1.2-1.7e-4 m/s from 0.2 s on (largest node speed, both
presets, measured): with this figure it falls asleep 20 ms after the settle. A contact of an
awake body or a force of the skewer (``xfrc_applied``) wakes it (MuJoCo's sleep rules)."""
FrameCallback = Callable[[mujoco.MjModel, mujoco.MjData], None]


def build_pickup_model(
    robot: str, slice_xy: tuple[float, float], tomato: str | TomatoPreset
) -> mujoco.MjModel:
    """The composed scene with the flex slice at ``slice_xy``, the skewer and the fork-slice
    contact sensor added; its sleep tolerance ``SLEEP_TOLERANCE`` (``sleep_after`` turns
    sleeping on)."""
    root = build_scene(robot, slice_xy, slice_kind="flex", tomato=tomato)
    add_fork_physics(root)
    model = compile_scene(root)
    model.opt.sleep_tolerance = SLEEP_TOLERANCE
    return model


class _Reference:
    """The arm's reference along its path: joint angles and rates at a time into it,
    linearly interpolated (rates from ``np.gradient`` of the path)."""

    def __init__(self, q_ref: np.ndarray, t_ref: np.ndarray) -> None:
        self.q, self.t = q_ref, t_ref
        self.qdot = np.gradient(q_ref, t_ref, axis=0)
        self._times = t_ref.tolist()  # bisect on a list: a tenth of np.searchsorted's time

    def at(self, tau: float) -> tuple[np.ndarray, np.ndarray, bool]:
        """(q, qdot, on the path) at ``tau`` [s] after the path's start; its ends outside."""
        if not 0.0 <= tau <= self.t[-1]:
            return (self.q[0] if tau < 0 else self.q[-1]), np.zeros(self.q.shape[1]), False
        k = min(bisect.bisect_right(self._times, tau), len(self.t) - 1)
        w = (tau - self.t[k - 1]) / (self.t[k] - self.t[k - 1])
        q = (1 - w) * self.q[k - 1] + w * self.q[k]
        return q, (1 - w) * self.qdot[k - 1] + w * self.qdot[k], True

    def along(self, taus: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``at`` for many times at once: q (m, n), qdot (m, n) and on the path (m,) bool at
        ``taus`` (m,) [s], equal to ``at``'s to the bit (the same operations per element)."""
        on = (taus >= 0.0) & (taus <= self.t[-1])
        k = np.minimum(np.searchsorted(self.t, taus, side="right"), len(self.t) - 1)
        k = np.maximum(k, 1)  # off the path k is unused; keep k - 1 a valid row
        w = ((taus - self.t[k - 1]) / (self.t[k] - self.t[k - 1]))[:, None]
        q = np.where(on[:, None], (1 - w) * self.q[k - 1] + w * self.q[k], 0.0)
        q[~on & (taus < 0)] = self.q[0]
        q[~on & (taus > 0)] = self.q[-1]
        qdot = np.where(on[:, None], (1 - w) * self.qdot[k - 1] + w * self.qdot[k], 0.0)
        return q, qdot, on


def step_times(timestep: float, steps: int) -> np.ndarray:
    """(steps,) ``data.time`` at the start of each of ``steps`` steps from 0 [s]: MuJoCo
    adds the timestep once a step, in this order (``np.add.accumulate`` adds one after
    another), so these equal its times to the bit (``tests/test_pickup.py``)."""
    return np.concatenate([[0.0], np.add.accumulate(np.full(max(steps - 1, 0), timestep))])


_SLEEP = int(mujoco.mjtEnableBit.mjENBL_SLEEP)


def sleep_after(model: mujoco.MjModel, data: mujoco.MjData, settle_s: float) -> None:
    """Let bodies at rest sleep (``mjENBL_SLEEP``, below the model's sleep tolerance:
    ``build_pickup_model``) from ``settle_s`` [s] on, not before: the slice settles awake,
    then sleeps on the board until the fork touches it. Call before each step."""
    flags = model.opt.enableflags
    want = flags | _SLEEP if data.time >= settle_s else flags & ~_SLEEP
    if want != flags:
        model.opt.enableflags = want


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
        q_ref: (T, n) joint path [rad] of the arm's n joints; t_ref: (T,) its times [s].
        robot: a registered arm's name or a path to an MJCF arm (``models.robots``).
        slice_xy: where the slice actually lies (x, y) [m].
        tomato: the slice: a preset or its name ('firm' or 'ripe').
        hold_s: hold at the last configuration [s]; settle_s: slice settling first [s].
        on_frame: called with (model, data) every ``frame_dt`` of simulated time, only to
            read (render); it must not change the state.
        model: a model from ``build_pickup_model`` for these arguments, to reuse it.
    """
    spec = get_robot(robot)
    n = len(spec.joint_names)
    q_ref = np.asarray(q_ref, float)
    t_ref = np.asarray(t_ref, float) - float(t_ref[0])
    if q_ref.ndim != 2 or q_ref.shape[1] != n or len(t_ref) != len(q_ref) or len(q_ref) < 2:
        raise ConfigError(
            f"q_ref: shape {q_ref.shape}; give (T, {n}) for {robot} with T = len(t_ref) >= 2"
        )
    if not (np.isfinite(q_ref).all() and np.all(np.diff(t_ref) > 0)):
        raise ConfigError("q_ref/t_ref: NaN or non-increasing times; give a planned path")
    if not (np.isfinite(hold_s) and hold_s >= 0 and np.isfinite(settle_s) and settle_s >= 0):
        raise ConfigError(f"hold_s/settle_s: {hold_s}, {settle_s}; give durations >= 0 [s]")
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
    gain = feedforward_ctrl(model, np.zeros(n), np.ones(n), act)  # kv / kp of each actuator
    t_end = settle_s + t_ref[-1] + hold_s
    measure = Measurements(model, data, skewer, t_end, settle_s + t_ref[-1])
    times = step_times(model.opt.timestep, int(round(t_end / model.opt.timestep)))
    q_now, v_now, tracking = _Reference(q_ref, t_ref).along(times - settle_s)
    ctrl = q_now + gain * v_now  # feedforward_ctrl, gains taken once
    sleep_from = int(np.searchsorted(times, settle_s))  # the first step at >= settle_s
    seen = np.empty_like(q_now)  # the arm's joints at each step's start
    qpos, act, next_frame, ran = rows(qadr), rows(act), 0.0, 0
    wall0 = time.perf_counter()
    for k, t in enumerate(times):
        if data.time != t:  # MuJoCo reset the data (a bad acceleration): it warned, stop
            break
        seen[k] = data.qpos[qpos]
        data.ctrl[act] = ctrl[k]
        if k in (0, sleep_from):
            sleep_after(model, data, settle_s)
        mujoco.mj_step(model, data)
        skewer.step_update(model, data)
        measure.after_step(model, data)
        if on_frame is not None and data.time >= next_frame:
            on_frame(model, data)
            next_frame += frame_dt
        ran = k + 1
        if not math.isfinite(np.add.reduce(data.qpos)):  # a NaN or inf in it: diverged
            break
    max_err = float(np.abs(seen - q_now)[:ran][tracking[:ran]].max(initial=0.0))
    return measure.result(data, slice_xy, time.perf_counter() - wall0, max_err)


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
    """Execute a plan (``rotclone_sim.planning.planner.Plan``) in physics on its arm
    (``plan.config["robot"]``, the UR5 where absent).

    The slice lies at the plan's target, moved by ``slice_error_m`` in a seeded direction
    (``perturbed_slice_xy``); the physics itself is deterministic.
    """
    if plan.best is None:
        raise ConfigError(f"plan at {plan.target_xy}: no feasible rotation; nothing to run")
    slice_xy = perturbed_slice_xy(plan.target_xy, seed, slice_error_m)
    return run_pickup(
        plan.path_q,
        plan.path_t,
        plan.config.get("robot", "ur5"),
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
