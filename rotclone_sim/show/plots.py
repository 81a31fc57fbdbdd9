"""Figures: the tip paths of one plan, the sweep heatmaps and the symmetry plot.

Functions take results and return matplotlib figures (Agg backend); ``save`` writes PNGs.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from rotclone_sim.constants import (  # noqa: E402
    BOARD_SIZE,
    SLICE_DIAMETER,
    SLICE_THICKNESS,
    TINE_LENGTH,
)
from rotclone_sim.planning.costs import COSTS, Cost  # noqa: E402
from rotclone_sim.sweep.records import Cell  # noqa: E402


def save(fig, path: Path, dpi: int = 130) -> Path:
    """Write a figure atomically (``writer.atomic_path``; PNG by the suffix) and close it."""
    from rotclone_sim.writer import atomic_path

    path = Path(path)
    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=dpi, bbox_inches="tight")
    finally:
        plt.close(fig)
    return path


def plot_plan(plan, world_tip_poses: np.ndarray, T_tip_flange: np.ndarray):
    """Top view of every rotation's path around the slice, and the cost per rotation.

    The tip barely moves sideways in the pickup, so each rotation is drawn by the path of
    the flange (where the arm holds the fork, thin) and of the tip (thick).

    Args:
        plan: a ``rotclone_sim.planning.planner.Plan``.
        world_tip_poses: (N, T, 4, 4) tip poses of the N rotations.
        T_tip_flange: (4, 4) flange pose in the tip frame.
    """
    fig, (ax, ax_cost) = plt.subplots(1, 2, figsize=(11, 5), width_ratios=(1.2, 1))
    x, y = plan.target_xy
    ax.add_patch(
        plt.Rectangle(
            (x - BOARD_SIZE[0] / 2, y - BOARD_SIZE[1] / 2),
            BOARD_SIZE[0],
            BOARD_SIZE[1],
            color="#5b8bd9",
            alpha=0.25,
            label="board",
        )
    )
    ax.add_patch(plt.Circle((x, y), SLICE_DIAMETER / 2, color="tomato", alpha=0.6, label="slice"))
    summaries = plan.rotation_summaries()
    flange = (world_tip_poses @ T_tip_flange)[..., :2, 3]
    tip = world_tip_poses[..., :2, 3]
    for s, f, p in zip(summaries, flange, tip, strict=True):
        colour = "tab:green" if s.feasible else "0.55"
        ls = "-" if s.feasible else "--"
        ax.plot(f[:, 0], f[:, 1], color=colour, lw=0.9, ls=ls, alpha=0.8)
        ax.plot(p[:, 0], p[:, 1], color=colour, lw=3, alpha=0.8)
        ax.annotate(f"{np.degrees(s.rotation_rad):.0f}", f[-1], fontsize=6, color="0.3")
    if plan.best is not None:
        k = plan.best.rotation_index
        ax.plot(
            flange[k, :, 0],
            flange[k, :, 1],
            color="tab:red",
            lw=2.5,
            label=f"plan: {np.degrees(plan.best.rotation_rad):.1f} deg",
        )
        ax.plot(tip[k, :, 0], tip[k, :, 1], color="tab:red", lw=4)
    ax.plot([], [], color="tab:green", label="feasible rotation (flange path)")
    ax.plot([], [], color="0.55", ls="--", label="infeasible rotation")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"paths of each rotation, slice at ({x:.3f}, {y:.3f}) m")
    ax.legend(fontsize=6, loc="lower left", framealpha=0.6)
    ax.autoscale_view()
    deg = [np.degrees(s.rotation_rad) for s in summaries]
    cost = [np.nan if s.cost is None else s.cost for s in summaries]
    ax_cost.bar(
        deg,
        cost,
        width=360 / len(deg) * 0.8,
        color=[
            "tab:red"
            if plan.best is not None and s.rotation_index == plan.best.rotation_index
            else "tab:green"
            for s in summaries
        ],
    )
    for d, s in zip(deg, summaries, strict=True):
        if not s.feasible:
            ax_cost.annotate(
                s.reason.replace("_", "\n"),
                (d, 0),
                fontsize=5,
                ha="center",
                va="bottom",
                rotation=90,
            )
    ax_cost.set_xlabel("rotation [deg]")
    ax_cost.set_ylabel("best joint path length [rad]")
    ax_cost.set_title("cost per rotation (no bar: infeasible)")
    return fig


def _grid(
    cells: list[Cell], value: Callable[[Cell], float | None]
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(xs, ys, Z) with Z[iy, ix] = value(cell) (NaN when None)."""
    xs = np.unique(np.round([c.x for c in cells], 9))
    ys = np.unique(np.round([c.y for c in cells], 9))
    Z = np.full((len(ys), len(xs)), np.nan)
    for c in cells:
        v = value(c)
        if v is not None:
            Z[np.searchsorted(ys, round(c.y, 9)), np.searchsorted(xs, round(c.x, 9))] = v
    return xs, ys, Z


