"""Numbers from sweeps: the summary table (with vs without rotation) and the symmetry test."""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, replace

import numpy as np

from rotclone_sim.pool import map_tasks
from rotclone_sim.sweep.backends import plan_cells
from rotclone_sim.sweep.config import SweepConfig, identity_value
from rotclone_sim.sweep.records import Cell

RING_TASK = 8
"""Ring points planned per task of ``symmetry_rings`` (36 tasks for the 288 points)."""


@dataclass(frozen=True)
class SweepSummary:
    """Rotated sweep against the unrotated one on the same grid.

    Attributes:
        step: grid spacing [m].
        area_unrotated, area_rotated: feasible area [m^2].
        both: cells feasible in both.
        mean_unrotated, mean_rotated, median_unrotated, median_rotated: cost on them (in the
            sweep cost's unit).
        mean_saved: mean cost saved by rotating on them; mean_saved_rel: / mean unrotated.
        rotated_only_cells, unrotated_only_cells: cells feasible in one sweep only.
    """

    step: float
    area_unrotated: float
    area_rotated: float
    both: int
    mean_unrotated: float
    mean_rotated: float
    median_unrotated: float
    median_rotated: float
    mean_saved: float
    mean_saved_rel: float
    rotated_only_cells: int
    unrotated_only_cells: int

    def lines(
        self, before: str = "unrotated", after: str = "rotated", unit: str = "rad"
    ) -> list[str]:
        """The summary as text; ``before`` and ``after`` name the baseline and the sweep
        (``sweep_name``), ``unit`` is the cost's."""
        saved = saved_by(before, after)
        return [
            f"feasible area: {before} {self.area_unrotated:.4f} m^2, {after} "
            f"{self.area_rotated:.4f} m^2 ({self.rotated_only_cells} cells gained, "
            f"{self.unrotated_only_cells} lost)",
            f"cells feasible in both: {self.both}",
            f"cost on them [{unit}]: mean {self.mean_unrotated:.4f} -> {self.mean_rotated:.4f}, "
            f"median {self.median_unrotated:.4f} -> {self.median_rotated:.4f}",
            f"cost saved by {saved}: {_amount(self.mean_saved, unit)} on average "
            f"({100 * self.mean_saved_rel:.1f} %)",
        ]


def _amount(value: float, unit: str) -> str:
    """A cost to 4 decimals with its unit (a ratio, '-', bare)."""
    return f"{value:.4f}" + ("" if unit == "-" else f" {unit}")


GRID_NAMES = ("unrotated", "rotated")
"""``sweep_name`` of grid sweeps."""


def saved_by(before: str, after: str) -> str:
    """What saves the cost from sweep ``before`` to ``after`` (``sweep_name``): 'rotating'
    between grid sweeps, else e.g. 'refined over rotated'."""
    return "rotating" if {before, after} <= set(GRID_NAMES) else f"{after} over {before}"


def sweep_name(identity: dict) -> str:
    """A short name of a sweep by its config identity: 'unrotated' or 'rotated' for the
    grid planner at 1 or more rotations, else the planner's name."""
    planner = identity_value(identity, "planner")
    if planner != "grid":
        return str(planner)
    return GRID_NAMES[0] if identity["rotations"] == 1 else GRID_NAMES[1]


def _by_xy(cells: list[Cell]) -> dict[tuple[float, float], Cell]:
    return {(round(c.x, 9), round(c.y, 9)): c for c in cells}


def summarize(unrotated: list[Cell], rotated: list[Cell], step: float) -> SweepSummary:
    """Compare two sweeps' cells (``rotclone_sim.sweep.run.cell_table`` rows) on one grid."""
    a, b = _by_xy(unrotated), _by_xy(rotated)
    common = sorted(set(a) & set(b))
    both = [k for k in common if a[k].feasible and b[k].feasible]
    ca = np.array([a[k].best_cost for k in both], dtype=float)
    cb = np.array([b[k].best_cost for k in both], dtype=float)
    nan = math.nan
    mean_a = float(ca.mean()) if both else nan
    return SweepSummary(
        step=step,
        area_unrotated=sum(a[k].feasible for k in common) * step**2,
        area_rotated=sum(b[k].feasible for k in common) * step**2,
        both=len(both),
        mean_unrotated=mean_a,
        mean_rotated=float(cb.mean()) if both else nan,
        median_unrotated=float(np.median(ca)) if both else nan,
        median_rotated=float(np.median(cb)) if both else nan,
        mean_saved=float((ca - cb).mean()) if both else nan,
        mean_saved_rel=float((ca - cb).mean() / mean_a) if both else nan,
        rotated_only_cells=sum(b[k].feasible and not a[k].feasible for k in common),
        unrotated_only_cells=sum(a[k].feasible and not b[k].feasible for k in common),
    )


@dataclass(frozen=True)
class SymmetryRing:
    """Best cost around one circle about the robot base.

    Attributes:
        radius: [m].
        angles: (A,) polar angles [rad].
        cost: (A,) best cost over rotations, NaN where infeasible.
    """

    radius: float
    angles: np.ndarray
    cost: np.ndarray

    @property
    def feasible_fraction(self) -> float:
        return float(np.isfinite(self.cost).mean())

    @property
    def spread(self) -> float:
        """max - min of the best cost over the feasible angles."""
        c = self.cost[np.isfinite(self.cost)]
        return float(c.max() - c.min()) if c.size else math.nan

    @property
    def relative_spread(self) -> float:
        c = self.cost[np.isfinite(self.cost)]
        return float((c.max() - c.min()) / c.mean()) if c.size else math.nan

    def line(self, unit: str = "rad") -> str:
        """The ring as text; ``unit``: the cost's."""
        return (
            f"r = {self.radius:.3f} m: feasible at {100 * self.feasible_fraction:.0f} % "
            f"of {len(self.angles)} angles, best cost spread {_amount(self.spread, unit)} "
            f"({100 * self.relative_spread:.2f} % of the mean)"
        )


def symmetry_rings(
    config: SweepConfig,
    workers: int = 1,
    radii: tuple[float, ...] = (0.3, 0.45, 0.6, 0.75),
    n_angles: int = 72,
) -> list[SymmetryRing]:
    """Best cost at points on circles about the base, as a sweep of ``config`` finds it
    (``backends.plan_cells``, a cell's best: the grid planner's best rotation, or another
    planner's plan), the points planned on ``workers`` processes (``pool.map_tasks``; one:
    in this process). The sweep's own process then never plans, so it holds no planner's
    compiled kernels beside its figures."""
    angles = 2 * np.pi * np.arange(n_angles) / n_angles
    points = [
        (i, k, r * math.cos(a), r * math.sin(a))
        for i, r in enumerate(radii)
        for k, a in enumerate(angles)
    ]
    tasks = [points[first : first + RING_TASK] for first in range(0, len(points), RING_TASK)]
    work = functools.partial(plan_cells, replace(config, every_rotation=False))
    cost = np.full((len(radii), n_angles), np.nan)
    for rows in map_tasks(work, tasks, workers):
        for row in rows:  # one a point; ix, iy: its ring and angle
            if row.feasible and row.cost is not None:
                cost[row.ix, row.iy] = row.cost
    return [SymmetryRing(r, angles, cost[i]) for i, r in enumerate(radii)]
