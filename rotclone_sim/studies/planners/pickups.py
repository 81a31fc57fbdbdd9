"""The planners benchmark, physics part: the chosen plan of each planner run in physics.

Each planner (``PlannerSpec``) plans every location of ``LOCATIONS`` (every second one of
the regression set: 20 locations on its five circles); at location ``i`` the slice is the
regression set's draw ``i`` of the slice population (its figures and position error), the
same slice for every planner, so the planners are compared on the same runs. The outcome is
the pickup's (``outcome.OUTCOMES``); success is ``held``. Rates carry 95 % Wilson
intervals, beside the mean cost of the plans: the cost-success trade-off of leaving the
demonstration.

The folder (``runfolder.run_jobs``): ``rows.jsonl``, ``manifest.json``, ``lock``; a rerun
resumes.
"""

from __future__ import annotations

import dataclasses
import functools
import statistics
from dataclasses import dataclass
from pathlib import Path

from rotclone_sim.constants import DEFAULT_DEMO
from rotclone_sim.planning.plan import Plan
from rotclone_sim.planning.planner import PlannerConfig
from rotclone_sim.planning.registry import PlannerSpec, cached_planner
from rotclone_sim.provenance import demo_identity
from rotclone_sim.rowfile import RunFormat
from rotclone_sim.runfolder import row_from_json, run_jobs
from rotclone_sim.studies.rates import held_tally
from rotclone_sim.studies.regress import LOCATIONS as REGRESSION_LOCATIONS
from rotclone_sim.studies.regress import PRESETS

LOCATIONS = REGRESSION_LOCATIONS[::2]
"""20 slice locations [m]: every second one of the regression set (4 on each circle)."""


@dataclass(frozen=True)
class PickupJob:
    """One run: the planner's key, the location index into ``LOCATIONS``, the preset."""

    spec: str
    index: int
    tomato: str


@dataclass(frozen=True)
class PlannerPickupRow:
    """One run (a line of ``rows.jsonl``): the job, the outcome (``outcome.OUTCOMES`` or
    'unplanned'), the carried fraction of the weight, the plan's cost [rad] (None: no
    plan) and the slice's population draw (``SliceDraw.to_json``)."""

    spec: str
    index: int
    tomato: str
    x: float
    y: float
    outcome: str
    carried_fraction: float
    cost: float | None
    draw: dict

    @property
    def job(self) -> PickupJob:
        return PickupJob(self.spec, self.index, self.tomato)


def run_jobs_planning_once(
    specs: tuple[PlannerSpec, ...], demo: str, rotations: int, jobs: list[PickupJob]
) -> list[PlannerPickupRow]:
    """Run a task's jobs (``run_jobs``' batch: the presets of one planner and location, as
    ``pickup_jobs`` orders them), planning each planner's location once for all of them
    (a plan is deterministic: the same plan a job would make alone)."""
    plans: dict[tuple[str, int], Plan] = {}
    rows = []
    for job in jobs:
        if (job.spec, job.index) not in plans:
            (spec,) = (s for s in specs if s.key == job.spec)
            plans[job.spec, job.index] = cached_planner(spec, demo, rotations).plan(
                LOCATIONS[job.index]
            )
        rows.append(run_plan(plans[job.spec, job.index], job))
    return rows


def run_plan(plan: Plan, job: PickupJob) -> PlannerPickupRow:
    """Run the plan of the job's planner at its location on the job's drawn slice."""
    from rotclone_sim.physics.pickup import run_pickup
    from rotclone_sim.physics.population import POPULATION, draw

    x, y = LOCATIONS[job.index]
    sample = draw(job.tomato, 2 * job.index, POPULATION)  # the regression set's draw
    row = functools.partial(PlannerPickupRow, job.spec, job.index, job.tomato, x, y)
    if plan.best is None or plan.path_q is None or plan.path_t is None:
        return row("unplanned", 0.0, None, sample.to_json())
    dx, dy = sample.offset_m
    result = run_pickup(plan.path_q, plan.path_t, "ur5", (x + dx, y + dy), sample.preset)
    return row(result.outcome, round(result.carried_fraction, 4), plan.best.cost, sample.to_json())


