"""One step of the skewer's arithmetic in one compiled call (``hold_step``), and the fork's
rigid motion over the step that it takes (``TineMotion``, from ``MotionTracker``).

``physics.skewer`` calls ``hold_step`` once a physics step: the tines' tips from the tip
frame, the trial springs against the grip and cut laws (``skewer_links.trial_step``), the
kept links' forces (``skewer_links.link_step``) where the laws drop none, and which tips the
fork drives along their tines (where channels may grow). One call instead of several keeps
the Python between MuJoCo's steps short. Lengths in metres, forces in newtons, world frame.
"""

from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np

from rotclone_sim.physics.skewer_links import link_step, place_velocities, trial_step


class TineMotion(NamedTuple):
    """The fork's rigid motion over the last step: a point fixed to it, now at ``x``, was
    at ``R_step^T (x - tip) + tip_before`` (rows: ``(x - tip) @ R_step + tip_before``)
    ``dt`` ago (dt 0: no step yet, at rest). Positions [m] (3,), R_step (3, 3), dt [s]."""

    tip: np.ndarray
    R_step: np.ndarray
    tip_before: np.ndarray
    dt: float

    def velocity(self, points: np.ndarray) -> np.ndarray:
        """(n, 3) velocities [m/s] of points (n, 3) fixed to the fork."""
        if self.dt <= 0.0:
            return np.zeros_like(points)
        return (points - ((points - self.tip) @ self.R_step + self.tip_before)) / self.dt


class MotionTracker:
    """The tip frame at the last step, and the fork's motion since (finite differences of
    the tip frame: the same for a fork on an arm or driven kinematically)."""

    def __init__(self) -> None:
        self._before: tuple[np.ndarray, np.ndarray, float] | None = None

    def step(self, tip: np.ndarray, R_tip: np.ndarray, time: float) -> TineMotion:
        """The motion from the last frame to the tip frame now, ``tip`` (3,) [m] (kept: not
        to be changed after) and ``R_tip`` (3, 3) (copied) at ``time`` [s]; at rest (dt 0)
        on the first call or where time did not advance."""
        before, self._before = self._before, (tip, R_tip.copy(), time)
        if before is None or time <= before[2]:
            return TineMotion(tip, np.eye(3), tip, 0.0)
        tip0, R0, t0 = before
        return TineMotion(tip, R_tip @ R0.T, tip0, time - t0)


class HoldStep(NamedTuple):
    """What ``hold_step`` returns, by name (its docstring gives each)."""

    tips: np.ndarray
    driven: np.ndarray
    dropped: int
    lo: np.ndarray
    hi: np.ndarray
    r_along: np.ndarray
    r_across: np.ndarray
    across_per_m: np.ndarray
    slipped: np.ndarray
    torn: np.ndarray
    force: np.ndarray
    node_force: np.ndarray
    applied: np.ndarray
    fork_applied: np.ndarray
    rate: np.ndarray
    damping: np.ndarray


@numba.njit(cache=True, error_model="numpy")
def hold_step(
    tip, R_tip, tine_x, nodes, idx, w, tine, anchor, k, stiffness, grip_per_length,
    cut_per_length, length, tine_length, node_damping_force, fork_com, node_mass, ratio,
    node_vel, R_step, tip_before, dt, drive_speed,
):  # fmt: skip
    """One step of the skewer's arithmetic in one call (``Skewer.step_update``): the tines'
    tips, ``trial_step``, ``link_step`` where the laws drop no link (the caller drops them
    and calls ``link_step`` itself where they do), and which tips the fork drives forward
    along their tines faster than ``drive_speed`` [m/s] (where channels may grow).

    Args:
        tip, R_tip: (3,), (3, 3) the tip frame; tine_x: (4,) the tines' offsets along its
            x [m]; grip_per_length, cut_per_length: the laws' caps per metre of channel
            [N/m]; R_step, tip_before, dt: the fork's last step (``TineMotion``). The rest
            as ``trial_step`` and ``link_step`` take them.

    Returns:
        tips (4, 3); driven (4,) bool; the number of links dropped; ``trial_step``'s lo,
        hi, r_along, r_across, across_per_m, slipped, torn; and ``link_step``'s force,
        node_force, node_applied, fork_applied, rate, damping (empty where links are
        dropped or there are none).
    """
    tips = np.empty((len(tine_x), 3))
    for i in range(len(tine_x)):
        for a in range(3):
            tips[i, a] = tip[a] + tine_x[i] * R_tip[a, 0]
    grip = grip_per_length * length
    lo, hi, r_along, r_across, across_per_m, slipped, torn, dropped = trial_step(
        nodes, idx, w, tips, tine, anchor, R_tip, k, stiffness, grip, node_damping_force,
        length, tine_length, cut_per_length,
    )  # fmt: skip
    force, node_force, applied = np.empty((0, 3)), np.empty((0, 3)), np.empty((0, 3))
    fork_applied, rate, damping = np.empty(0), np.empty(0), np.empty((0, 3))
    if len(tine) and not dropped:
        force, node_force, applied, fork_applied, rate, damping = link_step(
            r_along, r_across, k, idx, w, tips, tine, anchor, R_tip, lo, hi,
            cut_per_length * length, fork_com, grip, stiffness, node_mass, ratio, node_vel,
            nodes, tip, R_step, tip_before, dt,
        )  # fmt: skip
    at_tips = np.zeros((len(tine_x), 3))
    v_tips = place_velocities(tips, np.arange(len(tine_x)), at_tips, R_tip, tip, R_step,
                              tip_before, dt)  # fmt: skip
    driven = np.empty(len(tine_x), np.bool_)
    for i in range(len(tine_x)):
        speed = 0.0
        for a in range(3):
            speed += v_tips[i, a] * R_tip[a, 2]
        driven[i] = speed > drive_speed
    return (
        tips, driven, dropped, lo, hi, r_along, r_across, across_per_m, slipped, torn, force,
        node_force, applied, fork_applied, rate, damping,
    )  # fmt: skip
