"""Robustness of the tilt pickup: success rate against one factor at a time.

Each factor (``FACTORS``) is set to each of its levels while every other one stays nominal
(the shipped demo, the preset's own figures, a 3 mm position error); a level of a preset
is ``per_level`` runs. Run ``i`` of every level plans the slice location
``regression.LOCATIONS[(LOCATION_STRIDE * i) % 40]`` and offsets the slice by
``population.position_offset(i, sigma)``, so the levels of a factor are compared on the same
runs. A run is identified by its settings (``RunSpec``): the nominal run, a level of every
factor, is run once and counted for each.

The folder: ``rows.jsonl`` (one line per finished run, tagged with the config hash),
``manifest.json`` (the config and one entry per session with its environment), ``lock``,
and once done ``rates.csv``, ``rates.json`` and a figure ``<factor>.png`` per factor. A rerun
resumes: finished runs are skipped, a torn last line (a kill) is dropped.
"""

from __future__ import annotations

import csv
import dataclasses
import functools
import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rotclone_sim.constants import DEFAULT_DEMO
from rotclone_sim.errors import ConfigError
from rotclone_sim.models.tomato import get_preset
from rotclone_sim.models.ur5_visuals import visual_source
from rotclone_sim.physics.population import position_offset
from rotclone_sim.physics.regression import LOCATIONS, wilson_interval
from rotclone_sim.runfolder import run_jobs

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
PRESETS = ("firm", "ripe")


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
class RobustnessConfig:
    """What to sweep.

    Attributes:
        factors: names of ``FACTORS``.
        presets: tomato preset names.
        per_level: runs per level and preset.
        quick: the factors' ``quick`` levels (two each) instead of their full levels.
        hold_s: hold at the end of each pickup [s].
    """

    factors: tuple[str, ...] = tuple(FACTORS)
    presets: tuple[str, ...] = PRESETS
    per_level: int = 4
    quick: bool = False
    hold_s: float = 1.0

    def __post_init__(self) -> None:
        unknown = [f for f in self.factors if f not in FACTORS]
        if unknown or not self.factors:
            raise ConfigError(f"robustness factors: {unknown or '[]'}; use {sorted(FACTORS)}")
        for p in self.presets:
            get_preset(p)
        if not isinstance(self.per_level, int) or self.per_level < 1:
            raise ConfigError(f"per_level: {self.per_level!r}; give an integer >= 1")
        if not (math.isfinite(self.hold_s) and self.hold_s >= 0.5):
            raise ConfigError(f"hold_s: {self.hold_s!r}; give at least 0.5 s (the average)")

    def levels(self, factor: str) -> tuple[float, ...]:
        f = FACTORS[factor]
        return f.quick if self.quick else f.levels

    def cells(self) -> list[tuple[str, float, str, list[RunSpec]]]:
        """(factor, level, preset, its runs) of every point of the sweep."""
        return [
            (
                f,
                level,
                p,
                [RunSpec.nominal(p, i, **{f: level}) for i in range(self.per_level)],
            )
            for f in self.factors
            for level in self.levels(f)
            for p in self.presets
        ]

    def runs(self) -> list[RunSpec]:
        """Every distinct run, each once, ordered by planner variant and location."""
        unique = {s for *_, specs in self.cells() for s in specs}
        return sorted(unique, key=lambda s: (s.depth_mm, s.index, dataclasses.astuple(s)))

    def identity(self) -> dict:
        """The config as JSON: what a resumed sweep must match (with the physics version)."""
        from rotclone_sim.physics.pickup import PHYSICS_MODEL_VERSION

        return {
            "kind": "robustness",
            "physics_model_version": PHYSICS_MODEL_VERSION,
            "levels": {f: list(self.levels(f)) for f in self.factors},
            "presets": list(self.presets),
            "per_level": self.per_level,
            "hold_s": self.hold_s,
            "location_stride": LOCATION_STRIDE,
        }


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
    return Planner(TaskTrajectory(demo.t, poses), PlannerConfig(rotations=16))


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


def run_one(spec: RunSpec, hold_s: float = 1.0) -> RobustRow:
    """Plan and run one pickup of ``spec`` in physics (a worker task)."""
    from rotclone_sim.physics.pickup import run_pickup

    location = (LOCATION_STRIDE * spec.index) % len(LOCATIONS)
    plan = _plan(spec.depth_mm, location)
    lift_start, lift_accel = lift_phase()
    commanded = lift_accel * spec.lift_factor
    if plan.best is None:
        return RobustRow(
            dataclasses.asdict(spec), location, "unplanned", 0.0, {}, commanded, 0.0, 0.0, 0, 0.0
        )
    nominal = get_preset(spec.preset)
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


