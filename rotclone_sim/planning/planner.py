"""The rotated-trajectory planner (the paper's Section 3).

For a slice at ``target_xy`` the task trajectory is turned by theta_k = 2 pi k / N about the
vertical axis through the slice centre. Each rotation's first pose gives up to 8
closed-form start configurations (IK branches); each start is tracked through every
waypoint and checked in this order: reach (an IK solution at every waypoint of the
rotation), joint limits, joint speed under the demo timing (a waypoint the tracker loses on
the way counts here), contacts along the executed path. The cost of a path is
``config.cost`` (default: joint path length [rad]); the plan is the cheapest feasible
candidate.

``Planner`` is also the interface every planner of ``planning.registry.PLANNERS``
implements: a class ``name`` (its registry key), a ``Settings`` class and the instance's
``settings`` (its own settings: none for the grid), and ``plan(target_xy) -> Plan``. The
others (refined, tube, freeyaw) subclass it and reuse its rigid-clone checks.

2 pi variants: on +-2 pi joints each branch has 2 pi-equivalent starts. They give the same
path shifted by 2 pi k per joint, with the same cost and contacts, so each branch is
tracked once and the variant kept is the one whose whole path fits the joint limits (the
one with the smallest |q0| when several do).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Collection
from dataclasses import asdict, dataclass, replace
from typing import Any, ClassVar

import mujoco
import numpy as np

from rotclone_sim.errors import ConfigError
from rotclone_sim.kinematics.tracking import ClosedFormTracker, MinkTracker, Tracker
from rotclone_sim.kinematics.ur5_ik_numba import ur5_ik_numba
from rotclone_sim.models.robots import get_robot
from rotclone_sim.motion.trajectory import TaskTrajectory
from rotclone_sim.planning.candidates import NumericCandidates, closed_form_candidates
from rotclone_sim.planning.collision import CollisionChecker
from rotclone_sim.planning.costs import CostContext, get_cost
from rotclone_sim.planning.plan import (
    Plan,
    RotationSummary,
    Verdict,
    best_rotation,
    cost_key,
    summarize_rotations,
)
from rotclone_sim.planning.planner_config import PlannerConfig
from rotclone_sim.planning.prechecks import Candidates, PreContact
from rotclone_sim.transforms import invert

ROTATION_BLOCK = 64
"""Rotations whose IK and tracking run as one array job. A block bounds the arrays of a long
plan (a 3600-rotation plan held them all at once: 966 MB) without costing speed: the
per-rotation contact checks, about 36 ms a rotation on this project's 2-core machine, are
most of a plan's time; the block's IK and tracking about 1 ms a rotation (measured on 720
rotations: 0.86 s before contacts, 25.8 s in all)."""


@dataclass(frozen=True)
class GridSettings:
    """The grid planner has no settings of its own (``PlannerConfig`` holds N)."""


class Planner:
    """Plans the cloned trajectory for slices on the table of a UR arm (``config.robot``,
    default the UR5): the grid planner, and the base class of the others.

    Args:
        trajectory: the task trajectory (slice frame); sparsified to planning waypoints.
        config: planner settings (default ``PlannerConfig()``).
        settings: the planner's own settings, a ``Settings`` (default: its defaults).
    """

    name: ClassVar[str] = "grid"
    """The planner's key in ``PLANNERS``."""
    Settings: ClassVar[type[Any]] = GridSettings
    """The class of the planner's own settings."""
    closed_form_only: ClassVar[bool] = False
    """Whether the planner is built on the 8 closed-form IK branches (it refuses an arm
    without them)."""

    def __init__(
        self,
        trajectory: TaskTrajectory,
        config: PlannerConfig | None = None,
        settings: Any = None,
    ):
        config = config or PlannerConfig()
        settings = self.Settings() if settings is None else settings
        if not isinstance(settings, self.Settings):
            raise ConfigError(
                f"planner {self.name}: settings {settings!r}; give a {self.Settings.__name__}"
            )
        self.settings = settings
        self.config = config
        self.spec = get_robot(config.robot)
        if self.closed_form_only and self.spec.dh is None:
            raise ConfigError(
                f"planner {self.name}: built on the 8 closed-form IK branches of a UR arm; "
                f"robot {self.spec.name} has no closed form; use planner grid"
            )
        self.trajectory = trajectory
        self.waypoints = trajectory.sparsified(config.max_step_m, math.radians(config.max_step_deg))
        self.checker = CollisionChecker(
            self.spec.name, (config.slice_diameter_m, config.slice_thickness_m)
        )
        model = self.checker.model
        self._qadr = np.array([model.jnt_qposadr[model.joint(n).id] for n in self.spec.joint_names])
        self.cost_context = CostContext(
            model, self._qadr, self.spec.max_velocity, model.actuator_forcerange[:, 1].copy()
        )
        self.cost = get_cost(config.cost)
        self.tracker: Tracker = (
            ClosedFormTracker(self.spec)
            if config.tracker == "closed-form"
            else MinkTracker(model, self.spec)
        )
        self.numeric: NumericCandidates | None = None
        """The numeric IK starts and mink tracking of an arm without a closed form (None
        for a UR arm)."""
        self.dense_tracker: ClosedFormTracker | MinkTracker
        """Tracks a plan's path at every sample (``dense_path``): closed-form for a UR arm,
        mink for an arm without a closed form."""
        if self.spec.dh is None:
            assert isinstance(self.tracker, MinkTracker)  # PlannerConfig: mink for such an arm
            self.numeric = NumericCandidates(model, self.spec, self.tracker)
            self.dense_tracker = MinkTracker(model, self.spec)
        else:
            self.dense_tracker = ClosedFormTracker(self.spec)
        self.waypoint_samples = np.searchsorted(trajectory.t, self.waypoints.t)
        self.T_tip_flange = invert(self.spec.T_flange_tip)
        self.thetas = 2 * np.pi * np.arange(config.rotations) / config.rotations
        self.rotation_progress: Callable[[int, int], None] | None = None
        """Called as ``(rotations done, rotations in all)`` after each block of rotations
        the grid evaluation finishes (``evaluate_thetas``); None: silent."""

    def set_place_target(self, place_xy: tuple[float, float]) -> None:
        """Plan the take's place part at ``place_xy`` (x, y) [m] on the table, turned about
        it as the pick is about the slice (``TaskTrajectory.with_place_target``; DemoError
        for a take without a place part)."""
        self.trajectory = self.trajectory.with_place_target(place_xy)
        self.waypoints = self.waypoints.with_place_target(place_xy)

    def world_tip_poses(
        self, target_xy: tuple[float, float], thetas: np.ndarray | None = None
    ) -> np.ndarray:
        """(N, T, 4, 4) tip poses for a slice at target_xy, one per rotation angle of
        ``thetas`` (N,) [rad] (default: the planner's theta_k = 2 pi k / N)."""
        center = np.array([target_xy[0], target_xy[1], self.config.slice_center_z])
        return self.waypoints.placed_each(center, self.thetas if thetas is None else thetas)

    def plan(self, target_xy: tuple[float, float]) -> Plan:
        """Every candidate fully checked; the cheapest feasible one is the plan."""
        verdicts = self.evaluate(target_xy, exhaustive=True)
        feasible = [v for v in verdicts if v.feasible]
        best = min(
            feasible,
            key=lambda v: (cost_key(v.cost), v.rotation_index, v.start_index),
            default=None,
        )
        xy = (float(target_xy[0]), float(target_xy[1]))
        config = asdict(self.config)
        if config["robot"] == "ur5":  # a UR5 plan's config as before arms were chosen
            del config["robot"]
        if best is None:
            return Plan(xy, self.waypoints.t, tuple(verdicts), None, None, config=config)
        path_t, path_q = self.dense_path(xy, best)
        assert best.q is not None
        return Plan(
            xy,
            self.waypoints.t,
            tuple(verdicts),
            best,
            self.tip_positions(best.q),
            path_t,
            path_q,
            config,
        )

    def best_per_rotation(self, target_xy: tuple[float, float]) -> list[RotationSummary]:
        """Per rotation, the cheapest feasible candidate, checking candidates cheapest first
        and stopping at the first feasible one (same results as ``plan``)."""
        return summarize_rotations(self.evaluate(target_xy, exhaustive=False))

    def dense_path(
        self, target_xy: tuple[float, float], verdict: Verdict
    ) -> tuple[np.ndarray, np.ndarray]:
        """The candidate's joint path at every sample of the task trajectory (not only the
        planning waypoints): closed-form tracking from the candidate's start, so it passes
        through the planned configurations (an arm without a closed form: mink tracking
        from the same start). Returns t (T,) [s], q (T, 6) [rad].

        Raises ConfigError if the path cannot be followed between two planning waypoints.
        """
        if verdict.q is None:
            raise ConfigError(f"plan: candidate {verdict} has no tracked path to execute")
        center = np.array([target_xy[0], target_xy[1], self.config.slice_center_z])
        W = self.trajectory.placed(center, verdict.rotation_rad)[None]
        result = self.dense_tracker.track_path(W[0], verdict.q[0])
        if result.failed_at[0, 0] >= 0:
            raise ConfigError(
                f"plan: the path of rotation {verdict.rotation_rad:.4f} rad is "
                f"lost at sample {result.failed_at[0, 0]} between waypoints; "
                "plan with smaller max_step_m / max_step_deg"
            )
        return self.trajectory.t, result.q[0, 0]

    def tip_positions(self, q: np.ndarray) -> np.ndarray:
        """(T, 3) world positions of site ``fork/tip`` along a path q (T, 6) (MuJoCo FK)."""
        model, data = self.checker.model, self.checker.data
        site = model.site("fork/tip").id
        out = np.empty((len(q), 3))
        for k, config in enumerate(q):
            data.qpos[self._qadr] = config
            mujoco.mj_kinematics(model, data)
            out[k] = data.site_xpos[site]
        return out

    def evaluate(self, target_xy: tuple[float, float], exhaustive: bool) -> list[Verdict]:
        """Verdicts of all rotation x branch candidates at theta_k = 2 pi k / N
        (``evaluate_thetas``)."""
        return self.evaluate_thetas(target_xy, self.thetas, exhaustive)

    def evaluate_thetas(
        self,
        target_xy: tuple[float, float],
        thetas: np.ndarray,
        exhaustive: bool,
        branches: Collection[int] | None = None,
    ) -> list[Verdict]:
        """Verdicts of all candidates at the rotation angles ``thetas`` (N,) [rad], any
        angles; ``rotation_index`` k indexes ``thetas``.

        With ``exhaustive=False`` the contact check of a rotation stops at its first
        feasible candidate in cost order; the cheaper ones were all checked and failed, so
        the rotation summaries equal the exhaustive ones. Unchecked candidates are omitted.
        With ``branches`` given, only those start branches are contact-checked; the other
        branches' candidates that passed every earlier check are omitted too.
        """
        xy = _finite_xy(target_xy)
        verdicts = []
        for rotation in self._pre_contact_rotations(xy, np.asarray(thetas, float)):
            verdicts += self._rotation_verdicts(xy, rotation, exhaustive, branches)
        verdicts.sort(key=lambda v: (v.rotation_index, v.start_index))
        return verdicts

    def cheapest(self, target_xy: tuple[float, float]) -> RotationSummary:
        """The cell's best rotation, ``best_rotation(best_per_rotation(target_xy))`` (the
        cheapest feasible candidate, else the furthest failure), with fewer contact checks:
        the candidates of every rotation in one cost order, a contact at a waypoint settling
        one at once (the waypoint of the last contact tried first), up to the first
        feasible one. If none is, the furthest failure is a contact (all rank alike) of the
        lowest rotation that has one, the cheapest there: the candidates fully checked in
        that order up to the first; only without one, every rotation as
        ``best_per_rotation`` checks it."""
        xy = _finite_xy(target_xy)
        tables = list(self._pre_contact_tables(xy, self.thetas))
        # (cost, rotation index, branch, table, the rotation's index in its table)
        pending = [(c, t.first_index + k, b, t, k) for t in tables for k, b, c in t.pending()]
        pending.sort(key=lambda p: (cost_key(p[0]), p[1], p[2]))
        hint = 0  # the waypoint of the last contact found: a likely one for the next
        for _, _, b, table, k in pending:
            q = table.path(k, b)
            if self.checker.collides(q[min(hint, len(q) - 1)]):
                continue  # infeasible; its reason is not needed unless none is feasible
            final = self.contact_verdict(xy, table.verdict(k, b), fail_fast=True)
            if final.feasible:
                return summarize_rotations([final])[0]
            if final.waypoint is not None and final.reason != "speed":
                hint = final.waypoint
        for _, _, b, table, k in sorted(pending, key=lambda p: (p[1], cost_key(p[0]), p[2])):
            final = self.contact_verdict(xy, table.verdict(k, b))
            if final.reason != "speed":  # a contact
                return summarize_rotations([final])[0]
        verdicts = [
            v
            for table in tables
            for rotation in table.rotations()
            for v in self._rotation_verdicts(xy, rotation, False, None)
        ]
        return best_rotation(summarize_rotations(verdicts))

    def _pre_contact_tables(self, xy: tuple[float, float], thetas: np.ndarray):
        """``pre_contact_table`` of ``thetas`` (N,) [rad] in blocks of ``ROTATION_BLOCK``,
        ``rotation_index`` indexing ``thetas``."""
        for first in range(0, len(thetas), ROTATION_BLOCK):
            yield self.pre_contact_table(xy, thetas[first : first + ROTATION_BLOCK], first)
            if self.rotation_progress is not None:
                self.rotation_progress(min(first + ROTATION_BLOCK, len(thetas)), len(thetas))

    def _pre_contact_rotations(self, xy: tuple[float, float], thetas: np.ndarray):
        """Each rotation's verdicts of ``_pre_contact_tables``."""
        for table in self._pre_contact_tables(xy, thetas):
            yield from table.rotations()

    def _rotation_verdicts(
        self,
        xy: tuple[float, float],
        rotation: list[Verdict],
        exhaustive: bool,
        branches: Collection[int] | None,
    ) -> list[Verdict]:
        """One rotation's final verdicts from its ``pre_contact`` ones: the pending
        candidates contact-checked in cost order (``evaluate_thetas``)."""
        verdicts = [v for v in rotation if v.reason != "pending"]
        pending = [
            v
            for v in rotation
            if v.reason == "pending" and (branches is None or v.start_index in branches)
        ]
        pending.sort(key=lambda v: (cost_key(v.cost), v.start_index))
        for v in pending:
            final = self.contact_verdict(xy, v)
            verdicts.append(final)
            if final.feasible and not exhaustive:
                break
        return verdicts

    def pre_contact(
        self, target_xy: tuple[float, float], thetas: np.ndarray
    ) -> list[list[Verdict]]:
        """Per rotation of ``thetas`` (N,) [rad], the 8 branches' verdicts of every check
        before contacts (reach, joint limits, speed); those that passed have reason
        'pending', their cost and their path (shifted into the limits). The slice of the
        contact checker is moved to ``target_xy``."""
        return self.pre_contact_table(target_xy, thetas).rotations()

    def pre_contact_table(
        self, target_xy: tuple[float, float], thetas: np.ndarray, first_index: int = 0
    ) -> PreContact:
        """``pre_contact``'s checks, their verdicts made on demand (``PreContact``), with
        ``rotation_index`` ``first_index`` + k for ``thetas[k]``."""
        xy = _finite_xy(target_xy)
        self.checker.set_slice_xy(xy)
        W = self.world_tip_poses(xy, thetas)  # (N, T, 4, 4)
        if self.numeric is not None:
            q, failed_at, failure, reachable = self.numeric.track(W)
        else:  # (N, T, 8, 6), (N, T, 8)
            q, failed_at, failure, reachable = closed_form_candidates(
                W, *self.tip_ik(W), self.tracker
            )
        return PreContact(
            Candidates(q, failed_at, failure, reachable, np.asarray(thetas, float)),
            self.spec,
            self.waypoints.t,
            self.path_cost,
            self.tracker.max_joint_step,
            first_index,
        )

    def tip_ik(self, W: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The planner's IK: every closed-form solution (..., 8, 6) [rad] (NaN where invalid)
        and its validity (..., 8) for fork-tip poses W (..., 4, 4) in the world, by the
        compiled kernel ``ur5_ik_numba`` (the numpy ``ur5_ik`` is its test oracle) with
        the arm's DH table."""
        return ur5_ik_numba(W, tool=self.T_tip_flange, dh=self.spec.dh)

    def path_cost(self, q: np.ndarray) -> np.ndarray:
        """The cost (``config.cost``) of paths q (..., T, 6) [rad] at the planning
        waypoints: (...)."""
        return self.cost(q, self.waypoints.t, self.cost_context)

    def contact_verdict(
        self, xy: tuple[float, float], v: Verdict, fail_fast: bool = False
    ) -> Verdict:
        """The final verdict of a 'pending' candidate of ``pre_contact`` (the checker's
        slice at ``xy``): contacts along the executed path, at the waypoints, then between
        them (README "Checks, in order", 4). A path the dense tracker loses between
        waypoints is a 'speed' failure: the arm cannot execute it continuously. With
        ``fail_fast`` a contact at a waypoint settles it at once (feasibility is the same;
        the reason may be that contact's rather than an earlier one between waypoints)."""
        assert v.q is not None  # pending candidates carry their path
        hit = self.checker.first_collision(v.q)
        upto = len(v.q) - 1 if hit is None else hit.waypoint
        if upto > 0 and not (fail_fast and hit is not None):
            try:
                _, dense = self.dense_path(xy, v)
            except ConfigError as error:
                return replace(v, reason="speed", waypoint=upto, detail=str(error))
            between = self.checker.first_collision_between(
                v.q[: upto + 1], dense, self.waypoint_samples[: upto + 1]
            )
            hit = between or hit
        if hit is None:
            return replace(v, feasible=True, reason="")
        return v.touching(hit.waypoint, hit.kind, hit.geoms)


def _finite_xy(target_xy) -> tuple[float, float]:
    """``target_xy`` as two floats; ConfigError unless both are finite."""
    xy = (float(target_xy[0]), float(target_xy[1]))
    if not all(math.isfinite(v) for v in xy):
        raise ConfigError(f"target_xy: {target_xy!r}; give finite x, y [m]")
    return xy
