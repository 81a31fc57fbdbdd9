"""One run of the robustness study: the tilt demo planned at a pierce depth and location,
the slice set to the run's factors, the lift sped up, the fork tip's acceleration measured.

Each factor (``FACTORS``) has levels and a nominal value; a run (``RunSpec``) is every
factor's value and the run index ``i``, which plans the slice location
``regress.LOCATIONS[(LOCATION_STRIDE * i) % 40]`` and offsets the slice by
``population.position_offset(i, sigma)``, so the levels of a factor are compared on the same
runs.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass

import numpy as np

from rotclone_sim.constants import DEFAULT_DEMO
from rotclone_sim.models.tomato import TomatoPreset
from rotclone_sim.physics.population import position_offset
from rotclone_sim.studies.regress import LOCATIONS

DEMO_DEPTH_M = 0.0055
"""Depth of the shipped demo's tips below the slice's top at the end of the pierce [m]."""
LIFT_START_TOLERANCE_M = 0.0005
"""The lift starts where the tip last lies within this of its lowest height [m]."""
LOCATION_STRIDE = 13
"""Run ``i`` plans location ``(13 i) % 40`` of the regression set (13 and 40 coprime: the
first runs spread over the five circles)."""
TIP_SAMPLE_S = 0.01
"""Sampling interval of the fork tip's height for its measured acceleration [s]."""


@dataclass(frozen=True)
class Factor:
    """One factor of the sweep.

    Attributes:
        name: key (a ``RunSpec`` field).
        label: axis label, with the unit of the levels.
        levels: the full sweep's levels; quick: the ``--quick`` levels.
        nominal: the value every other factor's runs use.
    """

    name: str
    label: str
    levels: tuple[float, ...]
    quick: tuple[float, ...]
    nominal: float


FACTORS: dict[str, Factor] = {
    f.name: f
    for f in (
        Factor("depth_mm", "pierce depth below the top [mm]", (1, 2.5, 4, 5.5, 7), (1, 7), 5.5),
        Factor("mass_factor", "slice mass [x the nominal 25 g]", (0.5, 1, 2, 4), (0.5, 4), 1),
        Factor("diameter_mm", "slice diameter [mm]", (60, 66, 75), (60, 75), 66),
        Factor("thickness_mm", "slice thickness [mm]", (6, 8, 10, 12), (6, 12), 8),
        Factor("toughness", "fracture toughness [N/m]", (130, 265, 400), (130, 400), 130),
        Factor("steel_friction", "flesh-steel friction", (0.1, 0.18, 0.3), (0.1, 0.3), 0.18),
        Factor("sigma_mm", "slice position error sigma [mm]", (0, 3, 6, 10, 15), (0, 15), 3),
        Factor(
            "lift_factor",
            "lift acceleration [x the demo's]",
            (1, 16, 100, 400, 1600),
            (1, 1600),
            1,
        ),
    )
}
"""The factors. Ranges: docs/physics.md (steel friction: one published figure, 0.18; 0.1-0.3
is a sensitivity range, not a measured spread). ``lift_factor`` k runs the lift phase
1/sqrt(k) as long, so its accelerations are k times the demo's."""


@dataclass(frozen=True)
class RunSpec:
    """The settings of one physics run (every factor's value and the run index)."""

    preset: str
    depth_mm: float
    mass_factor: float
    diameter_mm: float
    thickness_mm: float
    toughness: float
    steel_friction: float
    sigma_mm: float
    lift_factor: float
    index: int

    @classmethod
    def nominal(cls, preset: str, index: int, **levels: float) -> RunSpec:
        """The nominal run ``index`` of ``preset`` with the given factors changed."""
        values = {f.name: f.nominal for f in FACTORS.values()}
        return cls(preset=preset, index=index, **{**values, **levels})


@dataclass(frozen=True)
class RobustRow:
    """One finished run: its settings, where it planned, and what happened.

    Attributes:
        spec: the run's settings (``RunSpec`` fields, as a dict).
        location_index: its location in ``regression.LOCATIONS``.
        outcome: a ``outcome.OUTCOMES`` name, or 'unplanned' (no feasible plan).
        carried_fraction: carried fraction of the weight (``PickupResult``).
        warnings: MuJoCo warnings by name (a warning makes the run ``unstable``).
        commanded_lift_accel_mps2: peak vertical acceleration of the planned tip path over
            the lift [m/s^2]; tip_peak_accel_mps2: the fork tip's measured one (10 ms
            samples) from the lift's start to the end [m/s^2].
        max_tracking_error_rad: largest joint tracking error [rad]; tears: tear events.
        wall_s: wall time of the physics [s].
    """

    spec: dict
    location_index: int
    outcome: str
    carried_fraction: float
    warnings: dict
    commanded_lift_accel_mps2: float
    tip_peak_accel_mps2: float
    max_tracking_error_rad: float
    tears: int
    wall_s: float

    @property
    def key(self) -> RunSpec:
        return RunSpec(**self.spec)

    @classmethod
    def from_json(cls, doc: dict) -> RobustRow:
        try:
            row = cls(**doc)
            row.key  # noqa: B018 (checks the spec's fields)
        except TypeError as exc:
            raise ValueError(str(exc)) from None
        return row


