"""Continuous IK: follow a tip trajectory from given start configurations.

One protocol, two trackers. ``track`` takes a batch of R trajectories of the fork tip
``T_world_tip`` (R, T, 4, 4) and S starts per trajectory (R, S, 6) [rad] (NaN rows: no
start) and returns a ``TrackResult``. A waypoint that is not reached ends the path with
``failure='unreachable'``; a joint step above ``max_joint_step`` between two waypoints ends
it with ``failure='jump'`` (a branch switch or a singularity). Nothing is skipped.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import mujoco
import numpy as np

from rotclone_sim.errors import ConfigError
from rotclone_sim.kinematics.branch_walk_numba import JUMP, UNREACHABLE, walk
from rotclone_sim.kinematics.ur5_ik_numba import ur5_ik_numba
from rotclone_sim.models.robots import UR5, RobotSpec
from rotclone_sim.transforms import invert, rotation_angle_between

MAX_JOINT_STEP = 0.5
"""Largest joint change [rad] allowed between consecutive waypoints."""


@dataclass(frozen=True)
class TrackResult:
    """Tracked joint paths.

    Attributes:
        q: (R, S, T, n) joint angles [rad] (n: the arm's joints, 6 but the Panda's 7);
            after a failure the last reached row repeats.
        failed_at: (R, S) index of the first waypoint not reached, -1 if all were.
        failure: (R, S) '' | 'unreachable' | 'jump'.
    """

    q: np.ndarray
    failed_at: np.ndarray
    failure: np.ndarray


class Tracker(Protocol):
    name: str
    max_joint_step: float

    def track(self, T_world_tip: np.ndarray, starts: np.ndarray) -> TrackResult: ...


class ClosedFormTracker:
    """At each waypoint, the closed-form UR5 solution (2 pi-unwrapped) nearest the previous
    configuration (the compiled kernel ``ur5_ik_numba``). Vectorized over trajectories and
    starts.

    Args:
        spec: the arm: a UR arm (``spec.dh``, its closed form).
        max_joint_step: see ``MAX_JOINT_STEP``.
    """

    name = "closed-form"

    def __init__(self, spec: RobotSpec = UR5, max_joint_step: float = MAX_JOINT_STEP):
        if spec.dh is None:
            raise ConfigError(f"robot: {spec.name} has no closed-form IK; use a UR arm")
        self.T_tip_flange = invert(spec.T_flange_tip)
        self.dh = spec.dh
        self.max_joint_step = max_joint_step

    def track(self, T_world_tip: np.ndarray, starts: np.ndarray) -> TrackResult:
        solutions, valid = ur5_ik_numba(T_world_tip, tool=self.T_tip_flange, dh=self.dh)
        return self.track_solutions(solutions, valid, starts)

    def track_path(self, T_world_tip: np.ndarray, start: np.ndarray) -> TrackResult:
        """``track`` of one trajectory (T, 4, 4) from one start (6,) [rad]."""
        return self.track(T_world_tip[None], start[None, None])

    def track_solutions(
        self, solutions: np.ndarray, valid: np.ndarray, starts: np.ndarray
    ) -> TrackResult:
        """Walk precomputed IK solutions (R, T, 8, 6), valid (R, T, 8) from starts (R, S, 6)
        (the compiled ``branch_walk_numba.walk``; ``walk_reference`` is its oracle)."""
        R, T = solutions.shape[:2]
        S = starts.shape[1]
        q = np.empty((R * S, T, 6))
        failed_at = np.empty(R * S, dtype=np.int64)
        code = np.empty(R * S, dtype=np.int64)
        walk(
            np.ascontiguousarray(solutions, dtype=float),
            np.ascontiguousarray(valid, dtype=bool),
            np.repeat(np.arange(R), S),
            np.ascontiguousarray(starts.reshape(R * S, 6), dtype=float),
            float(self.max_joint_step),
            q,
            failed_at,
            code,
        )
        return _result(q.reshape(R, S, T, 6), failed_at.reshape(R, S), code.reshape(R, S))


def walk_reference(
    solutions: np.ndarray, valid: np.ndarray, starts: np.ndarray, max_joint_step: float
) -> TrackResult:
    """``ClosedFormTracker.track_solutions`` in numpy, all live paths one waypoint at a
    time: the reference the tests hold the compiled walk to. Solutions (R, T, 8, 6),
    valid (R, T, 8), starts (R, S, 6) [rad]."""
    R, T = solutions.shape[:2]
    S = starts.shape[1]
    q = np.empty((R * S, T, 6))
    q[:, 0] = starts.reshape(R * S, 6)
    row = np.repeat(np.arange(R), S)  # trajectory of each path
    failed_at = np.where(np.isnan(q[:, 0]).any(-1), 0, -1)
    code = np.where(failed_at == 0, UNREACHABLE, 0)
    two_pi = 2 * np.pi
    alive = np.flatnonzero(failed_at < 0)
    for t in range(1, T):
        if not alive.size:
            break
        prev = q[alive, t - 1]  # (A, 6)
        cand = solutions[row[alive], t]  # (A, 8, 6)
        cand = cand + two_pi * np.round((prev[:, None] - cand) / two_pi)
        d2 = np.square(cand - prev[:, None]).sum(-1)  # (A, 8)
        d2 = np.where(valid[row[alive], t], d2, np.inf)
        best = np.argmin(d2, axis=-1)
        pick = np.arange(len(alive))
        chosen = cand[pick, best]
        lost = ~np.isfinite(d2[pick, best])
        jumped = ~lost & (np.abs(chosen - prev).max(-1) > max_joint_step)
        ok = ~(lost | jumped)
        q[alive[ok], t] = chosen[ok]
        dead = alive[~ok]
        failed_at[dead] = t
        code[dead] = np.where(lost[~ok], UNREACHABLE, JUMP)
        alive = alive[ok]
    for p in np.flatnonzero(failed_at > 0):  # the last reached row repeats
        q[p, failed_at[p] :] = q[p, failed_at[p] - 1]
    q[failed_at == 0] = q[failed_at == 0, :1]
    return _result(q.reshape(R, S, T, 6), failed_at.reshape(R, S), code.reshape(R, S))


def _result(q: np.ndarray, failed_at: np.ndarray, code: np.ndarray) -> TrackResult:
    """The ``TrackResult`` of a walk's q (R, S, T, 6), failed_at (R, S) and codes (R, S)."""
    return TrackResult(q, failed_at, np.array(["", "unreachable", "jump"], dtype="<U11")[code])