@dataclass(frozen=True)
class LevelRate:
    """Success rate at one level of one factor for one preset, with its 95 % Wilson
    interval, the count of each outcome and the mean measured peak acceleration of the fork
    tip over the lift [m/s^2]."""

    factor: str
    level: float
    preset: str
    successes: int
    n: int
    low: float
    high: float
    outcomes: dict[str, int]
    tip_peak_accel_mps2: float

    @property
    def rate(self) -> float:
        return self.successes / self.n if self.n else float("nan")


@dataclass(frozen=True)
class RobustnessResult:
    """Where the sweep wrote, its rates, and timing (``computed`` runs in ``wall_s`` s)."""

    out_dir: Path
    rates: list[LevelRate]
    wall_s: float
    computed: int


def run_robustness(
    config: RobustnessConfig, out_dir: Path, workers: int = 2, progress: bool = True
) -> RobustnessResult:
    """Run (or resume) the sweep into ``out_dir`` (``runfolder.run_jobs``: its lock,
    manifest and resuming; a folder of another config raises ConfigError, Ctrl-C keeps the
    finished runs); then write the rates and figures."""

    def describe(row: RobustRow) -> str:
        s = row.key
        return f"{s.preset} run {s.index} {_diff(s)}: {row.outcome}"

    out_dir = Path(out_dir)
    run = run_jobs(
        out_dir,
        config.identity(),
        config.runs(),
        functools.partial(run_one, hold_s=config.hold_s),
        RobustRow.from_json,
        lambda row: row.key,
        workers=workers,
        progress="robustness" if progress else None,
        describe=describe,
        session_extra={"ur5_visuals": visual_source("ur5")},
    )
    table = rates(config, run.rows)
    write_rates(out_dir, table)
    return RobustnessResult(out_dir, table, run.wall_s, run.computed)


def _diff(spec: RunSpec) -> str:
    """The factors of ``spec`` off nominal, e.g. 'mass_factor=0.5' ('nominal' if none)."""
    off = [
        f"{f.name}={getattr(spec, f.name):g}"
        for f in FACTORS.values()
        if getattr(spec, f.name) != f.nominal
    ]
    return ", ".join(off) or "nominal"


def rates(config: RobustnessConfig, rows: list[RobustRow]) -> list[LevelRate]:
    """The rate of every (factor, level, preset) of ``config`` from the runs ``rows``."""
    by_key = {r.key: r for r in rows}
    out = []
    for factor, level, preset, specs in config.cells():
        group = [by_key[s] for s in specs if s in by_key]
        k = sum(r.outcome == "held" for r in group)
        low, high = wilson_interval(k, len(group))
        outcomes: dict[str, int] = {}
        for r in group:
            outcomes[r.outcome] = outcomes.get(r.outcome, 0) + 1
        accel = float(np.mean([r.tip_peak_accel_mps2 for r in group])) if group else 0.0
        out.append(LevelRate(factor, level, preset, k, len(group), low, high, outcomes, accel))
    return out


OUTCOME_COLUMNS = ("held", "hanging", "dropped", "missed", "unstable", "unplanned")


def write_rates(out_dir: Path, table: list[LevelRate]) -> None:
    """``rates.csv`` (one line per factor, level and preset, a column per outcome) and
    ``rates.json``."""
    with (Path(out_dir) / "rates.csv").open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(
            ["factor", "level", "preset", "successes", "n", "rate", "low", "high", *OUTCOME_COLUMNS]
            + ["tip_peak_accel_mps2"]
        )
        for r in table:
            w.writerow(
                [
                    r.factor,
                    r.level,
                    r.preset,
                    r.successes,
                    r.n,
                    f"{r.rate:.4f}",
                    f"{r.low:.4f}",
                    f"{r.high:.4f}",
                    *(r.outcomes.get(o, 0) for o in OUTCOME_COLUMNS),
                    f"{r.tip_peak_accel_mps2:.3f}",
                ]
            )
    docs = [dict(dataclasses.asdict(r), rate=r.rate) for r in table]
    lift_start, lift_accel = lift_phase()
    (Path(out_dir) / "rates.json").write_text(
        json.dumps(
            {
                "rates": docs,
                "demo_lift": {"start_s": lift_start, "peak_accel_mps2": lift_accel},
            },
            indent=1,
        )
    )