@functools.cache
def _planner(depth_mm: float):
    """The tilt demo's planner (16 rotations) with the tips ending ``depth_mm`` below the
    slice's top (the whole task path raised by ``DEMO_DEPTH_M - depth``); one per process."""
    from rotclone_sim.motion.trajectory import TaskTrajectory
    from rotclone_sim.planning import PlannerConfig
    from rotclone_sim.planning.planner import Planner

    demo = TaskTrajectory.from_file(DEFAULT_DEMO)
    poses = demo.T_slice_tip.copy()
    poses[:, 2, 3] += DEMO_DEPTH_M - depth_mm / 1000
    return Planner(TaskTrajectory(demo.t, poses), PlannerConfig())


@functools.cache
def _plan(depth_mm: float, location_index: int):
    return _planner(depth_mm).plan(LOCATIONS[location_index])


@functools.cache
def lift_phase() -> tuple[float, float]:
    """Start of the demo's lift [s] (the tip last near its lowest point) and the peak
    vertical acceleration of its tip over the lift [m/s^2]."""
    from rotclone_sim.motion.trajectory import TaskTrajectory

    demo = TaskTrajectory.from_file(DEFAULT_DEMO)
    z = demo.T_slice_tip[:, 2, 3]
    start = int(np.nonzero(z <= z.min() + LIFT_START_TOLERANCE_M)[0][-1])
    accel = np.gradient(np.gradient(z, demo.t), demo.t)
    return float(demo.t[start]), float(np.abs(accel[start:]).max())


def scale_lift(t: np.ndarray, lift_start_s: float, factor: float) -> np.ndarray:
    """Times ``t`` [s] with everything after ``lift_start_s`` run 1/sqrt(``factor``) as long
    (accelerations ``factor`` times larger)."""
    t = np.asarray(t, float)
    scale = 1 / math.sqrt(factor)
    return np.where(t > lift_start_s, lift_start_s + (t - lift_start_s) * scale, t)


def run_one(spec: RunSpec, slices: dict[str, TomatoPreset], hold_s: float = 1.0) -> RobustRow:
    """Plan and run one pickup of ``spec`` in physics (a worker task); ``slices``: the
    study's slices by name (``spec.preset`` is one), their mass, diameter, thickness,
    toughness and steel friction set from the run's factors."""
    from rotclone_sim.physics.pickup import run_pickup

    location = (LOCATION_STRIDE * spec.index) % len(LOCATIONS)
    plan = _plan(spec.depth_mm, location)
    lift_start, lift_accel = lift_phase()
    commanded = lift_accel * spec.lift_factor
    if plan.best is None:
        return RobustRow(
            dataclasses.asdict(spec), location, "unplanned", 0.0, {}, commanded, 0.0, 0.0, 0, 0.0
        )
    nominal = slices[spec.preset]
    preset = dataclasses.replace(
        nominal,
        mass=nominal.mass * spec.mass_factor,
        diameter=spec.diameter_mm / 1000,
        thickness=spec.thickness_mm / 1000,
        toughness=spec.toughness,
        steel_friction=spec.steel_friction,
    )
    dx, dy = position_offset(spec.index, spec.sigma_mm / 1000)
    x, y = plan.target_xy
    samples: list[tuple[float, float]] = []

    def sample_tip(model, data) -> None:
        samples.append((float(data.time), float(data.site("fork/tip").xpos[2])))

    settle_s = 0.3
    result = run_pickup(
        plan.path_q,
        scale_lift(plan.path_t, lift_start, spec.lift_factor),
        "ur5",
        (x + dx, y + dy),
        preset,
        hold_s,
        settle_s=settle_s,
        on_frame=sample_tip,
        frame_dt=TIP_SAMPLE_S,
    )
    st, sz = np.array(samples).T
    accel = np.diff(sz, 2) / np.diff(st)[1:] ** 2
    in_lift = st[1:-1] >= settle_s + lift_start
    return RobustRow(
        spec=dataclasses.asdict(spec),
        location_index=location,
        outcome=result.outcome,
        carried_fraction=result.carried_fraction,
        warnings=result.warnings,
        commanded_lift_accel_mps2=commanded,
        tip_peak_accel_mps2=float(np.abs(accel[in_lift]).max()) if in_lift.any() else 0.0,
        max_tracking_error_rad=result.max_tracking_error_rad,
        tears=result.tears,
        wall_s=result.wall_s,
    )
