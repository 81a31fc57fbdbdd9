"""Every feasible rotation's best candidate of one location in physics, and a non-grid
plan's own path (``rotclone compare``): cost against outcome, as a table, JSON and CSV.
With ``--place`` each run is a pick and place (``studies.place``)."""

from __future__ import annotations

import csv
import dataclasses
import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rotclone_sim.physics.pick_place import PlaceTimes
from rotclone_sim.planning import Plan, Planner
from rotclone_sim.studies.outputs import write_json, write_text
from rotclone_sim.studies.pickup import PickupConfig
from rotclone_sim.studies.plan import slice_planner
from rotclone_sim.studies.rotations import RotationOutcome, compare_rotations
from rotclone_sim.studies.texts import COMPARISON_COLUMNS, comparison_doc, format_comparison


@dataclass(frozen=True)
class CompareResult:
    """The outcome of every rotation run, the table (text) and the files written."""

    outcomes: list[RotationOutcome]
    text: str
    written: tuple[Path, ...]


def compare_location(
    config: PickupConfig,
    out: Path | None = None,
    workers: int = 2,
    progress: bool = True,
    planned: tuple[Planner, Plan] | None = None,
) -> CompareResult:
    """Run every feasible rotation of ``config``'s location in physics (``workers``
    processes); with ``out`` write ``compare.json`` (the slice's fields, seed, position
    error, the cost's unit, a row per run) and ``compare.csv`` there. ``planned``: the
    planner and its plan of this location when already made."""
    from rotclone_sim.models.slice_file import resolve_slice
    from rotclone_sim.progress import Progress
    from rotclone_sim.studies.place import parse_place

    plate = parse_place(config.place)
    planner, plan = planned or plan_location(config)
    place = None if plate is None else (PlaceTimes.of(planner.trajectory), plate)
    preset = resolve_slice(config.tomato)
    with Progress("compare", unit="run", enabled=progress) as bar:

        def report(outcome: RotationOutcome, total: int) -> None:
            which = "" if outcome.planner == "grid" else f" ({outcome.planner} plan)"
            angle = np.degrees(outcome.rotation_rad)
            bar.advance(f"rotation {angle:.1f} deg{which}: {outcome.result.outcome}", total=total)

        outcomes = compare_rotations(
            planner,
            plan.target_xy,
            preset,
            seed=config.seed,
            slice_error_m=config.slice_error_m,
            workers=workers,
            on_outcome=report,
            plan=plan,
            place=place,
        )
    written: tuple[Path, ...] = ()
    if out is not None:
        doc = comparison_doc(plan.target_xy, dataclasses.asdict(preset), plan.cost_unit, outcomes)
        doc.update(seed=config.seed, slice_error_m=config.slice_error_m)
        written = write_comparison(Path(out), doc)
    return CompareResult(outcomes, format_comparison(outcomes, plan.cost_unit), written)


def plan_location(config: PickupConfig) -> tuple[Planner, Plan]:
    """The planner and plan of the config's location (a pick and place's with its plate)."""
    from rotclone_sim.studies.place import parse_place, place_planner, plan_place

    plate, xy = parse_place(config.place), (config.x, config.y)
    if plate is not None:
        planner, _, _ = place_planner(config.planner, config.tomato, xy, plate)
        return planner, plan_place(planner, xy, plate)
    planner, _ = slice_planner(config.planner, config.tomato)
    return planner, planner.plan(xy)


def write_comparison(out: Path, doc: dict) -> tuple[Path, Path]:
    """Write ``compare.json`` and ``compare.csv`` (``COMPARISON_COLUMNS``) into ``out``."""
    table = io.StringIO(newline="")
    writer = csv.DictWriter(table, COMPARISON_COLUMNS, extrasaction="ignore")
    writer.writeheader()
    writer.writerows(doc["rotations"])
    return write_json(out / "compare.json", doc), write_text(out / "compare.csv", table.getvalue())