def _map_axes(ax, xs, ys, Z, cmap, label, vmin=None, vmax=None, fig=None):
    step = xs[1] - xs[0] if len(xs) > 1 else 0.05
    extent = (xs[0] - step / 2, xs[-1] + step / 2, ys[0] - step / 2, ys[-1] + step / 2)
    image = ax.imshow(
        np.ma.masked_invalid(Z),
        origin="lower",
        extent=extent,
        cmap=cmap,
        vmin=vmin,
        vmax=vmax,
        interpolation="nearest",
    )
    ax.plot(0, 0, marker="+", color="k", ms=10)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    if fig is not None:
        fig.colorbar(image, ax=ax, label=label, shrink=0.85)
    return image


def _tip_path_inset(ax, T_slice_tip: np.ndarray, tine_length: float = TINE_LENGTH) -> None:
    """Inset: side view (x-z, slice frame, to scale in cm) of the tip path, with the tines
    drawn at every few waypoints and the slice outline; beside the map, right of its
    colour bar, so it covers no cell."""
    inset = ax.inset_axes((1.3, 0.0, 0.42, 0.34))
    p = T_slice_tip[:, :3, 3] * 100
    roots = p - tine_length * 100 * T_slice_tip[:, :3, 2]
    inset.add_patch(
        plt.Rectangle(
            (-SLICE_DIAMETER * 50, -SLICE_THICKNESS * 50),
            SLICE_DIAMETER * 100,
            SLICE_THICKNESS * 100,
            color="tomato",
        )
    )
    for k in np.linspace(0, len(p) - 1, 9).astype(int):
        inset.plot([p[k, 0], roots[k, 0]], [p[k, 2], roots[k, 2]], color="0.5", lw=0.8)
    inset.plot(p[:, 0], p[:, 2], color="k", lw=1.2)
    inset.set_aspect("equal", adjustable="datalim")
    inset.set_title("fork-tip path, side view x-z [cm]\n(grey: tines)", fontsize=6)
    inset.tick_params(labelsize=5)
    inset.grid(alpha=0.3)


COST_PERCENTILES = (2.0, 98.0)
"""Percentiles of the finite costs that set a cost map's colour limits."""


def robust_limits(*cell_lists: list[Cell]) -> tuple[float | None, float | None]:
    """Colour limits of cost maps: the ``COST_PERCENTILES`` of the finite best costs over
    all the given sweeps, so that a few extreme cells do not wash the map out and maps drawn
    on the same limits compare by eye; (None, None) without a finite cost."""
    costs = np.array(
        [c.best_cost for cells in cell_lists for c in cells if c.best_cost is not None], float
    )
    costs = costs[np.isfinite(costs)]
    if costs.size == 0:
        return None, None
    low, high = np.percentile(costs, COST_PERCENTILES)
    return float(low), float(high)


