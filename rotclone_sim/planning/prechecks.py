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


def pre_contact_verdicts(
    c: Candidates,
    spec: RobotSpec,
    t: np.ndarray,
    path_cost: Callable[[np.ndarray], np.ndarray],
    max_joint_step: float,
) -> list[list[Verdict]]:
    """Reach, joint-limit and speed verdicts of all (N, S) candidates, vectorized.

    Args:
        c: the candidates.
        spec: the arm (limits, speed limits, joint names).
        t: (T,) waypoint times [s].
        path_cost: costs of paths (..., T, 6) [rad]: (...).
        max_joint_step: the tracker's jump limit [rad] (named in a 'jump' failure).

    Returns:
        Per rotation, the S verdicts; candidates that pass get reason 'pending' (contacts
        still to check), with the path shifted by 2 pi per joint into the limits.
    """
    shifted, fits = fit_joint_limits(c.q, spec.lower, spec.upper)
    cost = path_cost(np.where(fits[..., None, None], shifted, c.q))
    speed = np.abs(np.diff(shifted, axis=-2)) / np.diff(t)[:, None]
    over = speed > spec.max_velocity  # (N, 8, T-1, 6)
    first_over = np.argmax(over.reshape(*over.shape[:2], -1), axis=-1)
    # Plain Python lists: the loop below reads one element at a time.
    failed_l, failure_l, fits_l = c.failed_at.tolist(), c.failure.tolist(), fits.tolist()
    over_l, cost_l = np.asarray(over.any(axis=(-1, -2))).tolist(), cost.tolist()
    names = spec.joint_names
    out = []
    for k, theta in enumerate(c.thetas.tolist()):
        row = []
        for b in range(c.q.shape[1]):
            failed = partial(Verdict.failed, rotation_index=k, rotation_rad=theta, start_index=b)
            i = failed_l[k][b]
            if i >= 0 and failure_l[k][b] == "jump":
                why = (
                    f"waypoint {i} not reached continuously: a joint step above "
                    f"{max_joint_step} rad or a singularity on the way"
                )
                row.append(failed("speed", i, why))
            elif i > 0 and failure_l[k][b] == "limit":  # numeric tracking, within the limits
                last = c.q[k, b, i - 1]
                near = int(np.argmin(np.minimum(last - spec.lower, spec.upper - last)))
                why = (
                    f"{names[near]} meets its limit on the way to waypoint {i} (the pose has "
                    "other IK solutions)"
                )
                row.append(failed("joint_limit", i, why))
            elif i > 0 and c.reachable[k] and failure_l[k][b] == "unreachable":
                why = f"waypoint {i} has no IK solution (none found numerically)"
                row.append(failed("unreachable", i, why))
            elif i >= 0 and c.reachable[k]:
                row.append(failed("unreachable", 0, f"branch {b} has no IK solution at the start"))
            elif i >= 0:
                row.append(failed("unreachable", i, f"waypoint {i} has no IK solution"))
            elif not fits_l[k][b]:
                out_of = (c.q[k, b] < spec.lower) | (c.q[k, b] > spec.upper)
                wp, j = np.unravel_index(np.argmax(out_of), out_of.shape)
                why = f"{names[j]} cannot stay within its limits (no 2 pi shift fits)"
                row.append(failed("joint_limit", int(wp), why, cost_l[k][b], c.q[k, b]))
            elif over_l[k][b]:
                wp, j = np.unravel_index(first_over[k, b], over.shape[2:])
                why = (
                    f"{names[j]} at {speed[k, b, wp, j]:.3g} rad/s > "
                    f"{spec.max_velocity[j]:.3g} into waypoint {wp + 1}"
                )
                row.append(failed("speed", int(wp) + 1, why, cost_l[k][b], shifted[k, b]))
            else:
                row.append(failed("pending", None, "", cost_l[k][b], shifted[k, b]))
        out.append(row)
    return out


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
