"""Pick-and-place in physics on the UR5: the arm follows a planned pick-and-place take (the
shipped place take, ``assets/demos/niryo_tomato_place.csv``, planned with a place target),
skewers the slice, carries it to the plate and turns the prongs vertical above it.

The run is ``physics.pickup.run_pickup``'s (the same servo, skewer and settling) with a
plate in the scene (``models.plate``) and the contact sensors of ``physics.place``; the
pickup is measured up to the end of the take's lift (its last ``AVERAGE_S``: the take's own
hold), the place over the run's last ``AVERAGE_S`` after a still ``place.SETTLE_S``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import mujoco
import numpy as np

from rotclone_sim.errors import ConfigError
from rotclone_sim.models.plate import PLATE_RADIUS, add_placed_slice
from rotclone_sim.models.robots import UR5
from rotclone_sim.models.scenes import build_scene, compile_scene
from rotclone_sim.models.tomato import TomatoPreset, resolve_preset
from rotclone_sim.physics.outcome import AVERAGE_S, Measurements, add_fork_physics
from rotclone_sim.physics.pickup import FrameCallback, _Reference, perturbed_slice_xy
from rotclone_sim.physics.place import SETTLE_S, PlaceMeasure, PlaceResult, add_support_sensors
from rotclone_sim.physics.servo import feedforward_ctrl
from rotclone_sim.physics.skewer import Skewer


@dataclass(frozen=True)
class PlaceTimes:
    """When a pick-and-place take's parts end, from its first sample [s].

    Attributes:
        lift_s: the end of the pickup (its phase ``lift``); turn_s: the start of the turn
            (the end of its phase ``carry``).
    """

    lift_s: float
    turn_s: float

    @classmethod
    def of(cls, trajectory) -> PlaceTimes:
        """The times of a ``TaskTrajectory`` with the phases ``lift`` and ``carry``."""
        phases = trajectory.phases
        if phases is None or not {"lift", "carry"} <= set(phases.names):
            raise ConfigError(
                "place: the demo has no phases 'lift' and 'carry'; plan with a "
                "pick-and-place recording such as assets/demos/niryo_tomato_place.csv"
            )
        t0 = float(trajectory.t[0])
        until = dict(zip(phases.names, phases.until_s.tolist(), strict=True))
        return cls(until["lift"] - t0, until["carry"] - t0)


@dataclass(frozen=True)
class Plate:
    """The plate of a run: its centre (x, y) [m], its radius [m] and the slices already on
    it (their centres (x, y) [m], rigid discs the size of the run's slice)."""

    xy: tuple[float, float]
    radius: float = PLATE_RADIUS
    placed: tuple[tuple[float, float], ...] = ()


def build_place_model(
    slice_xy: tuple[float, float], plate: Plate | tuple[float, float], tomato: str | TomatoPreset
) -> mujoco.MjModel:
    """The UR5 scene with the flex slice at ``slice_xy`` and the plate (a ``Plate``, or its
    centre), the skewer, the fork-slice contact sensor and the support sensors added."""
    plate = plate if isinstance(plate, Plate) else Plate(plate)
    preset = resolve_preset(tomato)
    root = build_scene(
        "ur5", slice_xy, "flex", preset, plate_xy=plate.xy, plate_radius=plate.radius
    )
    for i, xy in enumerate(plate.placed):
        add_placed_slice(root, f"placed_slice_{i}", xy, preset.diameter, preset.thickness)
    add_fork_physics(root)
    add_support_sensors(root)
    return compile_scene(root)


def run_pick_place(
    q_ref: np.ndarray,
    t_ref: np.ndarray,
    times: PlaceTimes,
    slice_xy: tuple[float, float],
    plate_xy: tuple[float, float],
    tomato: str | TomatoPreset = "firm",
    settle_s: float = 0.3,
    on_frame: FrameCallback | None = None,
    frame_dt: float = 1 / 30,
    plate: Plate | None = None,
) -> PlaceResult:
    """Run one pick-and-place on the UR5.

    Args:
        q_ref: (T, 6) the planned joint path [rad]; t_ref: (T,) its times [s].
        times: when the take's lift ends and its turn starts (``PlaceTimes``).
        slice_xy: where the slice really lies [m]; plate_xy: the target, where its centre is
            to land (and the plate's centre unless ``plate`` says otherwise).
        tomato: the slice; settle_s: the slice settles this long first [s].
        on_frame: called with (model, data) every ``frame_dt`` of simulated time (read only).
        plate: the plate (default: ``Plate(plate_xy)``).
    """
    q_ref, t_ref = np.asarray(q_ref, float), np.asarray(t_ref, float) - float(t_ref[0])
    if q_ref.ndim != 2 or q_ref.shape[1] != 6 or len(t_ref) != len(q_ref) or len(q_ref) < 2:
        raise ConfigError(f"q_ref: shape {q_ref.shape}; give (T, 6) with T = len(t_ref) >= 2")
    preset = resolve_preset(tomato)
    model = build_place_model(slice_xy, plate or Plate(plate_xy), preset)
    data = mujoco.MjData(model)
    joint_ids = [model.joint(n).id for n in UR5.joint_names]
    qadr = np.array([model.jnt_qposadr[j] for j in joint_ids])
    act = np.array([a for a in range(model.nu) if model.actuator_trnid[a, 0] in joint_ids])
    data.qpos[qadr], data.ctrl[act] = q_ref[0], q_ref[0]
    mujoco.mj_forward(model, data)
    skewer = Skewer(model, data, preset)
    reference = _Reference(q_ref, t_ref)
    gain = feedforward_ctrl(model, np.zeros(6), np.ones(6), act)
    lift_end = settle_s + times.lift_s
    pickup = Measurements(model, data, skewer, lift_end, lift_end - AVERAGE_S)
    end = settle_s + t_ref[-1] + SETTLE_S
    place = PlaceMeasure(model, data, skewer, settle_s + times.turn_s, end)
    picked, next_frame, wall0 = None, 0.0, time.perf_counter()
    for _ in range(int(round(end / model.opt.timestep))):
        q_now, v_now, _ = reference.at(data.time - settle_s)
        data.ctrl[act] = q_now + gain * v_now
        mujoco.mj_step(model, data)
        skewer.step_update(model, data)
        if picked is None:
            pickup.after_step(model, data)
            if data.time >= lift_end - 1e-9:
                picked = pickup.result(data, slice_xy, time.perf_counter() - wall0)
        place.after_step(model, data)
        if on_frame is not None and data.time >= next_frame:
            on_frame(model, data)
            next_frame += frame_dt
        if not np.isfinite(data.qpos).all():
            break
    if picked is None:
        picked = pickup.result(data, slice_xy, time.perf_counter() - wall0)
    return place.result(data, picked, plate_xy, preset)


def pick_and_place(
    plan,
    times: PlaceTimes,
    plate_xy: tuple[float, float],
    tomato: str | TomatoPreset = "firm",
    seed: int = 0,
    slice_error_m: float = 0.0,
    on_frame: FrameCallback | None = None,
    frame_dt: float = 1 / 30,
) -> PlaceResult:
    """Execute a pick-and-place plan on the UR5; the slice at the plan's target, moved by
    ``slice_error_m`` in a seeded direction (``pickup.perturbed_slice_xy``)."""
    if plan.best is None:
        raise ConfigError(f"plan at {plan.target_xy}: no feasible rotation; nothing to run")
    slice_xy = perturbed_slice_xy(plan.target_xy, seed, slice_error_m)
    return run_pick_place(
        plan.path_q,
        plan.path_t,
        times,
        slice_xy,
        plate_xy,
        tomato,
        on_frame=on_frame,
        frame_dt=frame_dt,
    )
