"""The ``freeyaw`` planner: the Descartes-style rival, a free yaw per waypoint.

Each waypoint's yaw about the vertical through the slice centre is sampled every
``step_deg`` (always including the grid's rotations theta_k); between consecutive waypoints
it may change by at most ``max_change_deg`` so that the fork does not spin. The layered DP
(``planning.ladder``) minimises the planner's cost over those yaws (min-sum or min-max, as
the cost adds up), contacts checked lazily on the executed path, along which the yaw is
interpolated linearly in time.

A constant yaw equal to a grid rotation is one of its paths, so it never costs more than
``grid`` in that cost; with ``max_change_deg = 0`` it is the best constant yaw over its
samples.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from rotclone_sim.errors import ConfigError
from rotclone_sim.motion.trajectory import TaskTrajectory
from rotclone_sim.planning.ladder import (
    LadderPath,
    LadderSolver,
    executed_obstruction,
    ladder_graph,
    ladder_verdict,
)
from rotclone_sim.planning.plan import Plan, cost_key
from rotclone_sim.planning.planner import Planner, PlannerConfig
from rotclone_sim.transforms import make_transform, rot_z

TWO_PI = 2 * math.pi


@dataclass(frozen=True)
class FreeYawSettings:
    """Settings of the free yaw.

    Attributes:
        step_deg: yaw sampling [deg] (the grid's rotations are added).
        max_change_deg: largest yaw change between consecutive waypoints [deg].
        max_solves: DP solves before the lazy contact loop gives up.
    """

    step_deg: float = 2.5
    max_change_deg: float = 5.0
    max_solves: int = 200

    def __post_init__(self) -> None:
        if not (math.isfinite(self.step_deg) and 0 < self.step_deg <= 360):
            raise ConfigError(f"step_deg: {self.step_deg!r}; give a yaw step in (0, 360] deg")
        if not (math.isfinite(self.max_change_deg) and 0 <= self.max_change_deg < 180):
            raise ConfigError(
                f"max_change_deg: {self.max_change_deg!r}; give a change in [0, 180) deg"
            )


@dataclass(frozen=True)
class FreeYawPlan(Plan):
    """A ``Plan`` (its candidates are the grid's) whose ``best`` may turn its yaw.

    Attributes:
        yaw: the free-yaw settings.
        yaws: (T,) the best path's yaw at each waypoint [rad] (unwrapped), None if none.
        grid_best_cost: the grid's best cost, None if none.
        graph: the DP graph sizes: layers, samples per layer, nodes, edges, solves.
    """

    yaw: FreeYawSettings = field(default_factory=FreeYawSettings)
    yaws: np.ndarray | None = field(default=None, repr=False)
    grid_best_cost: float | None = None
    graph: dict = field(default_factory=dict)
    planner_name = "freeyaw"

    def to_json(self) -> dict:
        doc = super().to_json()
        doc["settings"] = {
            "step_deg": self.yaw.step_deg,
            "max_change_deg": self.yaw.max_change_deg,
            "max_solves": self.yaw.max_solves,
        }
        doc["grid_best_cost"] = self.grid_best_cost
        doc["graph"] = self.graph
        if self.best is not None and self.yaws is not None:
            doc["best"]["yaw_rad"] = self.yaws.tolist()
        return doc


class FreeYawPlanner(Planner):
    """The grid planner, then the free-yaw DP (module docstring).

    Args:
        trajectory, config: as ``Planner``.
        settings: the free-yaw settings (``FreeYawSettings``).
    """

    name = "freeyaw"
    closed_form_only = True  # the 8 closed-form branches (Planner.closed_form_only)
    Settings = FreeYawSettings

    def __init__(
        self,
        trajectory: TaskTrajectory,
        config: PlannerConfig | None = None,
        settings: FreeYawSettings | None = None,
    ):
        super().__init__(trajectory, config, settings)
        yaw = self.settings
        n = max(1, round(360 / yaw.step_deg))
        sampled = np.radians(yaw.step_deg) * np.arange(n)
        self.yaws = np.unique(np.round(np.concatenate([sampled, self.thetas]) % TWO_PI, 12))
        apart = np.abs(self.yaws[:, None] - self.yaws[None, :])
        apart = np.minimum(apart, TWO_PI - apart)
        self.pairs = np.argwhere(apart <= math.radians(yaw.max_change_deg) + 1e-9)

    def plan(self, target_xy: tuple[float, float]) -> FreeYawPlan:
        grid = super().plan(target_xy)
        xy = grid.target_xy
        self.checker.set_slice_xy(xy)
        W = self.world_tip_poses(xy, self.yaws).swapaxes(0, 1)  # (T, Y, 4, 4)
        g = ladder_graph(self, W, self.pairs)
        solver = LadderSolver(g, self.spec.lower, self.spec.upper)
        dense_of: dict[int, tuple[np.ndarray, np.ndarray | None]] = {}

        def check(path: LadderPath):
            yaws = self.path_yaws(path)
            obstruction, dense = executed_obstruction(self, path, self._executed(xy, yaws))
            dense_of[id(path)] = (yaws, dense)
            return obstruction

        path, _ = solver.solve_lazily(check, self.settings.max_solves, self.checker.collides)
        common = dict(
            yaw=self.settings,
            grid_best_cost=None if grid.best is None else grid.best.cost,
            graph={
                "layers": g.layers,
                "samples": len(self.yaws),
                "nodes": g.nodes,
                "edges": solver.edges,
                "solves": solver.solves,
            },
        )
        if path is None or (
            grid.best is not None and cost_key(grid.best.cost) <= cost_key(path.cost)
        ):
            yaws = (
                None
                if grid.best is None
                else np.full(len(self.waypoints.t), grid.best.rotation_rad)
            )
            return FreeYawPlan(**{**grid.__dict__, **common, "yaws": yaws})
        yaws, dense = dense_of[id(path)]
        if dense is None:
            raise RuntimeError("free yaw: the clean ladder path has no executed joint path")
        apart = np.abs(self.thetas - yaws[0] % TWO_PI)
        k = int(np.argmin(np.minimum(apart, TWO_PI - apart)))  # nearest grid rotation, circular
        verdict = ladder_verdict(path, k, float(yaws[0] % TWO_PI))
        return FreeYawPlan(
            **{
                **grid.__dict__,
                **common,
                "best": verdict,
                "tip_pos": self.tip_positions(path.q),  # verdict.q is path.q
                "path_t": self.trajectory.t,
                "path_q": dense,
                "yaws": yaws,
            }
        )

    def path_yaws(self, path: LadderPath) -> np.ndarray:
        """(T,) the path's yaw at each waypoint [rad], unwrapped from the first."""
        y = self.yaws[path.samples]
        steps = np.diff(y)
        steps -= TWO_PI * np.round(steps / TWO_PI)
        return y[0] + np.concatenate([[0.0], np.cumsum(steps)])

    def _executed(self, xy: tuple[float, float], yaws: np.ndarray) -> np.ndarray:
        """(S, 4, 4) world tip poses of the executed path: yaw interpolated in time."""
        yaw = np.interp(self.trajectory.t, self.waypoints.t, yaws)
        center = np.array([xy[0], xy[1], self.config.slice_center_z])
        M = make_transform(rot_z(yaw), center)  # (S, 4, 4)
        return M @ self.trajectory.slice_frame_poses(xy, yaw)
