"""The main job (``rotclone demo``, ``make demo``): plan one location, run every feasible
rotation's plan in physics, film the best, and keep it all in one folder.

The folder: ``plan.json``, ``plan.png``, ``compare.json`` and ``compare.csv`` (cost against
outcome per rotation), ``pickup.mp4`` (two views with a caption) and ``study.json`` (the
config: ``rotclone demo --config DIR/study.json`` runs it again). With ``--place`` every
run is a pick and place and the folder also holds ``place.json``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

from rotclone_sim.physics.pickup import PickupResult
from rotclone_sim.planning import Plan
from rotclone_sim.studies.compare import compare_location, plan_location
from rotclone_sim.studies.outputs import save_figure, write_json
from rotclone_sim.studies.pickup import (
    FilmConfig,
    PickupConfig,
    filmed_pickup,
    run_place_study,
    write_film,
)
from rotclone_sim.studies.place import parse_place
from rotclone_sim.studies.plan import plan_figure, slice_planner
from rotclone_sim.studies.record import write_study
from rotclone_sim.studies.rotations import RotationOutcome
from rotclone_sim.studies.texts import format_plan_table

STUDY = "demo"


@dataclass(frozen=True)
class DemoConfig:
    """The demo: a location and slice with its planner, and the video's size."""

    pickup: PickupConfig = field(default_factory=PickupConfig)
    """the location, slice and planner"""
    film: FilmConfig = field(default_factory=FilmConfig)
    """the video's size"""


@dataclass(frozen=True)
class DemoResult:
    """What the demo found (``best``: the filmed pickup, None without a feasible plan),
    its tables (text), the files written and the wall time [s]."""

    plan: Plan
    outcomes: list[RotationOutcome]
    best: PickupResult | None
    text: str
    written: tuple[Path, ...]
    wall_s: float


def run_demo(config: DemoConfig, out: Path, workers: int = 2, progress: bool = True) -> DemoResult:
    """Run the demo into ``out`` (module docstring); ``workers`` processes for physics."""
    t0 = time.perf_counter()
    out = Path(out)
    placing = parse_place(config.pickup.place) is not None
    if placing:
        planner, plan = plan_location(config.pickup)
    else:
        planner, _ = slice_planner(config.pickup.planner, config.pickup.tomato)
        plan = planner.plan((config.pickup.x, config.pickup.y))
    text = [format_plan_table(plan)]
    written = [
        write_json(out / "plan.json", plan.to_json()),
        save_figure(plan_figure(planner, plan), out / "plan.png"),
    ]
    outcomes: list[RotationOutcome] = []
    best = None
    if plan.best is not None:
        compared = compare_location(config.pickup, out, workers, progress, (planner, plan))
        outcomes = compared.outcomes
        text.append(compared.text)
        written += compared.written
        if placing:  # the filmed pick and place, and its JSON
            placed = run_place_study(config.pickup, out / "place.json", out / "pickup.mp4",
                                     config.film)  # fmt: skip
            best = placed.result
            text.append(placed.text)
            written += placed.written
        else:
            best, film, caption = filmed_pickup(config.pickup, plan, config.film)
            written.append(write_film(film, out / "pickup.mp4", caption))
    written.append(write_study(out, STUDY, config))
    wall = time.perf_counter() - t0
    return DemoResult(plan, outcomes, best, "\n".join(text), tuple(written), wall)
