"""The planners benchmark, plans: every planner on the same cells, with the same
checks (executed path, contacts) and the same cost.

Two sets of jobs in one folder:

- maps: ``StudyConfig.map_specs`` on the grid of slice centres at ``map_step`` (10 cm:
  441 cells over [-1, 1]^2 m);
- series: ``series_specs`` (the tube at every eps x delta, beside grid, refined and
  freeyaw) on ``series_cells`` slice centres drawn uniformly (seeded) from the annulus
  ``SERIES_RADII`` about the UR5 base.

A job is one (spec, cell): planned, timed (CPU seconds of the worker process: one core,
numba single-threaded) and stored as a line of ``rows.jsonl`` tagged with the config hash;
``manifest.json`` holds the config and one entry per session. A rerun resumes: finished
jobs are skipped, a torn last line (a kill) is dropped. The study's tables and figures are
made from the rows (``study_table``) and ``cost_curves``.
"""

from __future__ import annotations

import dataclasses
import functools
import itertools
import math
import statistics
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from rotclone_sim.constants import DEFAULT_DEMO
from rotclone_sim.errors import ConfigError
from rotclone_sim.planning.plan import summarize_rotations
from rotclone_sim.planning.planner import PlannerConfig
from rotclone_sim.planning.registry import PlannerSpec, cached_planner
from rotclone_sim.provenance import demo_identity
from rotclone_sim.rowfile import RunFormat
from rotclone_sim.runfolder import row_from_json, run_jobs
from rotclone_sim.sweep.records import plan_summary

SERIES_RADII = (0.25, 0.85)
"""The series' cells are drawn uniformly over this annulus about the base [m]: the UR5's
reach (0.85 m, ``docs``) less the column it cannot fold into."""
TUBE_EPS_M = (0.0, 0.002, 0.005, 0.01, 0.02)
"""The series' tube radii [m] (the issue's eps in {0, 2, 5, 10, 20} mm)."""
TUBE_DELTA_DEG = (0.0, 10.0)
"""The series' tilt caps [deg]."""
MAP_EPS_M = (0.0, 0.005, 0.02)
"""The maps' tube radii [m], each at ``MAP_DELTA_DEG``."""
MAP_DELTA_DEG = 10.0
"""The maps' tilt cap [deg] (the tube's default)."""
RIVALS = (PlannerSpec("grid"), PlannerSpec("refined"), PlannerSpec("freeyaw"))
"""The planners without a tube."""


def _tubes(eps: tuple[float, ...], deltas: tuple[float, ...]) -> tuple[PlannerSpec, ...]:
    return tuple(PlannerSpec("tube", e, d) for d in deltas for e in eps)


@dataclass(frozen=True)
class StudyConfig:
    """Everything that changes the plans' numbers (its identity guards resuming)."""

    map_step: float = 0.1
    """spacing of the maps' cells [m] over [-map_extent, map_extent]^2"""
    map_extent: float = 1.0
    """half side of the maps' square [m]"""
    series_cells: int = 40
    """number of the series' cells"""
    seed: int = 0
    """seed of the series' cells"""
    rotations: int = PlannerConfig.rotations
    """the grid's N (the bracket of refined and tube)"""
    demo: str = str(DEFAULT_DEMO)
    """the demo file"""
    map_specs: tuple[PlannerSpec, ...] = RIVALS + _tubes(MAP_EPS_M, (MAP_DELTA_DEG,))
    """the planners of the maps"""
    series_specs: tuple[PlannerSpec, ...] = RIVALS + _tubes(TUBE_EPS_M, TUBE_DELTA_DEG)
    """the planners of the series"""

    def __post_init__(self) -> None:
        if not (math.isfinite(self.map_step) and self.map_step > 0):
            raise ConfigError(f"map_step: {self.map_step!r}; give a positive spacing [m]")
        if not (math.isfinite(self.map_extent) and self.map_extent >= 0):
            raise ConfigError(f"map_extent: {self.map_extent!r}; give a half side >= 0 [m]")
        if self.series_cells < 0:
            raise ConfigError(f"series_cells: {self.series_cells}; give a count >= 0")
        if not Path(self.demo).is_file():
            raise ConfigError(f"demo: {self.demo} does not exist; give a recording CSV")
        PlannerConfig(rotations=self.rotations)  # validates rotations

    @classmethod
    def quick(cls) -> StudyConfig:
        """The CI-sized study: maps at 0.5 m (25 cells), 6 series cells, every planner."""
        return cls(map_step=0.5, series_cells=6)

    def map_cells(self) -> list[tuple[float, float]]:
        """Cell centres (x, y) [m] of the maps, row by row."""
        n = int(math.floor(2 * self.map_extent / self.map_step + 1e-9)) + 1
        axis = [round(-self.map_extent + i * self.map_step, 10) for i in range(n)]
        return [(x, y) for y in axis for x in axis]

    def series_xy(self) -> list[tuple[float, float]]:
        """The series' cell centres (x, y) [m]: uniform over the annulus, seeded."""
        rng = np.random.default_rng(self.seed)
        lo, hi = SERIES_RADII
        r = np.sqrt(rng.uniform(lo**2, hi**2, self.series_cells))
        a = rng.uniform(0, 2 * math.pi, self.series_cells)
        xy = np.round(np.stack([r * np.cos(a), r * np.sin(a)], axis=1), 4)
        return [(float(x), float(y)) for x, y in xy]

    def jobs(self) -> list[Job]:
        """Every (spec, cell) of the maps, then of the series."""
        return [Job("map", s.key, x, y) for s in self.map_specs for x, y in self.map_cells()] + [
            Job("series", s.key, x, y) for s in self.series_specs for x, y in self.series_xy()
        ]

    def spec(self, key: str) -> PlannerSpec:
        """The spec of ``key`` (a ``PlannerSpec.key``)."""
        for s in (*self.map_specs, *self.series_specs):
            if s.key == key:
                return s
        raise KeyError(key)

    def identity(self) -> dict:
        """The config as stored in the manifest (the demo by package-relative name and
        content hash)."""
        doc = dataclasses.asdict(self)
        doc["demo"], doc["demo_sha256"] = demo_identity(Path(self.demo))
        doc["kind"] = "planners"
        return doc


