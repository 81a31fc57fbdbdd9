"""The ``refined`` planner: the rigid clone at the best continuous rotation.

It runs the grid (theta_k = 2 pi k / N, every candidate fully checked), then scans the
whole circle every ``scan_deg`` (the grid's rotations included) with every check before
contacts (reach, joint limits, speed: ``Planner.pre_contact``), which is cheap and gives
each branch's cost at every scanned rotation. Each gap between two neighbouring scanned
rotations of one branch gets a lower bound of the cost inside it (Piyavskii's, from the
cost at its ends and a Lipschitz constant K: ``lipschitz_factor`` times the largest slope
of the scanned cost over the gap and its two neighbours on each side, at least that factor
times the branch's median slope):

- both ends pass the checks before contacts: (c_a + c_b) / 2 - K h / 2;
- one end passes: that end's cost - K h (a feasibility edge lies in the gap);
- neither: no bound; the gap is taken to hold no candidate (a feasible window narrower
  than the scan step is missed).

Gaps are searched cheapest bound first, and only while the bound is below the best cost
found (the grid's best to start with): a gap is skipped only where the bound shows it
cannot beat it. Inside a gap whose ends are both feasible the cost is minimised by bounded
Brent search (``scipy.optimize.minimize_scalar``, ``cost_tol_deg``); with one feasible end
the feasibility edge is found by bisection (``edge_tol_deg``) and the cost minimised up to
it. Every candidate is checked by the grid planner's own checks, so the plan is the
cheapest feasible candidate met anywhere, the grid's included: it never costs more than
the grid's plan, and on random cells it matches a dense brute force (tests/test_refined.py).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field, replace
from typing import Any, ClassVar, TypedDict

import numpy as np

from rotclone_sim.errors import ConfigError
from rotclone_sim.kinematics.ur5_ik import N_BRANCHES
from rotclone_sim.planning.plan import Plan, Verdict, cost_key
from rotclone_sim.planning.planner import Planner

TWO_PI = 2 * math.pi
NEIGHBOURS = 2
"""Gaps on each side whose slopes enter a gap's Lipschitz constant."""


