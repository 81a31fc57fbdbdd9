"""Maps per arm (``rotclone arms``, ``make arms``): Figure 3 (unrotated) and Figure 4 (best
of N rotations) of each target arm, and one table comparing them.

Per arm two sweeps (``studies.sweep.run_sweep_study``, each resumable in its own folder
``<arm>/fig3`` and ``<arm>/fig4``, the second with the first as its baseline), on a grid of
``closed_form_step`` for the arms with a closed-form IK and ``numeric_step`` for the others
(their cells cost seconds: ``studies.workload``). Then ``arms.md`` and ``table.csv``: per
arm the feasible area unrotated and rotated, the cells rotating gains, the mean cost it saves
on the cells feasible both ways, and the time a cell took one worker (the rotated sweep's
wall time times its workers over its cells, from its manifest); ``maps.png`` puts every
arm's Figure 3 beside its Figure 4.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from pathlib import Path

from rotclone_sim.constants import DEFAULT_DEMO
from rotclone_sim.errors import ConfigError
from rotclone_sim.models.robots import CLOSED_FORM_ROBOTS, TARGET_ROBOTS
from rotclone_sim.studies.outputs import write_text
from rotclone_sim.studies.record import recorded
from rotclone_sim.studies.sweep import SweepStudyConfig, run_sweep_study
from rotclone_sim.sweep import SweepConfig
from rotclone_sim.sweep.store import read_sweep_manifest
from rotclone_sim.sweep.summary import SweepSummary, summarize

STUDY = "arms"
COLUMNS = (
    "arm",
    "step_m",
    "cells",
    "area_unrotated_m2",
    "area_rotated_m2",
    "cells_gained",
    "mean_cost_saved_rad",
    "s_per_cell",
)


@dataclass(frozen=True)
class ArmsConfig:
    """Which arms, on which grids, with how many rotations."""

    arms: tuple[str, ...] = TARGET_ROBOTS
    """target arms (registered names)"""
    closed_form_step: float = 0.05
    """grid spacing for arms with a closed-form IK [m]"""
    numeric_step: float = 0.1
    """grid spacing for the others [m]"""
    rotations: int = 16
    """rotations of the Figure 4 sweeps"""
    demo: str = str(DEFAULT_DEMO)
    """recording CSV (+ JSON sidecar) or pose CSV"""

    def __post_init__(self) -> None:
        unknown = [a for a in self.arms if a not in TARGET_ROBOTS]
        if unknown or not self.arms or len(set(self.arms)) < len(self.arms):
            raise ConfigError(
                f"arms: {list(self.arms)}; give distinct names of {list(TARGET_ROBOTS)}"
            )
        for arm in self.arms:
            self.sweep(arm, self.rotations)  # a bad grid or rotation count fails here

    def step(self, arm: str) -> float:
        """The grid spacing of ``arm`` [m]."""
        return self.closed_form_step if arm in CLOSED_FORM_ROBOTS else self.numeric_step

    def sweep(self, arm: str, rotations: int) -> SweepConfig:
        """The sweep of ``arm`` with ``rotations`` over [-1, 1]^2 m at its step."""
        return SweepConfig(robot=arm, rotations=rotations, demo=self.demo, step=self.step(arm))


@dataclass(frozen=True)
class ArmRow:
    """One arm's line of the table (``COLUMNS``)."""

    arm: str
    step_m: float
    cells: int
    summary: SweepSummary
    s_per_cell: float

    def values(self) -> list:
        s = self.summary
        return [
            self.arm, self.step_m, self.cells, s.area_unrotated, s.area_rotated,
            s.rotated_only_cells, s.mean_saved, self.s_per_cell,
        ]  # fmt: skip


@dataclass(frozen=True)
class ArmsResult:
    """The table's rows, its text and the files written."""

    rows: list[ArmRow]
    text: str
    written: tuple[Path, ...]


