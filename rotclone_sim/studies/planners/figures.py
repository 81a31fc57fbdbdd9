"""Figures of the planners benchmark (``studies.planners``): cost and difference maps per
planner, area and cost against the tube's eps, cost against rotation at a few cells, the
grid's gap to ``refined``, and pickup success against cost.

Functions take the study's rows and tables and write PNGs (``plots.save``); each returns
the paths it wrote.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from rotclone_sim.show.plots import (
    plot_cost_map,
    plot_difference_map,
    plt,
    robust_limits,
    save,
)
from rotclone_sim.studies.planners.plans import PlanRow, StudyConfig, StudyLine
from rotclone_sim.sweep.records import Cell


def as_cells(rows: list[PlanRow]) -> list[Cell]:
    """The rows of one planner's map as sweep cells (for the sweep's map plots)."""
    return [
        Cell(
            x=r.x,
            y=r.y,
            feasible=int(r.feasible),
            best_cost=r.cost,
            best_rotation_rad=None if r.rotation_deg is None else math.radians(r.rotation_deg),
            best_rotation_index=None,
            best_start=None,
            reason=r.reason,
        )
        for r in rows
    ]


def plot_maps(out_dir: Path, config: StudyConfig, rows: list[PlanRow]) -> list[Path]:
    """``map_<key>.png`` (cost, colour limits shared by all planners) and, for every
    planner but the grid, ``diff_<key>.png`` (cost saved against the grid, one colour
    limit for all)."""
    maps = {
        s.key: as_cells([r for r in rows if r.part == "map" and r.spec == s.key])
        for s in config.map_specs
    }
    maps = {k: v for k, v in maps.items() if v}
    vmin, vmax = robust_limits(*maps.values())
    grid = maps.get("grid")
    saved = []
    if grid is not None:
        g = {(c.x, c.y): c.best_cost for c in grid if c.best_cost is not None}
        saved = [
            g[c.x, c.y] - c.best_cost
            for cells in maps.values()
            for c in cells
            if c.best_cost is not None and (c.x, c.y) in g
        ]
    dmax = float(np.percentile(saved, 98)) if saved else None
    written = []
    for spec in config.map_specs:
        cells = maps.get(spec.key)
        if not cells:
            continue
        n = sum(c.feasible for c in cells)
        title = f"{spec.label}: {n} of {len(cells)} cells feasible ({config.map_step * 100:g} cm)"
        written.append(
            save(
                plot_cost_map(cells, title, None, vmin, vmax), Path(out_dir) / f"map_{spec.key}.png"
            )
        )
        if grid is not None and spec.key != "grid":
            fig = plot_difference_map(grid, cells, by=spec.label, only="with it", vmax=dmax)
            written.append(save(fig, Path(out_dir) / f"diff_{spec.key}.png"))
    return written


def plot_eps_series(out_dir: Path, table: list[StudyLine]) -> list[Path]:
    """``eps_series.png``: feasible cells and median cost on the cells feasible for all,
    against the tube's eps, a line per tilt cap, the rival planners as horizontal lines."""
    series = [line for line in table if line.part == "series"]
    if not series:
        return []
    fig, (ax_n, ax_c) = plt.subplots(1, 2, figsize=(10, 3.8))
    tubes = [line for line in series if line.spec.startswith("tube")]
    for delta in sorted({_delta(line) for line in tubes}):
        group = sorted((line for line in tubes if _delta(line) == delta), key=_eps)
        eps = [1000 * _eps(line) for line in group]
        ax_n.plot(eps, [line.feasible for line in group], "o-", label=f"tube, delta {delta:g} deg")
        ax_c.plot(
            eps, [line.median_cost for line in group], "o-", label=f"tube, delta {delta:g} deg"
        )
    for line, style in zip(
        (x for x in series if not x.spec.startswith("tube")), ("--", ":", "-."), strict=False
    ):
        ax_n.axhline(line.feasible, ls=style, color="0.4", label=line.label)
        if line.median_cost is not None:
            ax_c.axhline(line.median_cost, ls=style, color="0.4", label=line.label)
    cells = series[0].cells
    ax_n.set(xlabel="eps [mm]", ylabel=f"feasible cells (of {cells})")
    ax_c.set(xlabel="eps [mm]", ylabel=f"median cost on the {series[0].common} common cells [rad]")
    for ax in (ax_n, ax_c):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"the tube against eps: {cells} cells drawn in the reach annulus", fontsize=10)
    return [save(fig, Path(out_dir) / "eps_series.png")]


