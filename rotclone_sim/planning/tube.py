"""The ``tube`` planner: the clone may leave the demonstrated poses inside a tube.

Each waypoint's tip may move by at most eps [m] from the demonstrated position and tilt its
fork axis (the tip's z axis) by at most delta [deg]; the roll about the fork axis stays the
demo's, and the yaw about the vertical through the slice stays the clone's rotation.

Rotation: the ``refined`` planner's (the scan, its bound and Brent search) best rotation;
the tube DP runs there. Where ``refined`` finds no feasible rotation, the DP runs at every grid
rotation and the cheapest clean path wins.

Offsets (``planning.tube_offsets``: dx, dy, dz [m] in the slice frame and the fork axis's
tilt a1, a2 [rad]) are sampled from one fixed lattice: the lattice points on its five axes
inside the waypoint's tube. A narrower tube's samples are a subset of a wider one's, so a
wider tube never costs more at the DP nor loses a cell. The DP (``planning.ladder``)
minimises the planner's cost over them (min-sum or min-max, as the cost adds up), contacts
checked lazily on the executed path. For the joint path length, SLSQP then polishes all
five offsets of every waypoint jointly, inside the tube, on the DP path's branch
(``planning.tube_polish``); its result replaces the DP's only if it passes every check and
is cheaper. The other costs are not smooth in the offsets, so they keep the DP's path.

Phases: where the trajectory has phases (the demo file's optional ``phases`` field,
``rotclone_sim.motion.phases``), each waypoint's radii are min(eps, max_eps_m) and
min(delta, max_delta_deg) with the tightest caps of every phase the path next to it passes
through (``Phases.caps_at``); the shipped demos cap the pierce and the tilt at 2 mm and
no tilt, the lift at no tilt. Without phases (older or user files) a rule on the
trajectory stands in: a waypoint whose tip is at or below the slice top (slice-frame
z <= half the slice's thickness: the pierce and the tilt) gets min(eps, ``pierce_eps_m``) and no
tilt, every later waypoint (the lift, the slice on the tines) no tilt. Offsets are
interpolated linearly in time along the executed path, and the executed path is what is
checked.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from rotclone_sim.errors import ConfigError
from rotclone_sim.planning.ladder import (
    LadderPath,
    LadderSolver,
    executed_obstruction,
    ladder_graph,
    ladder_verdict,
)
from rotclone_sim.planning.plan import Verdict, cost_key
from rotclone_sim.planning.prechecks import fit_joint_limits
from rotclone_sim.planning.refined import RefinedPlan, RefinedPlanner, RefineSettings
from rotclone_sim.planning.tube_offsets import (
    LATTICE_DEG,
    LATTICE_M,
    offset_poses,
    star_lattice,
    tilt_axes,
)
from rotclone_sim.planning.tube_polish import TubePolish

POLISHED_COST = "path_length"
"""The one cost the SLSQP polish minimises (its gradient is the path length's)."""


@dataclass(frozen=True)
class TubeSettings:
    """Settings of the tube.

    Attributes:
        eps_m: largest tip position offset [m].
        delta_deg: largest tilt of the fork axis [deg].
        pierce_eps_m: position offset cap at the waypoints at or below the slice top [m],
            for a demo without phases (the z rule); the shipped takes write it as their
            pierce and tilt phases' cap.
        polish: run the SLSQP polish (for the joint path length only).
        max_solves: DP solves per rotation before the lazy contact loop gives up.
        refine: the settings of the ``refined`` search that picks the rotation.
    """

    eps_m: float = 0.01
    delta_deg: float = 10.0
    pierce_eps_m: float = 0.002
    polish: bool = True
    max_solves: int = 200
    refine: RefineSettings = RefineSettings()

    def __post_init__(self) -> None:
        for name in ("eps_m", "delta_deg", "pierce_eps_m"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
                raise ConfigError(f"{name}: {value!r}; give a number >= 0")
        if self.delta_deg > 90:
            raise ConfigError(f"delta_deg: {self.delta_deg!r}; give a tilt of at most 90 deg")


@dataclass(frozen=True)
class TubePlan(RefinedPlan):
    """A ``RefinedPlan`` whose ``best`` may leave the demonstrated poses inside the tube.

    Attributes:
        tube: the tube settings.
        offsets: (T, 5) the best path's offsets at the waypoints (dx, dy, dz [m], a1, a2
            [rad]), None without a plan.
        refined_best_cost: the rigid clone's best cost (``refined``), None if none.
        dp_cost: the tube DP's best clean cost before the polish, None if none.
        graph: the DP graph sizes: layers, samples per layer, nodes, edges, solves.
        radii_from: where the per-waypoint radii came from: 'phases' (the demo file's) or
            'z rule' (a demo without phases).
    """

    tube: TubeSettings = field(default_factory=TubeSettings)
    offsets: np.ndarray | None = field(default=None, repr=False)
    refined_best_cost: float | None = None
    dp_cost: float | None = None
    graph: dict = field(default_factory=dict)
    radii_from: str = "z rule"
    planner_name = "tube"

    def to_json(self) -> dict:
        doc = super().to_json()
        doc["settings"]["tube"] = {
            "eps_m": self.tube.eps_m,
            "delta_deg": self.tube.delta_deg,
            "pierce_eps_m": self.tube.pierce_eps_m,
            "polish": self.tube.polish,
            "max_solves": self.tube.max_solves,
            "lattice_m": LATTICE_M,
            "lattice_deg": LATTICE_DEG,
            "radii_from": self.radii_from,
        }
        doc["refined_best_cost"] = self.refined_best_cost
        doc["dp_cost"] = self.dp_cost
        doc["graph"] = self.graph
        if self.best is not None and self.offsets is not None:
            doc["best"]["offsets"] = self.offsets.tolist()
        return doc


class TubePlanner(RefinedPlanner):
    """``refined``'s rotation, then the tube DP and polish there (module docstring).

    Args:
        trajectory, config: as ``Planner``.
        settings: the tube settings (``TubeSettings``; its ``refine`` is the rotation
            search's).
    """

    name = "tube"
    Settings = TubeSettings

    def __init__(self, trajectory, config=None, settings: TubeSettings | None = None):
        super().__init__(trajectory, config, settings)
        tube = self.settings
        self.samples = star_lattice(tube.eps_m, tube.delta_deg)  # (S, 5)
        eps_i, delta_i = self.tube_radii()
        pos = np.linalg.norm(self.samples[:, :3], axis=1)
        tilt = np.linalg.norm(self.samples[:, 3:], axis=1)
        self.sample_ok = (pos <= eps_i[:, None] + 1e-12) & (tilt <= delta_i[:, None] + 1e-12)
        S = len(self.samples)
        self.pairs = np.stack(np.meshgrid(np.arange(S), np.arange(S), indexing="ij"), -1)
        self.pairs = self.pairs.reshape(-1, 2)

    @property
    def refine(self) -> RefineSettings:
        return self.settings.refine

    def tube_radii(self) -> tuple[np.ndarray, np.ndarray]:
        """Per waypoint, the position [m] and tilt [rad] radii of its tube (phases: module
        docstring; the z rule where the trajectory has none); (T,), (T,)."""
        phases = self.waypoints.phases
        if phases is not None:
            max_eps, max_delta = phases.caps_at(self.waypoints.t)
            eps = np.minimum(self.settings.eps_m, max_eps)
            return eps, np.radians(np.minimum(self.settings.delta_deg, max_delta))
        z = self.waypoints.T_slice_tip[:, 2, 3]
        pierce = z <= self.config.slice_thickness_m / 2
        after = np.arange(len(z)) > (np.argmax(pierce) if pierce.any() else len(z))
        tube = self.settings
        eps = np.where(pierce, min(tube.eps_m, tube.pierce_eps_m), tube.eps_m)
        delta = np.where(pierce | after, 0.0, math.radians(tube.delta_deg))
        return eps, delta

    def plan(self, target_xy: tuple[float, float]) -> TubePlan:
        base = super().plan(target_xy)
        xy = base.target_xy
        if base.best is not None:
            rotations = [(base.best.rotation_index, base.best.rotation_rad)]
        else:
            rotations = list(enumerate(self.thetas.tolist()))
        best: tuple[Verdict, np.ndarray, np.ndarray] | None = None
        graph: dict = {"layers": len(self.waypoints.t), "samples": len(self.samples)}
        for k, theta in rotations:
            found = self._ladder(xy, k, theta, graph)
            if found is not None and (best is None or found[0].cost < best[0].cost):
                best = found
        dp_cost = None if best is None else best[0].cost
        if best is not None and self.settings.polish and self.cost.name == POLISHED_COST:
            best = self._polish(xy, *best)
        common = dict(
            tube=self.settings,
            refined_best_cost=None if base.best is None else base.best.cost,
            dp_cost=dp_cost,
            graph=graph,
            radii_from="z rule" if self.waypoints.phases is None else "phases",
        )
        rigid = base.best
        if best is None or (rigid is not None and cost_key(rigid.cost) <= cost_key(best[0].cost)):
            offsets = None if rigid is None else np.zeros((len(self.waypoints.t), 5))
            return TubePlan(**{**base.__dict__, **common, "offsets": offsets})
        verdict, offsets, dense = best
        if verdict.q is None:
            raise RuntimeError(f"tube: best candidate {verdict} has no joint path")
        return TubePlan(
            **{
                **base.__dict__,
                **common,
                "best": verdict,
                "tip_pos": self.tip_positions(verdict.q),
                "path_t": self.trajectory.t,
                "path_q": dense,
                "offsets": offsets,
            }
        )

    def dense_offsets(self, offsets: np.ndarray) -> np.ndarray:
        """Waypoint offsets (T, 5) interpolated linearly in time to every sample (S, 5)."""
        t, tw = self.trajectory.t, self.waypoints.t
        return np.stack([np.interp(t, tw, offsets[:, c]) for c in range(5)], axis=1)

    def _world(self, xy: tuple[float, float], theta: float, T_slice: np.ndarray) -> np.ndarray:
        """Slice-frame tip poses (..., 4, 4) placed at the slice xy, turned by theta."""
        c, s, z = math.cos(theta), math.sin(theta), self.config.slice_center_z
        M = np.array([[c, -s, 0, xy[0]], [s, c, 0, xy[1]], [0, 0, 1, z], [0, 0, 0, 1.0]])
        return M @ T_slice

    def _executed_poses(self, xy, theta, offsets) -> np.ndarray:
        """(S, 4, 4) world tip poses of the executed path with waypoint offsets (T, 5)."""
        T_slice = self.trajectory.slice_frame_poses(xy, theta)
        return self._world(xy, theta, offset_poses(T_slice, self.dense_offsets(offsets)))

    def _ladder(self, xy, k, theta, graph):
        """The tube DP at one rotation: (verdict, offsets (T, 5), dense (S, 6)) or None."""
        self.checker.set_slice_xy(xy)
        Tw = self.waypoints.slice_frame_poses(xy, theta)[:, None]  # (T, 1, 4, 4)
        shape = (len(Tw), *self.samples.shape)
        W = self._world(xy, theta, offset_poses(Tw, np.broadcast_to(self.samples, shape)))
        g = ladder_graph(self, W, self.pairs, self.sample_ok)
        solver = LadderSolver(g, self.spec.lower, self.spec.upper)
        dense_of: dict[int, np.ndarray | None] = {}

        def check(path: LadderPath):
            obstruction, dense = executed_obstruction(
                self, path, self._executed_poses(xy, theta, self.samples[path.samples])
            )
            dense_of[id(path)] = dense
            return obstruction

        path, _ = solver.solve_lazily(check, self.settings.max_solves, self.checker.collides)
        graph.setdefault("nodes", g.nodes)
        graph.setdefault("edges", solver.edges)
        graph["solves"] = graph.get("solves", 0) + solver.solves
        if path is None:
            return None
        dense = dense_of[id(path)]
        if dense is None:
            raise RuntimeError("tube: the clean ladder path has no executed joint path")
        return (ladder_verdict(path, k, theta % (2 * math.pi)), self.samples[path.samples], dense)

    def _polish(self, xy, verdict: Verdict, offsets: np.ndarray, dense: np.ndarray):
        """SLSQP over all waypoint offsets inside the tube on the verdict's branch
        (``TubePolish``); the result replaces the input only if it passes every check and
        is cheaper."""
        theta = verdict.rotation_rad
        eps_i, delta_i = self.tube_radii()
        if verdict.q is None:
            raise RuntimeError(f"tube: candidate {verdict} to polish has no joint path")
        Tw = self.waypoints.slice_frame_poses(xy, theta)
        axes = tilt_axes(Tw)  # the same for every step of the polish

        def flange_poses(x: np.ndarray) -> np.ndarray:
            return self._world(xy, theta, offset_poses(Tw, x, axes)) @ self.T_tip_flange

        polish = TubePolish(
            flange_poses, verdict.start_index, verdict.q[0], eps_i, delta_i, self.spec.dh
        )
        if not polish.free.any():
            return verdict, offsets, dense
        x = polish.run(offsets)
        candidate = self._checked(xy, verdict, x, polish.joints(x))
        if candidate is None or cost_key(candidate[0].cost) >= cost_key(verdict.cost):
            return verdict, offsets, dense
        return candidate

    def _checked(self, xy, verdict: Verdict, offsets, q):
        """(verdict, offsets, dense) if the path q (T, 6) through offsets passes every
        check (limits, speed, executed-path contacts), else None."""
        if q is None:
            return None
        q, fits = fit_joint_limits(q, self.spec.lower, self.spec.upper)
        speed = np.abs(np.diff(q, axis=0)) / np.diff(self.waypoints.t)[:, None]
        if not fits or (speed > self.spec.max_velocity).any():
            return None
        if (np.abs(np.diff(q, axis=0)) > self.tracker.max_joint_step).any():
            return None
        path = LadderPath(float(self.path_cost(q)), np.zeros(len(q), int), verdict.start_index, q)
        obstruction, dense = executed_obstruction(
            self, path, self._executed_poses(xy, verdict.rotation_rad, offsets)
        )
        if obstruction is not None:
            return None
        return replace(verdict, cost=path.cost, q=q), offsets, dense