def seconds_per_cell(folder: Path) -> float:
    """Wall time times workers over cells of a finished sweep folder, summed over the
    sessions that computed cells (seconds a cell took one worker)."""
    manifest = read_sweep_manifest(folder / "manifest.json")
    if manifest is None:
        raise ConfigError(f"{folder}: no manifest.json; run the sweep first")
    sessions = [s for s in manifest.get("sessions", []) if s["computed"]]  # not resumes
    work = sum(s["wall_s"] * s["workers"] for s in sessions)
    cells = sum(s["computed"] for s in sessions)
    return work / cells if cells else float("nan")


def table_markdown(rows: list[ArmRow], rotations: int) -> str:
    """``arms.md``: the table and the maps of each arm."""
    head = (
        f"# Maps per arm\n\nFigure 3 (unrotated) and Figure 4 (best of {rotations} rotations) "
        "of each arm over [-1, 1]² m.\n\n| arm | grid [m] | cells | feasible unrotated [m²] | "
        "rotated [m²] | cells gained | mean cost saved [rad] | s a cell, one worker |\n"
        "|---|---|---|---|---|---|---|---|\n"
    )
    lines = [
        f"| {r.arm} | {r.step_m:g} | {r.cells} | {r.summary.area_unrotated:.3f} | "
        f"{r.summary.area_rotated:.3f} | {r.summary.rotated_only_cells} | "
        f"{r.summary.mean_saved:.3f} | {r.s_per_cell:.3f} |"
        for r in rows
    ]
    maps = [
        f"\n## {r.arm}\n\n![fig3]({r.arm}/fig3/cost_map.png) ![fig4]({r.arm}/fig4/cost_map.png)"
        for r in rows
    ]
    both = "\n![Figure 3 beside Figure 4, each arm](maps.png)\n"
    return head + "\n".join(lines) + "\n" + both + "\n".join(maps) + "\n"


def run_arms(
    config: ArmsConfig,
    out: Path,
    workers: int | None = None,
    progress: bool = True,
    backend: str = "process",
) -> ArmsResult:
    """Sweep every arm into ``out/<arm>/fig3`` and ``fig4`` (resumed where stored;
    ``workers``, ``backend`` and ``progress`` as ``sweep.run_sweep``), then the table
    (module docstring) and ``maps.png``, every arm's two maps side by side. Ctrl-C or
    SIGTERM raises ``StudyInterrupted``; a rerun resumes."""
    out = Path(out)
    rows, maps = [], []
    with recorded(STUDY, out, config) as record:
        for arm in config.arms:
            fig3, fig4 = out / arm / "fig3", out / arm / "fig4"
            flat = run_sweep_study(
                SweepStudyConfig(grid=config.sweep(arm, 1)), fig3, workers, backend, progress
            )
            turned = run_sweep_study(
                SweepStudyConfig(grid=config.sweep(arm, config.rotations), baseline=str(fig3)),
                fig4, workers, backend, progress,
            )  # fmt: skip
            summary = summarize(flat.cells, turned.cells, config.step(arm))
            maps.append((arm, flat.cells, turned.cells))
            rows.append(
                ArmRow(arm, config.step(arm), len(turned.cells), summary, seconds_per_cell(fig4))
            )
        table = io.StringIO()
        writer = csv.writer(table, lineterminator="\n")
        writer.writerow(COLUMNS)
        writer.writerows(r.values() for r in rows)
        from rotclone_sim.show.plots import plot_arm_maps, save

        written = [
            save(plot_arm_maps(maps), out / "maps.png"),
            write_text(out / "table.csv", table.getvalue()),
            write_text(out / "arms.md", table_markdown(rows, config.rotations)),
            record,
        ]
    text = "\n".join(
        f"{r.arm}: {r.summary.area_unrotated:.3f} -> {r.summary.area_rotated:.3f} m² feasible, "
        f"{r.summary.rotated_only_cells} cells gained, {r.summary.mean_saved:.3f} rad saved, "
        f"{r.s_per_cell:.3f} s a cell"
        for r in rows
    )
    return ArmsResult(rows, text, tuple(written))