@dataclass(frozen=True)
class Job:
    """One plan of the study: ``part`` 'map' or 'series', the spec's key, the cell [m]."""

    part: str
    spec: str
    x: float
    y: float


@dataclass(frozen=True)
class PlanRow:
    """One planned job (a line of ``rows.jsonl``).

    Attributes:
        part, spec, x, y: the job.
        feasible: the plan has a feasible best candidate.
        reason: '' or the furthest failure's reason (``selection_key``).
        cost: the best cost [rad] (path length), None when infeasible.
        rotation_deg: the best candidate's rotation [deg], None when infeasible.
        cpu_s, wall_s: time of ``plan`` [s]: CPU of the worker process, and wall clock.
        graph: the DP graph sizes of tube and freeyaw (layers, samples, nodes, edges,
            solves), {} for grid and refined.
    """

    part: str
    spec: str
    x: float
    y: float
    feasible: bool
    reason: str
    cost: float | None
    rotation_deg: float | None
    cpu_s: float
    wall_s: float
    graph: dict = field(default_factory=dict)

    @property
    def job(self) -> Job:
        return Job(self.part, self.spec, self.x, self.y)


def plan_job(config: StudyConfig, job: Job) -> PlanRow:
    """Plan one job and time it (a worker task)."""
    spec = config.spec(job.spec)
    planner = cached_planner(spec, config.demo, config.rotations)
    c0, w0 = time.process_time(), time.perf_counter()
    plan = planner.plan((job.x, job.y))
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0
    best = plan.best
    return PlanRow(
        part=job.part,
        spec=job.spec,
        x=job.x,
        y=job.y,
        feasible=best is not None,
        reason=plan_summary(plan).reason,
        cost=None if best is None else best.cost,
        rotation_deg=None if best is None else round(math.degrees(best.rotation_rad), 3),
        cpu_s=round(cpu, 4),
        wall_s=round(wall, 4),
        graph=dict(getattr(plan, "graph", {})),
    )


def run_plans(
    config: StudyConfig, out_dir: Path, workers: int = 2, progress: bool = True
) -> list[PlanRow]:
    """Plan (or resume) every job into ``out_dir`` (``runfolder.run_jobs``); the rows in
    job order."""

    def describe(row: PlanRow) -> str:
        cost = "infeasible" if row.cost is None else f"{row.cost:.3f} rad"
        return f"{row.part} {row.spec} ({row.x:+.2f}, {row.y:+.2f}): {cost}, {row.cpu_s:.2f} s"

    return run_jobs(
        Path(out_dir),
        config.identity(),
        config.jobs(),
        functools.partial(plan_job, config),
        fmt=PLANS_FORMAT,
        workers=workers,
        progress="planners" if progress else None,
        describe=describe,
        unit="plan",
    ).rows


def _job_of(row: PlanRow) -> Job:
    return row.job


PLANS_FORMAT = RunFormat("planners", functools.partial(row_from_json, PlanRow), _job_of)
"""The rows of the plans part (``runfolder.run_jobs``)."""


@dataclass(frozen=True)
class StudyLine:
    """One planner of one part of the study (a line of ``table.csv``).

    Attributes:
        part, spec, label: the part ('map' or 'series') and the planner.
        cells, feasible: cells planned, cells with a feasible plan.
        area_m2: feasible area [m^2] (maps: feasible x map_step^2), None for the series.
        common: cells feasible for every planner of the part.
        mean_cost, median_cost: over the common cells [rad], None without any.
        gain_vs_grid: mean of grid cost minus this cost over the common cells [rad].
        cpu_median_s, cpu_p95_s: plan time per cell on one core [s].
        nodes, edges: median DP graph size over the feasible cells (None: no DP).
    """

    part: str
    spec: str
    label: str
    cells: int
    feasible: int
    area_m2: float | None
    common: int
    mean_cost: float | None
    median_cost: float | None
    gain_vs_grid: float | None
    cpu_median_s: float
    cpu_p95_s: float
    nodes: int | None
    edges: int | None


