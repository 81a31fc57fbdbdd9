"""The checks before contacts, for every candidate at once: reach, joint limits (with the
2 pi shift that fits them) and joint speed, each failure with the waypoint and a reason.

A candidate that passes them all is 'pending': its cost and its shifted path are known,
and only the contact check (``Planner.contact_verdict``) is left.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import partial

import numpy as np

from rotclone_sim.models.robots import RobotSpec
from rotclone_sim.planning.plan import Verdict


@dataclass(frozen=True)
class Candidates:
    """The tracked candidates of N rotations x S starts (the 8 closed-form branches of a UR
    arm; an arm without a closed form: its numeric starts, NaN-padded).

    Attributes:
        q: (N, S, T, 6) tracked paths [rad] (NaN where not tracked).
        failed_at: (N, S) first waypoint lost, -1 where tracked to the end.
        failure: (N, S) 'unreachable' or 'jump' where lost ('limit' too for an arm without
            a closed form: its branch met a joint limit, ``Planner._track_numeric``).
        reachable: (N,) every waypoint of the rotation has an IK solution (an arm without
            a closed form: its first waypoint has a numeric start; a later waypoint that
            tracking does not reach is 'unreachable' at that waypoint).
        thetas: (N,) the rotations [rad].
    """

    q: np.ndarray
    failed_at: np.ndarray
    failure: np.ndarray
    reachable: np.ndarray
    thetas: np.ndarray


class PreContact:
    """Reach, joint-limit and speed checks of all (N, S) candidates, vectorized; a
    candidate's ``Verdict`` is made when asked for (``verdict``), so a caller that needs
    only the pending ones (``pending``) builds no other (building all 128 of a 16-rotation
    cell took 0.45 of the checks' 1.28 ms, measured).

    Args:
        c: the candidates.
        spec: the arm (limits, speed limits, joint names).
        t: (T,) waypoint times [s].
        path_cost: costs of paths (..., T, 6) [rad]: (...).
        max_joint_step: the tracker's jump limit [rad] (named in a 'jump' failure).
        first_index: the ``rotation_index`` of rotation 0.

    A candidate that passes gets reason 'pending' (contacts still to check), with its path
    shifted by 2 pi per joint into the limits (``path``) and its cost.
    """

    def __init__(
        self,
        c: Candidates,
        spec: RobotSpec,
        t: np.ndarray,
        path_cost: Callable[[np.ndarray], np.ndarray],
        max_joint_step: float,
        first_index: int = 0,
    ):
        self.c, self.spec = c, spec
        self.max_joint_step, self.first_index = max_joint_step, first_index
        # The limits, cost and speed of the M tracked paths only (a third of a sweep's,
        # measured): ``where`` (M, 2) their k, b; ``row`` (N, S) their index (-1: none).
        tracked = c.failed_at < 0
        self.where = np.argwhere(tracked)  # (M, 2): k, b
        self.row = np.full(tracked.shape, -1)
        self.row[tracked] = np.arange(len(self.where))
        q = c.q[tracked]  # (M, T, 6)
        self.shifted, fits = fit_joint_limits(q, spec.lower, spec.upper)
        self.cost = path_cost(np.where(fits[:, None, None], self.shifted, q))  # (M,)
        self.speed = np.abs(np.diff(self.shifted, axis=-2)) / np.diff(t)[:, None]
        over = self.speed > spec.max_velocity  # (M, T-1, 6)
        self.first_over = np.argmax(over.reshape(len(q), over.shape[1] * over.shape[2]), axis=-1)
        self.fits, self.over = fits, np.asarray(over.any(axis=(-1, -2)))
        # Plain Python lists: ``verdict`` reads one element at a time.
        self._failed, self._failure = c.failed_at.tolist(), c.failure.tolist()

    def pending(self) -> list[tuple[int, int, float]]:
        """(k, b, cost) of the candidates that passed every check (reason 'pending')."""
        passed = np.flatnonzero(self.fits & ~self.over)
        k, b = self.where[passed].T
        return list(zip(k.tolist(), b.tolist(), self.cost[passed].tolist(), strict=True))

    def path(self, k: int, b: int) -> np.ndarray:
        """(T, 6) the tracked path [rad] of rotation k, start b, shifted into the limits."""
        return self.shifted[self.row[k, b]]

    def rotations(self) -> list[list[Verdict]]:
        """Per rotation, the S verdicts."""
        N, S = self.c.q.shape[:2]
        return [[self.verdict(k, b) for b in range(S)] for k in range(N)]

    def verdict(self, k: int, b: int) -> Verdict:
        """The verdict of rotation k, start b: the first check it fails, else 'pending'."""
        c, names, spec = self.c, self.spec.joint_names, self.spec
        failed = partial(
            Verdict.failed,
            rotation_index=k + self.first_index,
            rotation_rad=float(c.thetas[k]),
            start_index=b,
        )
        i, failure = self._failed[k][b], self._failure[k][b]
        if i >= 0 and failure == "jump":
            why = (
                f"waypoint {i} not reached continuously: a joint step above "
                f"{self.max_joint_step} rad or a singularity on the way"
            )
            return failed("speed", i, why)
        if i > 0 and failure == "limit":  # numeric tracking, within the limits
            last = c.q[k, b, i - 1]
            near = int(np.argmin(np.minimum(last - spec.lower, spec.upper - last)))
            why = (
                f"{names[near]} meets its limit on the way to waypoint {i} (the pose has "
                "other IK solutions)"
            )
            return failed("joint_limit", i, why)
        if i > 0 and c.reachable[k] and failure == "unreachable":
            return failed(
                "unreachable", i, f"waypoint {i} has no IK solution (none found numerically)"
            )
        if i >= 0 and c.reachable[k]:
            return failed("unreachable", 0, f"branch {b} has no IK solution at the start")
        if i >= 0:
            return failed("unreachable", i, f"waypoint {i} has no IK solution")
        m = int(self.row[k, b])
        cost = float(self.cost[m])
        if not self.fits[m]:
            out_of = (c.q[k, b] < spec.lower) | (c.q[k, b] > spec.upper)
            wp, j = np.unravel_index(np.argmax(out_of), out_of.shape)
            why = f"{names[j]} cannot stay within its limits (no 2 pi shift fits)"
            return failed("joint_limit", int(wp), why, cost, c.q[k, b])
        if self.over[m]:
            wp, j = np.unravel_index(self.first_over[m], self.speed.shape[1:])
            why = (
                f"{names[j]} at {self.speed[m, wp, j]:.3g} rad/s > "
                f"{spec.max_velocity[j]:.3g} into waypoint {wp + 1}"
            )
            return failed("speed", int(wp) + 1, why, cost, self.shifted[m])
        return failed("pending", None, "", cost, self.shifted[m])


def fit_joint_limits(
    q: np.ndarray, lower: np.ndarray, upper: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Shift each joint of each path by the 2 pi k that keeps it inside [lower, upper].

    Args:
        q: (..., T, 6) paths [rad] (NaN paths never fit).
        lower, upper: (6,) limits [rad].
    Returns:
        shifted: (..., T, 6), using per joint the fitting k with the smallest |q0 + 2 pi k|.
        fits: (...) bool, whether every joint has a fitting k.
    """
    k = np.arange(-2, 3) * 2 * np.pi  # (5,)
    low, high = _range_over_waypoints(q)
    with np.errstate(invalid="ignore"):
        lo = low[..., None] + k >= lower[:, None]
        hi = high[..., None] + k <= upper[:, None]
    ok = lo & hi  # (..., 6, 5)
    score = np.where(ok, np.abs(q[..., 0, :, None] + k), np.inf)
    shift = k[np.argmin(score, axis=-1)]  # (..., 6)
    return q + shift[..., None, :], ok.any(axis=-1).all(axis=-1)


def _range_over_waypoints(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The least and greatest angle (..., 6) [rad] of paths q (..., T, 6) over their T
    waypoints (NaN where a path has one), as ``q.min(axis=-2)``, ``q.max(axis=-2)``: one
    waypoint at a time, because numpy's reduction over that strided axis is about 4x
    slower (0.50 against 0.13 ms on a cell's (16, 8, 48, 6) paths, measured)."""
    low, high = q[..., 0, :].copy(), q[..., 0, :].copy()
    for row in np.moveaxis(q, -2, 0)[1:]:
        np.minimum(low, row, out=low)
        np.maximum(high, row, out=high)
    return low, high