class MinkTracker:
    """mink differential IK on the arm model: a FrameTask on the fork tip site, joint
    limits, iterated at each waypoint until converged, then checked against tolerances.

    Args:
        model: a compiled scene holding the arm and the site ``fork/tip`` (e.g. the
            planning model of ``rotclone_sim.planning.collision``).
        spec: the arm.
        pos_tol, rot_tol: a waypoint counts as reached within these [m], [rad]. The
            defaults (1 um, 1e-5 rad) are tighter than 0.1 mm / 0.01 rad on purpose: with
            loose tolerances mink "reaches" poses just outside the workspace or across a
            singularity, which no exact joint path does.
        max_iterations: IK iterations per waypoint.
    """

    name = "mink"

    def __init__(
        self,
        model: mujoco.MjModel,
        spec: RobotSpec = UR5,
        pos_tol: float = 1e-6,
        rot_tol: float = 1e-5,
        max_iterations: int = 50,
        max_joint_step: float = MAX_JOINT_STEP,
    ):
        import mink

        self._mink = mink
        self.model = model
        self.configuration = mink.Configuration(model)
        self.task = mink.FrameTask(
            "fork/tip", "site", position_cost=1.0, orientation_cost=1.0, lm_damping=1e-6
        )
        self.limits = [mink.ConfigurationLimit(model)]
        self._qadr = np.array([model.jnt_qposadr[model.joint(n).id] for n in spec.joint_names])
        self._site = model.site("fork/tip").id
        self.pos_tol, self.rot_tol = pos_tol, rot_tol
        self.max_iterations = max_iterations
        self.max_joint_step = max_joint_step

    def _tip_error(self, target: np.ndarray) -> tuple[float, float]:
        data = self.configuration.data
        pos = float(np.linalg.norm(data.site_xpos[self._site] - target[:3, 3]))
        rot = float(
            rotation_angle_between(data.site_xmat[self._site].reshape(3, 3), target[:3, :3])
        )
        return pos, rot

    def _reach(self, target: np.ndarray) -> bool:
        """Iterate IK towards one waypoint; True when within tolerance."""
        mink = self._mink
        self.task.set_target(mink.SE3.from_matrix(target))
        for _ in range(self.max_iterations):
            pos, rot = self._tip_error(target)
            if pos < 1e-8 and rot < 1e-7:
                break
            velocity = mink.solve_ik(
                self.configuration, [self.task], 1.0, "daqp", damping=1e-9, limits=self.limits
            )
            self.configuration.integrate_inplace(velocity, 1.0)
        pos, rot = self._tip_error(target)
        return pos < self.pos_tol and rot < self.rot_tol

    def track(self, T_world_tip: np.ndarray, starts: np.ndarray) -> TrackResult:
        R, T = T_world_tip.shape[:2]
        S = starts.shape[1]
        q = np.empty((R, S, T, len(self._qadr)))
        failed_at = np.full((R, S), -1)
        failure = np.full((R, S), "", dtype="<U11")
        full = np.zeros(self.model.nq)
        for r in range(R):
            for s in range(S):
                q[r, s, :] = starts[r, s]
                if np.isnan(starts[r, s]).any():
                    failed_at[r, s], failure[r, s] = 0, "unreachable"
                    continue
                full[self._qadr] = starts[r, s]
                self.configuration.update(full)
                for t in range(1, T):
                    reached = self._reach(T_world_tip[r, t])
                    qt = self.configuration.q[self._qadr]
                    if not reached or np.abs(qt - q[r, s, t - 1]).max() > self.max_joint_step:
                        failed_at[r, s] = t
                        failure[r, s] = "unreachable" if not reached else "jump"
                        break
                    q[r, s, t:] = qt
        return TrackResult(q, failed_at, failure)

    def track_path(self, T_world_tip: np.ndarray, start: np.ndarray) -> TrackResult:
        """``track`` of one trajectory (T, 4, 4) from one start (6,) [rad]."""
        return self.track(T_world_tip[None], np.asarray(start)[None, None])


TRACKERS: dict[str, type[ClosedFormTracker] | type[MinkTracker]] = {
    "closed-form": ClosedFormTracker,
    "mink": MinkTracker,
}
"""Continuous-IK trackers by name: ``--tracker`` choices. ``closed-form`` follows the
start's IK branch waypoint by waypoint; ``mink`` runs differential IK on the MuJoCo model."""