def _eps(line: StudyLine) -> float:
    return float(line.spec.split("-e")[1].split("-d")[0]) / 1000


def _delta(line: StudyLine) -> float:
    return float(line.spec.split("-d")[1])


def plot_cost_curves(out_dir: Path, curves: list[dict], rotations: int) -> list[Path]:
    """``cost_curves.png``: the rigid clone's cost against its rotation at a few cells
    (``plans.cost_curve``), the grid's rotations marked, refined's choice starred; one
    legend below the panels, off the curves."""
    if not curves:
        return []
    fig, axes = plt.subplots(1, len(curves), figsize=(4.2 * len(curves), 3.4), squeeze=False)
    for ax, curve in zip(axes[0], curves, strict=True):
        theta = np.array(curve["theta_deg"])
        cost = np.array([np.nan if c is None else c for c in curve["cost"]], float)
        ax.plot(theta, cost, "-", lw=1, label="continuous rotation")
        on_grid = np.isin(np.round(theta, 6), np.round(360 * np.arange(rotations) / rotations, 6))
        ax.plot(theta[on_grid], cost[on_grid], "o", ms=5, label=f"grid ({rotations})")
        if curve.get("refined"):
            r = curve["refined"]
            ax.plot([r["rotation_deg"]], [r["cost"]], "*", ms=12, color="C3", label="refined")
        ax.set(
            xlabel="rotation [deg]",
            ylabel="best joint path length [rad]",
            title=f"slice at ({curve['x']:+.2f}, {curve['y']:+.2f}) m",
            xlim=(0, 360),
        )
        ax.grid(alpha=0.3)
    legend: dict[str, Any] = {}  # label -> handle, over every panel
    for ax in axes[0]:
        handles, labels = ax.get_legend_handles_labels()
        legend.update(zip(labels, handles, strict=True))
    fig.legend(
        handles=list(legend.values()), labels=list(legend), loc="lower center", ncol=3,
        fontsize=8, bbox_to_anchor=(0.5, -0.14),
    )  # fmt: skip
    return [save(fig, Path(out_dir) / "cost_curves.png")]


def plot_grid_gap(out_dir: Path, rows: list[PlanRow]) -> list[Path]:
    """``grid_gap.png``: histogram of the grid's cost minus refined's over the map cells
    feasible for both [rad]."""
    grid = {
        (r.x, r.y): r.cost
        for r in rows
        if r.part == "map" and r.spec == "grid" and r.cost is not None
    }
    gaps = [
        grid[r.x, r.y] - r.cost
        for r in rows
        if r.part == "map" and r.spec == "refined" and r.cost is not None and (r.x, r.y) in grid
    ]
    if not gaps:
        return []
    fig, ax = plt.subplots(figsize=(5.2, 3.4))
    ax.hist(gaps, bins=30, color="C0")
    ax.set(
        xlabel="grid cost - refined cost [rad]",
        ylabel="map cells",
        title=f"the grid's gap to refined: {len(gaps)} cells, median {np.median(gaps):.3f} rad",
    )
    ax.grid(alpha=0.3)
    return [save(fig, Path(out_dir) / "grid_gap.png")]


def plot_cost_success(out_dir: Path, rates) -> list[Path]:
    """``cost_success.png``: pickup success (95 % Wilson intervals) against the mean cost
    of the plans, a point per planner and preset (``PlannerRate``); the legend beside the
    axes. None without a planned run."""
    if not any(r.n for r in rates):
        return []
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for marker, tomato in zip("os", sorted({r.tomato for r in rates}), strict=False):
        for j, r in enumerate(x for x in rates if x.tomato == tomato):
            if r.n == 0 or r.mean_cost is None:
                continue
            rate = r.successes / r.n
            ax.errorbar(
                [r.mean_cost],
                [rate],
                yerr=[[rate - r.low], [r.high - rate]],
                fmt=marker,
                color=f"C{j}",
                capsize=3,
                label=f"{r.spec} ({tomato})",
            )
    ax.set(
        xlabel="mean cost of the plans [rad]",
        ylabel="pickup success (held)",
        ylim=(-0.05, 1.05),
        title="leaving the demonstration: cost against success",
    )
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    return [save(fig, Path(out_dir) / "cost_success.png")]
