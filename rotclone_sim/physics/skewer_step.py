"""One step of the skewer's arithmetic in one compiled call (``hold_step``), the fork's
rigid motion over the step that it takes (``TineMotion``, from ``MotionTracker``), and the
changes of a channel that a step reports (``SkewerEvent``).

``physics.skewer`` calls ``hold_step`` once a physics step: the tines' tips from the tip
frame, the trial springs against the grip and cut laws (``skewer_links.trial_step``), the
kept links' forces (``skewer_links.link_step``) where the laws drop none, and which tips the
fork drives along their tines (where channels may grow). One call instead of several keeps
the Python between MuJoCo's steps short. Lengths in metres, forces in newtons, world frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, NamedTuple

import numba
import numpy as np

from rotclone_sim.physics.skewer_links import link_step, place_velocities, trial_step
from rotclone_sim.physics.slice_material import point_mean

EventKind = Literal["capture", "slip", "tear"]


@dataclass(frozen=True)
class SkewerEvent:
    """One change of a channel.

    Attributes:
        time: simulation time [s].
        kind: ``capture`` (channel points added), ``slip`` (points slid past the tip) or
            ``tear`` (points the tine cut through: the across load beat ``G_c`` per metre).
        tine: the tine (0..3).
        length: channel length it concerns [m].
        force: the largest across force per metre among the cut points [N/m]; 0 otherwise.
    """

    time: float
    kind: EventKind
    tine: int
    length: float
    force: float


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
    """The tip frame at the last step, for the fork's motion over the next (finite
    differences of the tip frame: the same for a fork on an arm or driven kinematically).
    ``hold_step`` reads the last frame (``before``: tip (3,) [m], R_tip (3, 3)) and writes
    the frame now into ``now``; ``advance`` then makes it the last."""

    def __init__(self) -> None:
        self.before = (np.zeros(3), np.zeros((3, 3)))
        self.now = (np.zeros(3), np.zeros((3, 3)))
        self._time: float | None = None

    def dt(self, time: float) -> float:
        """Time [s] from the last frame to ``time``; 0 (at rest) before the first frame or
        where time did not advance."""
        return 0.0 if self._time is None or time <= self._time else time - self._time

    def advance(self, time: float) -> None:
        """The frame written into ``now`` at ``time`` [s] becomes the last one."""
        self.before, self.now, self._time = self.now, self.before, time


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
    R_step: np.ndarray


@numba.njit(cache=True, error_model="numpy")
def hold_step(
    tip, R_tip, tine_x, nodes, idx, w, tine, anchor, k, stiffness, grip_per_length,
    cut_per_length, length, tine_length, node_damping_force, fork_com, node_mass, ratio,
    grid_vel, R_grid, tip_before, R_before, dt, tip_now, R_now, drive_speed,
):  # fmt: skip
    """One step of the skewer's arithmetic in one call (``Skewer.step_update``): the tines'
    tips, ``trial_step``, ``link_step`` where the laws drop no link (the caller drops them
    and calls ``link_step`` itself where they do), and which tips the fork drives forward
    along their tines faster than ``drive_speed`` [m/s] (where channels may grow).

    Args:
        tip, R_tip: (3,), (3, 3) the tip frame; tine_x: (4,) the tines' offsets along its
            x [m]; grip_per_length, cut_per_length: the laws' caps per metre of channel
            [N/m]; grid_vel: (N, 3) the nodes' velocities along the grid's axes [m/s],
            R_grid (3, 3) those axes in the world; tip_before, R_before: the tip frame
            ``dt`` [s] ago (``MotionTracker.before``; dt 0: at rest), and tip_now, R_now
            (3,), (3, 3) where this frame is written (``MotionTracker.now``). The rest as
            ``trial_step`` and ``link_step`` take them.

    Returns:
        tips (4, 3); driven (4,) bool; the number of links dropped; ``trial_step``'s lo,
        hi, r_along, r_across, across_per_m, slipped, torn; ``link_step``'s force,
        node_force, node_applied, fork_applied, rate, damping (empty where links are
        dropped or there are none); and R_step (3, 3), the fork's turn over the step
        (``TineMotion``).
    """
    R_step = np.dot(R_tip, R_before.T) if dt > 0.0 else np.eye(3)  # BLAS, as numpy's @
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
        node_vel = np.dot(grid_vel, R_grid.T)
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
    tip_now[:] = tip
    R_now[:] = R_tip
    return (
        tips, driven, dropped, lo, hi, r_along, r_across, across_per_m, slipped, torn, force,
        node_force, applied, fork_applied, rate, damping, R_step,
    )  # fmt: skip


@numba.njit(cache=True, error_model="numpy")
def centre_distance(point, points):
    """Distance [m] of ``point`` (3,) from the mean of ``points`` (n, 3)."""
    offset = point - point_mean(points)
    return math.sqrt(offset[0] ** 2 + offset[1] ** 2 + offset[2] ** 2)