def plot_cost_map(
    cells: list[Cell],
    title: str,
    T_slice_tip: np.ndarray | None = None,
    vmin: float | None = None,
    vmax: float | None = None,
    cost: Cost = COSTS["path_length"],
):
    """Heatmap of the minimal ``cost`` (its label and unit on the colour bar; default the
    joint path length [rad]); infeasible cells uncoloured. With ``T_slice_tip`` (T, 4, 4)
    the demo's tip path is drawn in an inset beside the map.

    The colour limits default to ``robust_limits(cells)``; costs beyond them take the end
    colours (the colour bar's pointed ends).
    """
    if vmin is None or vmax is None:
        low, high = robust_limits(cells)
        vmin = low if vmin is None else vmin
        vmax = high if vmax is None else vmax
    fig, ax = plt.subplots(figsize=(7.5, 6.5))
    xs, ys, Z = _grid(cells, lambda c: c.best_cost)
    image = _map_axes(ax, xs, ys, Z, "viridis", None, vmin, vmax)
    fig.colorbar(image, ax=ax, label=f"min {cost.label} [{cost.unit}]", shrink=0.85, extend="both")
    ax.set_title(title)
    if T_slice_tip is not None:
        _tip_path_inset(ax, T_slice_tip)
    return fig


def plot_difference_map(
    unrotated: list[Cell],
    rotated: list[Cell],
    by: str = "rotating",
    only: str = "with rotation",
    vmax: float | None = None,
    unit: str = "rad",
):
    """Cost saved by rotating [``unit``]; cells feasible only when rotated are hatched grey.
    ``by``, ``only``: the change named in the title and colour bar (another planner against
    the grid: ``by='tube eps 5 mm'``, ``only='with it'``); ``vmax``: colour limit."""
    a = {(round(c.x, 9), round(c.y, 9)): c for c in unrotated}

    def before(c: Cell) -> Cell | None:
        return a.get((round(c.x, 9), round(c.y, 9)))

    def saved(c: Cell) -> float | None:
        u = before(c)
        if u is None or u.best_cost is None or c.best_cost is None:
            return None
        return u.best_cost - c.best_cost

    def gained(c: Cell) -> float | None:
        u = before(c)
        return 1.0 if c.feasible and not (u is not None and u.feasible) else None

    fig, ax = plt.subplots(figsize=(7.5, 6.5))
    xs, ys, Z = _grid(rotated, saved)
    _map_axes(ax, xs, ys, Z, "magma", f"cost saved by {by} [{unit}]", 0, vmax, fig)
    _, _, G = _grid(rotated, gained)
    _map_axes(ax, xs, ys, G, "Greys", "", 0, 2)
    ax.set_title(f"cost saved by {by} (grey: feasible only {only})")
    return fig


def plot_rotation_map(cells: list[Cell], rotations: int, title: str | None = None):
    """The chosen rotation [deg] per cell (cyclic colour map); ``title`` defaults to the
    grid planner's ('best of N')."""
    fig, ax = plt.subplots(figsize=(7.5, 6.5))
    xs, ys, Z = _grid(cells, lambda c: c.best_rotation_rad)
    _map_axes(ax, xs, ys, np.degrees(Z), "twilight", "chosen rotation [deg]", 0, 360, fig)
    ax.set_title(title or f"chosen rotation (best of {rotations})")
    return fig


REASON_COLOURS = {
    "": "#2ca02c",
    "unreachable": "#d9d9d9",
    "joint_limit": "#9467bd",
    "speed": "#ff7f0e",
    "self_collision": "#d62728",
    "table_collision": "#8c564b",
    "slice_collision": "#e377c2",
}


def plot_reason_map(cells: list[Cell], title: str):
    """Why each cell is infeasible (green: feasible)."""
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    names = list(REASON_COLOURS)
    fig, ax = plt.subplots(figsize=(7.5, 6.5))
    xs, ys, Z = _grid(cells, lambda c: float(names.index(c.reason)))
    _map_axes(
        ax, xs, ys, Z, ListedColormap(list(REASON_COLOURS.values())), "", -0.5, len(names) - 0.5
    )
    present = {c.reason for c in cells}
    ax.legend(
        handles=[
            Patch(color=REASON_COLOURS[n], label=n or "feasible") for n in names if n in present
        ],
        fontsize=7,
        loc="lower left",
    )
    ax.set_title(title)
    return fig