def run_planner_pickups(
    specs: tuple[PlannerSpec, ...],
    out_dir: Path,
    workers: int = 2,
    progress: bool = True,
    locations: int = len(LOCATIONS),
    demo: str = str(DEFAULT_DEMO),
    rotations: int = PlannerConfig.rotations,
) -> list[PlannerPickupRow]:
    """Run (or resume) every planner x location x preset into ``out_dir``; the rows in job
    order. ``locations``: the first that many of ``LOCATIONS`` (fewer for a quick run)."""
    identity, jobs = pickup_jobs(specs, locations, demo, rotations)

    def describe(rows: list[PlannerPickupRow]) -> str:
        return ", ".join(
            f"{row.spec} {row.tomato} location {row.index}: {row.outcome} "
            f"({row.carried_fraction:.2f} carried)"
            for row in rows
        )

    return run_jobs(
        Path(out_dir),
        identity,
        jobs,
        functools.partial(run_jobs_planning_once, tuple(specs), demo, rotations),
        fmt=PICKUPS_FORMAT,
        batch=len(PRESETS),  # a task: one plan, run on every preset
        workers=workers,
        progress="planner pickups" if progress else None,
        describe=describe,
        unit="run",
    ).rows


def _job_of(row: PlannerPickupRow) -> PickupJob:
    return row.job


PICKUPS_FORMAT = RunFormat(
    "planner_pickups", functools.partial(row_from_json, PlannerPickupRow), _job_of
)
"""The rows of the physics part (``runfolder.run_jobs``)."""


def pickup_jobs(
    specs: tuple[PlannerSpec, ...], locations: int, demo: str, rotations: int
) -> tuple[dict, list[PickupJob]]:
    """The identity of the physics part (what its rows belong to) and its jobs."""
    from rotclone_sim.physics.pickup import PHYSICS_MODEL_VERSION
    from rotclone_sim.physics.population import POPULATION

    name, sha = demo_identity(Path(demo))
    identity = {
        "kind": "planner_pickups",
        "specs": [dataclasses.asdict(s) for s in specs],
        "locations": [list(xy) for xy in LOCATIONS[:locations]],
        "presets": list(PRESETS),
        "demo": name,
        "demo_sha256": sha,
        "rotations": rotations,
        "physics_model_version": PHYSICS_MODEL_VERSION,
        "population": POPULATION.identity(),
    }
    jobs = [PickupJob(s.key, i, t) for s in specs for i in range(locations) for t in PRESETS]
    return identity, jobs


@dataclass(frozen=True)
class PlannerRate:
    """Pickup success of one planner on one preset (a line of ``pickups.csv``): held runs
    of the planned ones with the 95 % Wilson interval, the unplanned locations, the
    outcomes by name, and the mean cost of the plans [rad]."""

    spec: str
    tomato: str
    successes: int
    n: int
    low: float
    high: float
    unplanned: int
    outcomes: dict
    mean_cost: float | None


def planner_rates(
    specs: tuple[PlannerSpec, ...], rows: list[PlannerPickupRow]
) -> list[PlannerRate]:
    """The rate of every planner and preset from the runs ``rows``."""
    out = []
    for s in specs:
        for tomato in PRESETS:
            group = [r for r in rows if r.spec == s.key and r.tomato == tomato]
            t = held_tally([r.outcome for r in group])
            costs = [r.cost for r in group if r.outcome != "unplanned" and r.cost is not None]
            out.append(
                PlannerRate(
                    s.key,
                    tomato,
                    t.successes,
                    t.n,
                    round(t.low, 4),
                    round(t.high, 4),
                    len(group) - t.n,
                    t.outcomes,
                    round(statistics.fmean(costs), 4) if costs else None,
                )
            )
    return out
