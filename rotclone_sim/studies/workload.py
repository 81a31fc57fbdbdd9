"""What a long study would do, before anything runs (``rotclone STUDY --dry-run``): its
jobs, those its folder already stores (read only, checked as a run would check them), and
an estimate of the CPU time the rest takes.

The estimates multiply the jobs left by ``CPU_S``, one job's CPU time measured on the
development machine (an Intel Xeon, one process, the machine shared): a guide to the order
of magnitude, not a promise; divide by the workers for the wall time.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rotclone_sim.rowfile import RunFormat
from rotclone_sim.runfolder import row_from_json, stored_jobs

CPU_S = {
    "grid_rotation": 0.005,
    "refined": 1.0,
    "tube": 2.0,
    "freeyaw": 6.3,
    "pickup": 7.4,
    "pickup_hold_5s": 6.6,
    "rig": 6.2,
    "numeric_rotation": 0.024,
    "numeric_rotation_7dof": 0.46,
}
"""CPU time of one job [s], measured in one process on the development machine (Intel
Xeon, 2 cores, shared: load about 3.5): a grid plan of one cell per rotation (81 cells at 1
and 16 rotations: 6.2 and 80 ms a cell), a plan of one cell by each other planner (at
(0.5, 0) m), a pickup in physics (a regression run, 1 s hold), a strategies trial (5 s
hold) and a fork-rig run of the predictions. ``numeric_rotation``: a grid plan of one cell
per rotation of an arm without a closed form (numeric starts by the compiled solve, mink
tracking), measured otherwise: the Niryo One's ``rotclone arms`` sweep at 10 cm and 16
rotations, 441 cells in 165 s, one process on a 2-core AMD EPYC shared with one other job;
``numeric_rotation_7dof``: the same for the Panda (q7 sampled at 8 angles), 441 cells in
1610 s on 2 workers."""


@dataclass(frozen=True)
class Part:
    """A part of a study's work: ``jobs`` of which ``stored`` are done, each ``cpu_s``
    of CPU [s] (an estimate, ``CPU_S``)."""

    name: str
    jobs: int
    stored: int
    unit: str
    cpu_s: float

    def line(self) -> str:
        left = self.jobs - self.stored
        return (
            f"{self.name}: {self.jobs} {self.unit}s, {self.stored} stored, {left} to run "
            f"(about {_duration(left * self.cpu_s)} of CPU at {self.cpu_s:g} s a {self.unit})"
        )


def _duration(seconds: float) -> str:
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


def _stored(out: Path | None, identity: dict, fmt: RunFormat) -> int:
    return 0 if out is None else stored_jobs(out, identity, fmt)


def _sweep(config: Any, out: Path | None) -> list[Part]:
    from rotclone_sim.sweep.store import SWEEP_FORMAT

    grid = config.grid
    each = (
        CPU_S["grid_rotation"] * grid.rotations if grid.planner == "grid" else CPU_S[grid.planner]
    )
    rotations = f" x {grid.rotations} rotations" if grid.planner == "grid" else ""
    parts = [
        Part(
            f"sweep ({grid.planner}{rotations})",
            grid.cell_count(),
            _stored(out, grid.identity(), SWEEP_FORMAT),
            "cell",
            each,
        )
    ]
    if config.symmetry:
        parts.append(Part("symmetry rings", 4 * 72, 0, "cell", each))
    return parts


def _figure2(config: Any, out: Path | None) -> list[Part]:
    from rotclone_sim.studies.figure2 import ARMS
    from rotclone_sim.sweep.store import SWEEP_FORMAT

    each = {"niryo_one": CPU_S["numeric_rotation"], "ur5": CPU_S["grid_rotation"]}
    return [
        Part(
            f"sweep {arm} (grid x 1 rotation)",
            config.sweep(arm).cell_count(),
            _stored(None if out is None else out / arm, config.sweep(arm).identity(), SWEEP_FORMAT),
            "cell",
            each[arm],
        )
        for arm in ARMS
    ]


def _arms(config: Any, out: Path | None) -> list[Part]:
    from rotclone_sim.models.robots import CLOSED_FORM_ROBOTS, get_robot
    from rotclone_sim.sweep.store import SWEEP_FORMAT

    parts = []
    for arm in config.arms:
        numeric = (
            "numeric_rotation_7dof" if len(get_robot(arm).joint_names) == 7 else "numeric_rotation"
        )
        per_rotation = CPU_S["grid_rotation" if arm in CLOSED_FORM_ROBOTS else numeric]
        for name, rotations in (("fig3", 1), ("fig4", config.rotations)):
            grid = config.sweep(arm, rotations)
            folder = None if out is None else out / arm / name
            parts.append(
                Part(
                    f"{arm} {name} (grid x {rotations} rotations)",
                    grid.cell_count(),
                    _stored(folder, grid.identity(), SWEEP_FORMAT),
                    "cell",
                    per_rotation * rotations,
                )
            )
    return parts


def _regress(config: Any, out: Path | None) -> list[Part]:
    from rotclone_sim.models.slice_file import resolve_slice
    from rotclone_sim.studies.regress import REGRESS_FORMAT, set_identity

    slices = tuple(resolve_slice(p) for p in config.presets)
    n = len(config.indices()) * len(slices)
    stored = _stored(out, set_identity(slices), REGRESS_FORMAT)
    return [Part("regression set", n, stored, "run", CPU_S["pickup"])]


def _robustness(config: Any, out: Path | None) -> list[Part]:
    from rotclone_sim.studies.robustness import ROBUST_FORMAT

    stored = _stored(out, config.identity(), ROBUST_FORMAT)
    return [Part("robustness", len(config.runs()), stored, "run", CPU_S["pickup"])]


def _strategies(config: Any, out: Path | None) -> list[Part]:
    from rotclone_sim.studies.strategies import TRIALS_FORMAT, trials_identity

    n = config.trials * len(config.strategies) * len(config.presets)
    stored = _stored(out, trials_identity(config.hold_s), TRIALS_FORMAT)
    return [Part("strategies", n, stored, "trial", CPU_S["pickup_hold_5s"])]


def _planners(config: Any, out: Path | None) -> list[Part]:
    from rotclone_sim.studies.planners.pickups import PICKUPS_FORMAT, pickup_jobs
    from rotclone_sim.studies.planners.plans import PLANS_FORMAT

    plans = config.plans
    jobs = plans.jobs()
    each = sum(_plan_cpu(plans.spec(j.spec).name, plans.rotations) for j in jobs) / len(jobs)
    parts = [
        Part(
            "plans (maps and series)",
            len(jobs),
            _stored(None if out is None else out / "plans", plans.identity(), PLANS_FORMAT),
            "plan",
            each,
        )
    ]
    if config.physics:
        identity, pickups = pickup_jobs(
            plans.map_specs, config.locations, plans.demo, plans.rotations
        )
        stored = _stored(None if out is None else out / "pickups", identity, PICKUPS_FORMAT)
        parts.append(Part("planner pickups", len(pickups), stored, "run", CPU_S["pickup"]))
    curve = CPU_S["grid_rotation"] * 360 / config.curve_step_deg + CPU_S["refined"]
    parts.append(Part("cost curves", 3, 0, "cell", curve))
    return parts


def _plan_cpu(planner: str, rotations: int) -> float:
    return CPU_S["grid_rotation"] * rotations if planner == "grid" else CPU_S[planner]


def _predictions(config: Any, out: Path | None) -> list[Part]:
    from rotclone_sim.studies.predictions import STUDY, Row, cases

    fmt = RunFormat(STUDY, functools.partial(row_from_json, Row), _case_of)
    runs = cases(config.quick)
    stored = _stored(out, config.identity(), fmt)
    return [Part("predictions", len(runs), stored, "run", CPU_S["rig"])]


def _case_of(row: Any) -> Any:
    return row.case


PARTS: dict[str, Callable[[Any, Path | None], list[Part]]] = {
    "sweep": _sweep,
    "figure2": _figure2,
    "arms": _arms,
    "regress": _regress,
    "robustness": _robustness,
    "strategies": _strategies,
    "planners": _planners,
    "predictions": _predictions,
}
"""The parts of each long study, by its command."""


def workload(command: str, config: Any, out: Path | None) -> str:
    """The text of ``--dry-run``: a line per part of the study ``command`` with config
    ``config`` into folder ``out``, and the total CPU time left."""
    parts = PARTS[command](config, None if out is None else Path(out))
    left = sum((p.jobs - p.stored) * p.cpu_s for p in parts)
    lines = [p.line() for p in parts]
    where = f" in {out}" if out is not None else ""
    lines.append(
        f"dry run{where}: nothing was run; the rest takes about {_duration(left)} of CPU "
        "(divide by --workers for the wall time)"
    )
    return "\n".join(lines)
