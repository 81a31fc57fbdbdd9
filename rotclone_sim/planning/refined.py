"""The ``refined`` planner: the rigid clone at the best continuous rotation.

The grid (theta_k = 2 pi k / N) brackets the search. For each start branch, every run of
consecutive feasible grid rotations is one feasible interval. The cost is minimised inside
it by bounded Brent search (``scipy.optimize.minimize_scalar``); where the minimum lies at
an end of the run, that feasibility edge is found by bisection against the infeasible
grid neighbour (to ``edge_tol_deg``) and the cost minimised again up to the edge. Each
candidate is checked by the grid planner's own ``evaluate_thetas``, so the checks are the
grid's. The plan is the cheapest feasible candidate met anywhere, the grid's included, so
it never costs more than the grid's plan.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import TypedDict

import numpy as np
from scipy.optimize import minimize_scalar

from rotclone_sim.errors import ConfigError
from rotclone_sim.kinematics.ur5_ik import N_BRANCHES
from rotclone_sim.motion.trajectory import TaskTrajectory
from rotclone_sim.planning.plan import Plan, Verdict, cost_key
from rotclone_sim.planning.planner import Planner, PlannerConfig

TWO_PI = 2 * math.pi


@dataclass(frozen=True)
class RefineSettings:
    """Settings of the continuous search.

    Attributes:
        edge_tol_deg: bisection stops when a feasibility edge is bracketed this tightly [deg].
        cost_tol_deg: ``xatol`` of the bounded cost minimisation [deg].
        margin: only intervals whose best grid cost is within this fraction of the grid's
            best cost are refined (the others would have to gain more than that).
    """

    edge_tol_deg: float = 0.05
    cost_tol_deg: float = 0.05
    margin: float = 0.02

    def __post_init__(self) -> None:
        for name in ("edge_tol_deg", "cost_tol_deg", "margin"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ConfigError(f"{name}: {value!r}; give a positive number")


@dataclass(frozen=True)
class RefinedPlan(Plan):
    """A ``Plan`` (its candidates are the grid's) whose ``best`` may lie between grid
    rotations; ``best.rotation_index`` is then the grid rotation its interval started from.

    Attributes:
        settings: the search settings.
        grid_best_cost: the grid's best cost [rad], None if the grid had no feasible one.
        evaluations: (rotation angle, branch) pairs checked beyond the grid.
    """

    settings: RefineSettings = field(default_factory=RefineSettings)
    grid_best_cost: float | None = None
    evaluations: int = 0
    planner_name = "refined"

    @property
    def gain(self) -> float | None:
        """Grid best cost minus refined best cost [rad] (>= 0), None without a plan."""
        if self.best is None or self.grid_best_cost is None:
            return None
        assert self.best.cost is not None
        return self.grid_best_cost - self.best.cost

    def to_json(self) -> dict:
        doc = super().to_json()
        doc["settings"] = {
            "edge_tol_deg": self.settings.edge_tol_deg,
            "cost_tol_deg": self.settings.cost_tol_deg,
            "margin": self.settings.margin,
        }
        doc["grid_best_cost"] = self.grid_best_cost
        doc["gain"] = self.gain
        doc["evaluations"] = self.evaluations
        if self.best is not None:
            doc["best"]["rotation_deg"] = round(math.degrees(self.best.rotation_rad), 1)
        return doc


@dataclass
class _Interval:
    """A feasible interval of one branch: theta in [lo, hi] [rad] (unwrapped, lo < hi),
    bracketed outside by infeasible angles out_lo < lo and out_hi > hi (None: no edge,
    the whole circle is feasible)."""

    branch: int
    grid_index: int
    lo: float
    hi: float
    out_lo: float | None
    out_hi: float | None


class _RefinedFields(TypedDict):
    """The fields ``RefinedPlan`` adds to a ``Plan``."""

    settings: RefineSettings
    grid_best_cost: float | None
    evaluations: int


class RefinedPlanner(Planner):
    """The grid planner plus a continuous search of the rotation (module docstring).

    Args:
        trajectory, config: as ``Planner`` (default config: ``PlannerConfig()``);
            ``config.rotations`` is the bracketing grid.
        settings: the search settings.
    """

    def __init__(
        self,
        trajectory: TaskTrajectory,
        config: PlannerConfig | None = None,
        settings: RefineSettings = RefineSettings(),
    ):
        super().__init__(trajectory, config or PlannerConfig())
        self.settings = settings

    def plan(self, target_xy: tuple[float, float]) -> RefinedPlan:
        grid = super().plan(target_xy)
        xy = grid.target_xy
        grid_best = grid.best
        search = _Search(self, xy)
        for iv in self._intervals(grid.candidates, grid_best):
            search.refine(iv)
        best = search.best(grid_best)
        common: _RefinedFields = {
            "settings": self.settings,
            "grid_best_cost": None if grid_best is None else grid_best.cost,
            "evaluations": search.evaluations,
        }
        if best is None or best is grid_best:
            return RefinedPlan(**{**grid.__dict__, **common})
        path_t, path_q = self.dense_path(xy, best)
        assert best.q is not None
        return RefinedPlan(
            xy,
            grid.t,
            grid.candidates,
            best,
            self.tip_positions(best.q),
            path_t,
            path_q,
            grid.config,
            **common,
        )

    def _intervals(self, candidates, grid_best: Verdict | None) -> list[_Interval]:
        """Per branch, the runs of consecutive feasible grid rotations (circularly) whose
        best grid cost is within ``margin`` of the grid's best."""
        if grid_best is None:
            return []
        assert grid_best.cost is not None
        limit = grid_best.cost * (1 + self.settings.margin)
        N = len(self.thetas)
        step = TWO_PI / N
        feasible = np.zeros((N, N_BRANCHES), dtype=bool)
        cost = np.full((N, N_BRANCHES), np.inf)
        for v in candidates:
            if v.feasible:
                feasible[v.rotation_index, v.start_index] = True
                cost[v.rotation_index, v.start_index] = v.cost
        out = []
        for b in range(N_BRANCHES):
            f = feasible[:, b]
            if f.all():
                k = int(np.argmin(cost[:, b]))
                out.append(_Interval(b, k, (k - N / 2) * step, (k + N / 2) * step, None, None))
                continue
            # Runs start after an infeasible rotation; walk each once around the circle.
            for start in np.flatnonzero(f & ~np.roll(f, 1)):
                length = 0
                while f[(start + length) % N]:
                    length += 1
                run = (start + np.arange(length)) % N
                if cost[run, b].min() > limit:
                    continue
                k = int(run[np.argmin(cost[run, b])])
                lo, hi = start * step, (start + length - 1) * step
                out.append(_Interval(b, k, lo, hi, lo - step, hi + step))
        return out


class _Search:
    """Evaluations of one slice at off-grid rotations, remembered by angle and branch."""

    def __init__(self, planner: RefinedPlanner, xy: tuple[float, float]):
        self.planner, self.xy = planner, xy
        self.seen: dict[tuple[float, int], Verdict] = {}
        self.evaluations = 0

    def verdict(self, theta: float, branch: int, grid_index: int) -> Verdict:
        """The verdict of ``branch`` at rotation ``theta`` [rad]; only that branch is
        contact-checked (the search follows one branch at a time)."""
        if (theta, branch) not in self.seen:
            (v,) = (
                v
                for v in self.planner.evaluate_thetas(
                    self.xy, np.array([theta]), True, branches=(branch,)
                )
                if v.start_index == branch
            )
            self.seen[theta, branch] = replace(
                v, rotation_index=grid_index, rotation_rad=theta % TWO_PI
            )
            self.evaluations += 1
        return self.seen[theta, branch]

    def _edge(self, inside: float, outside: float, iv: _Interval) -> float:
        """The feasible end of the bracketed feasibility edge between ``inside``
        (feasible) and ``outside`` (infeasible) [rad]."""
        tol = math.radians(self.planner.settings.edge_tol_deg)
        while abs(outside - inside) > tol:
            mid = 0.5 * (inside + outside)
            if self.verdict(mid, iv.branch, iv.grid_index).feasible:
                inside = mid
            else:
                outside = mid
        return inside

    def _minimise(self, iv: _Interval, lo: float, hi: float) -> float:
        """The angle in [lo, hi] [rad] of least cost found by bounded Brent search."""
        tol = math.radians(self.planner.settings.cost_tol_deg)
        if hi - lo <= tol:
            return lo
        penalty = 1e6  # infeasible angles inside the interval (missed by the grid)

        def cost(theta: float) -> float:
            v = self.verdict(float(theta), iv.branch, iv.grid_index)
            return v.cost if v.feasible and v.cost is not None else penalty

        return float(
            minimize_scalar(cost, bounds=(lo, hi), method="bounded", options={"xatol": tol}).x
        )

    def refine(self, iv: _Interval) -> None:
        """Minimise the cost between the feasible grid ends; where the minimum lies at an
        end, bisect that feasibility edge and minimise again up to it."""
        tol = math.radians(self.planner.settings.cost_tol_deg)
        theta = self._minimise(iv, iv.lo, iv.hi)
        if iv.out_lo is not None and theta - iv.lo <= 2 * tol:
            self._minimise(iv, self._edge(iv.lo, iv.out_lo, iv), iv.lo)
        if iv.out_hi is not None and iv.hi - theta <= 2 * tol:
            self._minimise(iv, iv.hi, self._edge(iv.hi, iv.out_hi, iv))

    def best(self, grid_best: Verdict | None) -> Verdict | None:
        """The cheapest feasible verdict met, the grid's best winning ties."""
        met = [v for v in self.seen.values() if v.feasible]
        best = min(met, key=lambda v: cost_key(v.cost), default=None)
        if best is None or (
            grid_best is not None and cost_key(grid_best.cost) <= cost_key(best.cost)
        ):
            return grid_best
        return best