@dataclass(frozen=True)
class RefineSettings:
    """Settings of the continuous search.

    Attributes:
        scan_deg: spacing of the scan of every check before contacts [deg].
        lipschitz_factor: the bound's Lipschitz constant over the largest scanned slope
            near a gap (at least 1; larger: fewer gaps skipped).
        edge_tol_deg: bisection stops when a feasibility edge is bracketed this tightly [deg].
        cost_tol_deg: ``xatol`` of the bounded cost minimisation [deg].
    """

    scan_deg: float = 1.0
    lipschitz_factor: float = 2.0
    edge_tol_deg: float = 0.05
    cost_tol_deg: float = 0.05

    def __post_init__(self) -> None:
        for name in ("scan_deg", "edge_tol_deg", "cost_tol_deg"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ConfigError(f"{name}: {value!r}; give a positive number [deg]")
        if not (math.isfinite(self.lipschitz_factor) and self.lipschitz_factor >= 1):
            raise ConfigError(f"lipschitz_factor: {self.lipschitz_factor!r}; give a number >= 1")

    def to_json(self) -> dict:
        return {
            "scan_deg": self.scan_deg,
            "lipschitz_factor": self.lipschitz_factor,
            "edge_tol_deg": self.edge_tol_deg,
            "cost_tol_deg": self.cost_tol_deg,
        }


@dataclass(frozen=True)
class RefinedPlan(Plan):
    """A ``Plan`` (its candidates are the grid's) whose ``best`` may lie between grid
    rotations; ``best.rotation_index`` is then the circularly nearest grid rotation.

    Attributes:
        settings: the search settings.
        grid_best_cost: the grid's best cost, None if the grid had no feasible one.
        evaluations: (rotation angle, branch) pairs contact-checked beyond the grid.
        gaps_searched: scan gaps whose bound was below the best cost when reached.
    """

    settings: RefineSettings = field(default_factory=RefineSettings)
    grid_best_cost: float | None = None
    evaluations: int = 0
    gaps_searched: int = 0
    planner_name = "refined"

    @property
    def gain(self) -> float | None:
        """Grid best cost minus refined best cost (>= 0), None without a plan."""
        if self.best is None or self.grid_best_cost is None:
            return None
        assert self.best.cost is not None
        return self.grid_best_cost - self.best.cost

    def to_json(self) -> dict:
        doc = super().to_json()
        doc["settings"] = self.settings.to_json()
        doc["grid_best_cost"] = self.grid_best_cost
        doc["gain"] = self.gain
        doc["evaluations"] = self.evaluations
        doc["gaps_searched"] = self.gaps_searched
        if self.best is not None:
            doc["best"]["rotation_deg"] = round(math.degrees(self.best.rotation_rad), 1)
        return doc


class _RefinedFields(TypedDict):
    """The fields ``RefinedPlan`` adds to a ``Plan``."""

    settings: RefineSettings
    grid_best_cost: float | None
    evaluations: int
    gaps_searched: int


class RefinedPlanner(Planner):
    """The grid planner plus a continuous search of the rotation (module docstring).

    Args:
        trajectory, config: as ``Planner``; ``config.rotations`` is the grid it starts
            from (its rotations are among the scanned ones).
        settings: the search settings (``RefineSettings``).
    """

    name = "refined"
    closed_form_only = True  # the 8 closed-form branches (Planner.closed_form_only)
    Settings: ClassVar[type[Any]] = RefineSettings

    @property
    def refine(self) -> RefineSettings:
        """The continuous search's settings."""
        return self.settings

    def plan(self, target_xy: tuple[float, float]) -> RefinedPlan:
        grid = Planner.plan(self, target_xy)
        xy = grid.target_xy
        search = _Search(self, xy, grid)
        search.run()
        best = search.best(grid.best)
        common: _RefinedFields = {
            "settings": self.refine,
            "grid_best_cost": None if grid.best is None else grid.best.cost,
            "evaluations": search.evaluations,
            "gaps_searched": search.gaps_searched,
        }
        if best is None or best is grid.best:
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

    def scan_thetas(self) -> np.ndarray:
        """(M,) the scanned rotations [rad], ascending in [0, 2 pi): every ``scan_deg``
        and the grid's rotations (exactly)."""
        n = max(1, round(360 / self.refine.scan_deg))
        uniform = TWO_PI * np.arange(n) / n
        apart = np.abs(uniform[:, None] - self.thetas[None, :])
        apart = np.minimum(apart, TWO_PI - apart).min(axis=1)
        return np.sort(np.concatenate([self.thetas, uniform[apart > 1e-9]]))

    def nearest_grid_index(self, theta: float) -> int:
        """The grid rotation circularly nearest to ``theta`` [rad]."""
        apart = np.abs(self.thetas - theta % TWO_PI)
        return int(np.argmin(np.minimum(apart, TWO_PI - apart)))


def gap_bounds(
    thetas: np.ndarray, cost: np.ndarray, factor: float
) -> tuple[np.ndarray, np.ndarray]:
    """The lower bound of the cost in every gap of a scan (module docstring).

    Args:
        thetas: (M,) scanned rotations [rad], ascending in [0, 2 pi); gap k runs from
            thetas[k] to the next one (the last gap wraps to thetas[0] + 2 pi).
        cost: (M, 8) each branch's cost there, inf where a check before contacts fails.
        factor: the Lipschitz factor.

    Returns:
        bounds (M, 8) (inf: no bound, the gap is skipped) and the gap widths h (M,) [rad].
    """
    h = np.diff(np.append(thetas, thetas[0] + TWO_PI))
    c0, c1 = cost, np.roll(cost, -1, axis=0)
    both = np.isfinite(c0) & np.isfinite(c1)
    with np.errstate(invalid="ignore"):
        slope = np.where(both, np.abs(c1 - c0) / h[:, None], np.nan)
    near = np.stack([np.roll(slope, s, axis=0) for s in range(-NEIGHBOURS, NEIGHBOURS + 1)])
    with warnings.catch_warnings():  # a branch or a gap without any slope: nan, then 0
        warnings.simplefilter("ignore", RuntimeWarning)
        local = np.nan_to_num(np.nanmax(near, axis=0), nan=0.0)
        floor = np.nan_to_num(np.nanmedian(slope, axis=0), nan=0.0)
    K = factor * np.maximum(local, floor[None, :])
    hk = h[:, None]
    with np.errstate(invalid="ignore"):
        one_end = np.where(np.isfinite(c0), c0, c1) - K * hk
        bounds = np.where(both, (c0 + c1) / 2 - K * hk / 2, one_end)
    return np.where(np.isfinite(c0) | np.isfinite(c1), bounds, np.inf), h


class _Search:
    """The scan and the gap searches of one slice; verdicts remembered by angle and branch."""

    def __init__(self, planner: RefinedPlanner, xy: tuple[float, float], grid: Plan):
        self.planner, self.xy = planner, xy
        self.settings = planner.refine
        self.seen: dict[tuple[float, int], Verdict] = {}
        for v in grid.candidates:  # the grid's verdicts are final
            self.seen[float(planner.thetas[v.rotation_index]), v.start_index] = v
        self.best_cost = cost_key(None if grid.best is None else grid.best.cost)
        self.evaluations = 0
        self.gaps_searched = 0
        self.hint: dict[int, int] = {}
        """Per branch, the waypoint of its last contact: a likely one at the next angle."""

    def run(self) -> None:
        """Scan, bound every gap, search the gaps cheapest bound first while the bound is
        below the best cost found."""
        thetas = self.planner.scan_thetas()
        pre = self.planner.pre_contact_table(self.xy, thetas)
        cost = np.full((len(thetas), N_BRANCHES), np.inf)
        for k, b, pending_cost in pre.pending():
            cost[k, b] = pending_cost
        bounds, h = gap_bounds(thetas, cost, self.settings.lipschitz_factor)
        for flat in np.argsort(bounds, axis=None, kind="stable"):
            k, b = divmod(int(flat), N_BRANCHES)
            if not bounds[k, b] < self.best_cost:
                break
            self.gaps_searched += 1
            k1 = (k + 1) % len(thetas)
            ends = [
                self._end(float(thetas[k]), pre.verdict(k, b)),
                self._end(float(thetas[k]) + float(h[k]), pre.verdict(k1, b)),
            ]
            self._search_gap(b, ends)

    def _end(self, theta: float, pre: Verdict) -> tuple[float, Verdict]:
        """A gap's end: its angle [rad] and final verdict (contacts checked if it passed
        the checks before them)."""
        key = (theta % TWO_PI, pre.start_index)
        if key not in self.seen and pre.reason == "pending":
            self._remember(theta, self._checked(pre))
        return theta, self.seen.get(key, pre)

    def _remember(self, theta: float, v: Verdict) -> Verdict:
        k = self.planner.nearest_grid_index(theta)
        v = replace(v, rotation_index=k, rotation_rad=theta % TWO_PI)
        self.seen[theta % TWO_PI, v.start_index] = v
        self.evaluations += 1
        if v.feasible:
            self.best_cost = min(self.best_cost, cost_key(v.cost))
        return v

    def _search_gap(self, branch: int, ends: list[tuple[float, Verdict]]) -> None:
        (a, va), (b, vb) = ends
        if va.feasible and vb.feasible:
            self._minimise(branch, a, b)
        elif va.feasible:
            self._minimise(branch, a, self._edge(a, b, branch))
        elif vb.feasible:
            self._minimise(branch, self._edge(b, a, branch), b)

    def verdict(self, theta: float, branch: int) -> Verdict:
        """The verdict of ``branch`` at rotation ``theta`` [rad] (the grid's checks; only
        this branch is contact-checked, and a contact at a waypoint settles it)."""
        key = (theta % TWO_PI, branch)
        if key in self.seen:
            return self.seen[key]
        v = self.planner.pre_contact_table(self.xy, np.array([theta])).verdict(0, branch)
        if v.reason == "pending":
            v = self._checked(v)
        return self._remember(theta, v)

    def _checked(self, v: Verdict) -> Verdict:
        """The contact check of a pending candidate, a contact at a waypoint settling it:
        first at the branch's ``hint``, then along the path (``contact_verdict``). The
        search reads only whether a verdict is feasible and its cost, so a contact found at
        the hint stands for the path's first."""
        assert v.q is not None  # pending candidates carry their path
        hint = self.hint.get(v.start_index)
        if hint is not None and (hit := self.planner.checker.collision_at(v.q[hint], hint)):
            return v.touching(hit.waypoint, hit.kind, hit.geoms)
        v = self.planner.contact_verdict(self.xy, v, fail_fast=True)
        if v.waypoint is not None and v.reason != "speed":
            self.hint[v.start_index] = v.waypoint
        return v

    def _edge(self, inside: float, outside: float, branch: int) -> float:
        """The feasible end of the bracketed feasibility edge between ``inside``
        (feasible) and ``outside`` (infeasible) [rad]."""
        tol = math.radians(self.settings.edge_tol_deg)
        while abs(outside - inside) > tol:
            mid = 0.5 * (inside + outside)
            if self.verdict(mid, branch).feasible:
                inside = mid
            else:
                outside = mid
        return inside

    def _minimise(self, branch: int, lo: float, hi: float) -> None:
        """Bounded Brent search of the cost in [lo, hi] [rad] (every angle it tries is
        remembered, so the best found is kept whatever Brent returns)."""
        tol = math.radians(self.settings.cost_tol_deg)
        if hi - lo <= tol:
            return
        penalty = 1e6  # infeasible angles inside the gap

        def cost(theta: float) -> float:
            v = self.verdict(float(theta), branch)
            return v.cost if v.feasible and v.cost is not None else penalty

        from scipy.optimize import minimize_scalar  # here: a grid sweep never loads it

        minimize_scalar(cost, bounds=(lo, hi), method="bounded", options={"xatol": tol})

    def best(self, grid_best: Verdict | None) -> Verdict | None:
        """The cheapest feasible verdict met, the grid's best winning ties."""
        met = [v for v in self.seen.values() if v.feasible]
        best = min(met, key=lambda v: cost_key(v.cost), default=None)
        if best is None or (
            grid_best is not None and cost_key(grid_best.cost) <= cost_key(best.cost)
        ):
            return grid_best
        return best