def study_table(config: StudyConfig, rows: list[PlanRow]) -> list[StudyLine]:
    """The table of the study from its rows (both parts, planners in config order)."""
    out = []
    for part, specs in (("map", config.map_specs), ("series", config.series_specs)):
        by_spec = {s.key: [r for r in rows if r.part == part and r.spec == s.key] for s in specs}
        if not any(by_spec.values()):
            continue
        feasible_sets = [{(r.x, r.y) for r in rs if r.feasible} for rs in by_spec.values()]
        common = set.intersection(*feasible_sets) if feasible_sets else set()
        grid = {(r.x, r.y): r.cost for r in by_spec.get("grid", []) if r.cost is not None}
        for s in specs:
            rs = by_spec[s.key]
            costs = [r.cost for r in rs if (r.x, r.y) in common and r.cost is not None]
            gains = [
                grid[r.x, r.y] - r.cost
                for r in rs
                if (r.x, r.y) in common and r.cost is not None and (r.x, r.y) in grid
            ]
            cpu = sorted(r.cpu_s for r in rs)
            nodes = [r.graph["nodes"] for r in rs if r.feasible and "nodes" in r.graph]
            edges = [r.graph["edges"] for r in rs if r.feasible and "edges" in r.graph]
            n_ok = sum(r.feasible for r in rs)
            out.append(
                StudyLine(
                    part=part,
                    spec=s.key,
                    label=s.label,
                    cells=len(rs),
                    feasible=n_ok,
                    area_m2=round(n_ok * config.map_step**2, 4) if part == "map" else None,
                    common=len(costs),
                    mean_cost=_round(statistics.fmean(costs)) if costs else None,
                    median_cost=_round(statistics.median(costs)) if costs else None,
                    gain_vs_grid=_round(statistics.fmean(gains)) if gains else None,
                    cpu_median_s=_round(statistics.median(cpu)) if cpu else 0.0,
                    cpu_p95_s=_round(float(np.percentile(cpu, 95))) if cpu else 0.0,
                    nodes=int(statistics.median(nodes)) if nodes else None,
                    edges=int(statistics.median(edges)) if edges else None,
                )
            )
    return out


def _round(x: float) -> float:
    return round(float(x), 4)


def nesting(
    specs: tuple[PlannerSpec, ...], cells: list[tuple[float, float]], rows: list[PlanRow]
) -> tuple[int, int, float, int]:
    """Of the tubes among ``specs`` on ``cells``: (pairs compared, pairs where the wider
    tube (both radii at least the narrower's) costs more, the largest excess [rad], cells a
    wider tube lost). The DP's samples nest; the SLSQP polish is local, so its final cost
    need not."""
    row = {(r.spec, r.x, r.y): r for r in rows if r.part == "series"}
    tubes = [s for s in specs if s.name == "tube"]
    pairs = worse = lost = 0
    excess = 0.0
    for a, b in itertools.permutations(tubes, 2):
        sa, sb = a.tube_settings(), b.tube_settings()
        if not (sb.eps_m >= sa.eps_m and sb.delta_deg >= sa.delta_deg):
            continue
        for x, y in cells:
            narrow, wide = row.get((a.key, x, y)), row.get((b.key, x, y))
            if narrow is None or wide is None or not narrow.feasible:
                continue
            pairs += 1
            if not wide.feasible:
                lost += 1
            elif (
                wide.cost is not None and narrow.cost is not None and wide.cost > narrow.cost + 1e-9
            ):
                worse += 1
                excess = max(excess, wide.cost - narrow.cost)
    return pairs, worse, excess, lost


def cost_curve(
    config: StudyConfig, xy: tuple[float, float], step_deg: float = 1.0
) -> dict[str, Any]:
    """The rigid clone's best cost against its rotation at one cell: theta [deg] every
    ``step_deg`` and at the grid's rotations, and the cheapest feasible cost there [rad]
    (None: infeasible), every
    candidate fully checked (``Planner.evaluate_thetas``); with refined's plan there
    (``refined``: rotation [deg] and cost [rad], None without one)."""
    planner = cached_planner(PlannerSpec("grid"), config.demo, config.rotations)
    grid_deg = 360.0 * np.arange(config.rotations) / config.rotations
    thetas = np.radians(np.union1d(np.arange(0.0, 360.0, step_deg), grid_deg))
    summaries = summarize_rotations(planner.evaluate_thetas(xy, thetas, exhaustive=False))
    best = cached_planner(PlannerSpec("refined"), config.demo, config.rotations).plan(xy).best
    return {
        "x": xy[0],
        "y": xy[1],
        "theta_deg": [round(float(math.degrees(t)), 6) for t in thetas],
        "cost": [s.cost if s.feasible else None for s in summaries],
        "refined": None
        if best is None
        else {"rotation_deg": math.degrees(best.rotation_rad), "cost": best.cost},
    }