def plot_symmetry(rings, cost: Cost = COSTS["path_length"]) -> plt.Figure:
    """Best ``cost`` against polar angle on circles about the base; the legend below the
    axes, off the curves."""
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for ring in rings:
        ax.plot(
            np.degrees(ring.angles),
            ring.cost,
            marker=".",
            ms=3,
            label=f"r = {ring.radius:.2f} m (spread {ring.spread:.3f} [{cost.unit}])",
        )
    ax.set_xlabel("polar angle of the slice about the base [deg]")
    ax.set_ylabel(f"best {cost.label} over rotations [{cost.unit}]")
    ax.set_title("rotational symmetry of the best cost")
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=2)
    ax.grid(alpha=0.3)
    return fig


def plot_level_rates(label: str, levels: list[float], rates: dict[str, list], per_level: int):
    """The success rate against a factor's level, one line per preset with its 95 % Wilson
    intervals (a robustness study's factor).

    Args:
        label: the factor's axis label (with the unit of the levels).
        levels: (L,) the levels.
        rates: preset -> (L,) its rates at each level (``successes``, ``n``: the planned
            runs, ``low``, ``high``, ``outcomes`` by name).
        per_level: runs per point (in the title).

    A level without a planned run draws no point (its runs say nothing of the grip); it and
    a level with unstable runs are labelled with their counts, one label per preset at its
    own height so none overlaps another.
    """
    fig, ax = plt.subplots(figsize=(5.2, 3.4))
    x = np.arange(len(levels))
    for j, (preset, group) in enumerate(rates.items()):
        xs = x + (j - (len(rates) - 1) / 2) * 0.12
        rate = np.array([r.successes / r.n if r.n else np.nan for r in group])
        err = np.array(
            [
                [r.successes / r.n - r.low if r.n else np.nan for r in group],
                [r.high - r.successes / r.n if r.n else np.nan for r in group],
            ]
        )
        line = ax.errorbar(xs, rate, yerr=err, fmt="o-", capsize=3, label=preset)
        for xi, xl, r in zip(xs, x, group, strict=True):
            notes = [f"{r.outcomes[k]} {k}" for k in ("unstable", "unplanned") if r.outcomes.get(k)]
            if not notes:
                continue
            text = f"{preset}: " + ", ".join(notes)
            if r.n:  # beside its point
                where, offset, ha = (xi, r.successes / r.n), (4, -12), "left"
            else:  # no point: centred on the level, one line per preset
                where, offset, ha = (xl, 0.5), (0, -12 * j), "center"
            ax.annotate(
                text, where, textcoords="offset points", xytext=offset, fontsize=7, ha=ha,
                color=line[0].get_color(),
            )  # fmt: skip
    ax.set_xticks(x, [f"{v:g}" for v in levels])
    ax.set_xlim(-0.5, len(levels) - 0.5)
    ax.set_xlabel(label)
    ax.set_ylabel("success rate (held, of the planned runs)")
    ax.set_ylim(-0.05, 1.05)
    ax.set_title(f"{per_level} runs per point, 95 % Wilson intervals", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def plot_arm_maps(arms: list[tuple[str, list[Cell], list[Cell]]]):
    """Figure 3 beside Figure 4 of each arm, a row an arm: (name, unrotated cells, rotated
    cells); a row's two maps on the same colour limits (``robust_limits``)."""
    cost = COSTS["path_length"]
    fig, axes = plt.subplots(len(arms), 2, figsize=(9.0, 4.0 * len(arms)), squeeze=False)
    for (name, flat, turned), row in zip(arms, axes, strict=True):
        vmin, vmax = robust_limits(flat, turned)
        for ax, cells, kind in ((row[0], flat, "Fig. 3 unrotated"), (row[1], turned, "Fig. 4")):
            xs, ys, Z = _grid(cells, lambda c: c.best_cost)
            label = f"min {cost.label} [{cost.unit}]" if ax is row[1] else None
            _map_axes(ax, xs, ys, Z, "viridis", label, vmin, vmax, fig if label else None)
            ax.set_title(f"{name}: {kind}")
    fig.tight_layout()
    return fig
