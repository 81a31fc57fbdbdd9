"""A sweep with its figures and summary (``rotclone sweep``, ``make fig3 fig4``): the
planner over a grid of slice locations (``sweep.run_sweep``: rows, cells, manifest, lock,
resume), then the maps, the comparison with a baseline sweep and the symmetry test.

The folder: what ``run_sweep`` writes; ``cost_map.png``, ``reasons.png`` and, for more than
one rotation or a planner other than the grid, ``rotation_map.png``; with a baseline
``summary.json``, ``summary.txt`` and ``difference_map.png`` (and the baseline's
``cost_map.png`` redrawn on the shared colour scale); with ``symmetry`` ``symmetry.csv``,
``symmetry.png`` and its lines in ``summary.txt``; and ``study.json`` (the config:
``rotclone sweep --config DIR/study.json`` resumes or reruns it).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from rotclone_sim.errors import ConfigError
from rotclone_sim.planning import get_cost
from rotclone_sim.pool import shared_workers
from rotclone_sim.studies.outputs import save_figure, write_json, write_text
from rotclone_sim.studies.record import recorded
from rotclone_sim.studies.texts import sweep_label
from rotclone_sim.sweep import SweepConfig, read_cells_csv, run_sweep
from rotclone_sim.sweep.backends import sweep_planner
from rotclone_sim.sweep.records import Cell
from rotclone_sim.sweep.run import check_workers
from rotclone_sim.sweep.summary import SymmetryRing

STUDY = "sweep"


@dataclass(frozen=True)
class SweepStudyConfig:
    """A sweep and what to draw and compare with it."""

    grid: SweepConfig = field(default_factory=SweepConfig)
    """the grid of slice locations and the planner"""
    baseline: str | None = None
    """an unrotated sweep folder: adds the summary and difference map"""
    symmetry: bool = False
    """measure the best cost around circles about the base"""

    def __post_init__(self) -> None:
        if self.baseline is not None and not (Path(self.baseline) / "cells.csv").is_file():
            raise ConfigError(
                f"--baseline {self.baseline}: no cells.csv in it; give the folder of a "
                "finished sweep"
            )


@dataclass(frozen=True)
class SweepStudyResult:
    """The sweep's cells, what it computed this session (cells, wall time [s]), its text
    (the counts and the summary lines) and the files written."""

    cells: list[Cell]
    computed_cells: int
    wall_s: float
    text: str
    written: tuple[Path, ...]


def run_sweep_study(
    config: SweepStudyConfig,
    out: Path,
    workers: int | None = None,
    backend: str = "process",
    progress: bool = True,
) -> SweepStudyResult:
    """Run (or resume) the sweep into ``out``, then draw and summarise it (module
    docstring); ``workers`` and ``backend`` as ``run_sweep``. Ctrl-C or SIGTERM, during the
    sweep or the figures, raises ``StudyInterrupted`` (``record.recorded``)."""
    out = Path(out)
    sweep_planner(config.grid)  # a bad demo fails here, before the folder is touched
    with recorded(STUDY, out, config) as record, shared_workers():  # the rings reuse them
        result = run_sweep(config.grid, out, workers=workers, backend=backend, progress=progress)
        cells = result.cells
        lines, written = draw_sweep(config, out, cells, workers, backend)
        if lines:
            written.append(write_text(out / "summary.txt", "\n".join(lines) + "\n"))
    n_ok = sum(c.feasible for c in cells)
    if result.computed_cells:
        rate = result.computed_cells / result.wall_s
        head = (
            f"{len(cells)} cells, {n_ok} feasible; computed {result.computed_cells} cells in "
            f"{result.wall_s:.1f} s ({rate:.1f} cells/s)"
        )
    else:
        head = f"{len(cells)} cells, {n_ok} feasible; all were done already (resumed)"
    text = "\n".join([head, *lines])
    written.append(record)
    return SweepStudyResult(cells, result.computed_cells, result.wall_s, text, tuple(written))


def draw_sweep(
    config: SweepStudyConfig,
    out: Path,
    cells: list[Cell],
    workers: int | None = None,
    backend: str = "process",
):
    """The figures of a finished sweep, the baseline comparison and the symmetry test:
    (summary lines, files written). The symmetry test's points are planned on ``workers``
    processes (as ``run_sweep``'s; in this process for the 'inline' backend) while a
    thread draws the maps (``make fig4``: its 2 s of drawing beside the rings' 2 s)."""
    from concurrent.futures import ThreadPoolExecutor

    from rotclone_sim.show import plots

    tips = sweep_planner(config.grid).waypoints.T_slice_tip
    with ThreadPoolExecutor(max_workers=1) as drawing:
        maps = drawing.submit(_draw_maps, config, out, cells, tips)
        if config.symmetry:
            from rotclone_sim.sweep.summary import symmetry_rings

            rings = symmetry_rings(
                config.grid, 1 if backend == "inline" else check_workers(workers)
            )
        lines, written = maps.result()
    if config.symmetry:
        cost = get_cost(config.grid.cost)
        lines += ["rotational symmetry (best cost over the polar angle):"]
        lines += ["  " + ring.line(cost.unit) for ring in rings]
        written.append(write_text(out / "symmetry.csv", symmetry_csv(rings)))
        written.append(save_figure(plots.plot_symmetry(rings, cost), out / "symmetry.png"))
    return lines, written


def _draw_maps(config: SweepStudyConfig, out: Path, cells: list[Cell], tips: np.ndarray):
    """The maps of a finished sweep (``tips``: the demo's tip poses (T, 4, 4) in the slice
    frame, drawn on the cost map) and the baseline comparison: (summary lines, files
    written)."""
    from rotclone_sim.show import plots

    grid = config.grid
    cost = get_cost(grid.cost)

    def cost_map(sweep_cells, identity: dict, limits):
        title = f"min {cost.label}, {sweep_label(identity)}"
        vmin, vmax = limits
        return plots.plot_cost_map(sweep_cells, title, tips, vmin, vmax, cost=cost)

    identity, label = grid.identity(), sweep_label(grid.identity())
    # With a baseline both cost maps share the percentiles of their union (re-drawn there).
    base = read_cells_csv(Path(config.baseline) / "cells.csv") if config.baseline else []
    limits = plots.robust_limits(cells, base)
    figures = [
        (cost_map(cells, identity, limits), out / "cost_map.png"),
        (plots.plot_reason_map(cells, f"why infeasible, {label}"), out / "reasons.png"),
    ]
    if grid.rotations > 1 or grid.planner != "grid":
        title = None if grid.planner == "grid" else f"chosen rotation, {label}"
        figure = plots.plot_rotation_map(cells, grid.rotations, title)
        figures.append((figure, out / "rotation_map.png"))
    lines: list[str] = []
    written: list[Path] = []
    if config.baseline:
        lines, more = _compare_with_baseline(config, out, cells, base, cost_map, limits)
        figures += more
        written.append(out / "summary.json")
    for fig, path in figures:
        written.append(save_figure(fig, path))
    return lines, written


def _compare_with_baseline(config, out, cells, base, cost_map, limits):
    """The summary against the baseline sweep (written as ``summary.json``), its lines,
    and the figures: the difference map here and the baseline's cost map redrawn there."""
    from rotclone_sim.show import plots
    from rotclone_sim.sweep.store import read_sweep_manifest
    from rotclone_sim.sweep.summary import saved_by, summarize, sweep_name

    baseline = Path(config.baseline)
    base_manifest = read_sweep_manifest(baseline / "manifest.json")
    if base_manifest is None:
        raise ConfigError(
            f"--baseline {baseline}: no manifest.json; give a finished sweep's folder"
        )
    base_config = base_manifest["config"]
    summary = summarize(base, cells, config.grid.step)
    before, after = sweep_name(base_config), sweep_name(config.grid.identity())
    by = saved_by(before, after)
    only = "with rotation" if by == "rotating" else f"with {after}"
    write_json(out / "summary.json", summary.__dict__)
    unit = get_cost(config.grid.cost).unit
    figures = [
        (plots.plot_difference_map(base, cells, by, only, unit=unit), out / "difference_map.png"),
        (cost_map(base, base_config, limits), baseline / "cost_map.png"),
    ]
    return summary.lines(before, after, unit), figures


def symmetry_csv(rings: list[SymmetryRing]) -> str:
    """``symmetry.csv``: radius [m], polar angle [rad] and best cost (empty: infeasible)."""
    rows = ["radius_m,angle_rad,best_cost"]
    for ring in rings:
        for a, c in zip(ring.angles, ring.cost, strict=True):
            rows.append(f"{ring.radius},{a:.12g},{'' if np.isnan(c) else f'{c:.12g}'}")
    return "\n".join(rows) + "\n"
