"""Pick-and-place on the fork rig: the shipped tilt take, then the place phase
(``motion.place``) over a plate on the rig's table, the fork kinematic (``physics.rig``).

The slice lies on the board at the origin (or, for a control, on the plate); the plate is
centred at ``plate_offset`` from the board's centre, its top level with the board's, and the
place phase aims the slice's centre at the plate's centre. The pickup is measured up to the
end of the take (``physics.outcome``, its last ``AVERAGE_S``: the take's own hold), the place
over the run's last ``AVERAGE_S`` (``physics.place``).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import mujoco
import numpy as np

from rotclone_sim.errors import ConfigError
from rotclone_sim.models.plate import PLATE_RADIUS
from rotclone_sim.models.tomato import PHYSICS_OPTIONS, TomatoPreset
from rotclone_sim.motion.place import PlaceMotion, place_path
from rotclone_sim.physics.outcome import AVERAGE_S, Measurements
from rotclone_sim.physics.place import SETTLE_S as PLACE_SETTLE_S
from rotclone_sim.physics.place import PlaceMeasure, PlaceResult
from rotclone_sim.physics.rig import (
    BOARD_TOP,
    SETTLE_S,
    TAKE_DEPTH,
    TipDriver,
    _take_path,
    build_rig_model,
)
from rotclone_sim.physics.skewer import Skewer

BOARD_HALF = 0.1
"""Half side of the rig's board [m] (``physics.rig``)."""


@dataclass(frozen=True)
class PlaceRigRun:
    """One pick-and-place on the rig.

    Attributes:
        preset: the slice.
        plate_offset: the plate's centre from the board's (dx, dy) [m]; the target.
        motion: the place phase's figures.
        depth_m: where the take's tips end below the slice's top as it rests [m] (negative:
            above it, a hover that never pierces; ``rig.TipDriver.after_settle``).
        slice_on_plate: the slice starts on the plate at the target instead of on the board
            (a control: it was never carried, so it must not count as placed).
        slice_offset_m: the slice's centre from where the take expects it (dx, dy) [m] (its
            position error).
        timestep: the physics step [s].
    """

    preset: TomatoPreset
    plate_offset: tuple[float, float] = (0.0, 0.22)
    motion: PlaceMotion = field(default_factory=PlaceMotion)
    depth_m: float = 0.0055
    slice_on_plate: bool = False
    slice_offset_m: tuple[float, float] = (0.0, 0.0)
    timestep: float = float(PHYSICS_OPTIONS["timestep"])  # type: ignore[arg-type]

    def __post_init__(self) -> None:
        if not (math.isfinite(self.depth_m) and -0.05 < self.depth_m < self.preset.thickness):
            raise ConfigError(
                f"PlaceRigRun.depth_m: {self.depth_m!r}; give a depth below the slice's top "
                f"under {self.preset.thickness} m (negative: above it)"
            )
        dx, dy = self.plate_offset
        if not all(map(math.isfinite, (dx, dy))) or (
            max(abs(dx), abs(dy)) < BOARD_HALF + PLATE_RADIUS
        ):
            raise ConfigError(
                f"PlaceRigRun.plate_offset: {self.plate_offset!r}; give an offset with |dx| "
                f"or |dy| >= {BOARD_HALF + PLATE_RADIUS} m (the plate beside the board)"
            )


def rig_place_path(run: PlaceRigRun) -> tuple[np.ndarray, np.ndarray, float, float]:
    """The take and its place phase: times (T,) [s] from 0, tip poses (T, 4, 4) in the
    slice frame, when the take ends and when the turn starts [s]."""
    t_take, poses, _ = _take_path("tilt")
    t_place, place, _ = place_path(poses[-1], run.plate_offset, run.motion)
    t = np.concatenate([t_take, t_take[-1] + t_place])
    take_end = float(t_take[-1])
    return t, np.concatenate([poses, place]), take_end, take_end + float(run.motion.ends_s[1])


def run_rig_place(run: PlaceRigRun) -> PlaceResult:
    """Drive the fork along the take and its place phase; measure the pickup and the place."""
    t_path, poses, take_end, turn_from = rig_place_path(run)
    start = run.plate_offset if run.slice_on_plate else (0.0, 0.0)
    start = (start[0] + run.slice_offset_m[0], start[1] + run.slice_offset_m[1])
    model = build_rig_model(
        run.preset, run.timestep, (5, 5, 1), plate_xy=run.plate_offset, slice_xy=start
    )
    data = mujoco.MjData(model)
    shift = (run.preset.thickness / 2 - TAKE_DEPTH) - run.depth_m  # move the path up
    centre = np.array([0.0, 0.0, BOARD_TOP + run.preset.thickness / 2 + shift])
    drive = TipDriver(model, data, t_path, poses[:, :3, 3] + centre, poses[:, :3, :3])
    drive(0.0)
    mujoco.mj_forward(model, data)
    skewer = Skewer(model, data, run.preset)
    pickup_end = SETTLE_S + take_end
    pickup = Measurements(model, data, skewer, pickup_end, pickup_end - AVERAGE_S)
    end = SETTLE_S + t_path[-1] + PLACE_SETTLE_S
    place = PlaceMeasure(model, data, skewer, SETTLE_S + turn_from, end)
    picked = None
    wall0 = time.perf_counter()
    for _ in range(int(round(end / run.timestep))):
        drive.after_settle(skewer.material, data, BOARD_TOP + run.preset.thickness)
        drive(data.time)
        mujoco.mj_step(model, data)
        skewer.step_update(model, data)
        if picked is None:
            pickup.after_step(model, data)
            if data.time >= pickup_end - 1e-9:
                picked = pickup.result(data, start, time.perf_counter() - wall0)
        place.after_step(model, data)
        if not np.isfinite(data.qpos).all():
            break
    if picked is None:  # diverged before the take's end
        picked = pickup.result(data, start, time.perf_counter() - wall0)
    return place.result(data, picked, run.plate_offset, run.preset)
