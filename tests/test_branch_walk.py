"""The compiled walk of the closed-form tracker against its numpy reference
(``tracking.walk_reference``): the same paths to the bit, failures and waypoints, on the
planner's own rotations and on made-up solution sets with every kind of loss."""

from __future__ import annotations

import numpy as np
import pytest

from rotclone_sim.kinematics.tracking import ClosedFormTracker, walk_reference

CELLS = [(0.45, 0.10), (-0.35, 0.0), (0.6, 0.325), (0.05, -0.1), (0.0, 0.8)]
"""Cells with feasible plans, contacts, late unreachable waypoints and speed failures."""


def _same(a, b) -> None:
    np.testing.assert_array_equal(a.q, b.q)  # NaN where NaN, else bit-equal
    np.testing.assert_array_equal(a.failed_at, b.failed_at)
    np.testing.assert_array_equal(a.failure, b.failure)


@pytest.mark.parametrize("xy", CELLS)
def test_the_planners_rotations_walk_the_same(planner16, xy):
    W = planner16.world_tip_poses(xy)  # (16, T, 4, 4)
    solutions, valid = planner16.tip_ik(W)
    starts = solutions[:, 0]  # NaN rows where a branch has no start
    tracker = ClosedFormTracker(planner16.spec)
    walked = tracker.track_solutions(solutions, valid, starts)
    _same(walked, walk_reference(solutions, valid, starts, tracker.max_joint_step))


def test_every_kind_of_loss_walks_the_same():
    rng = np.random.default_rng(7)
    R, T = 40, 30
    # smooth branches with 2 pi wraps, some waypoints invalid, some big steps
    base = np.cumsum(rng.normal(0, 0.08, (R, T, 8, 6)), axis=1) + rng.uniform(-3, 3, (R, 1, 8, 6))
    solutions = (base + np.pi) % (2 * np.pi) - np.pi
    valid = rng.random((R, T, 8)) > 0.15
    valid[R // 2 :] = True  # half the trajectories valid throughout
    valid[3, 10] = False  # a waypoint with no solution at all
    solutions[5, 12:, :, 2] += 0.9  # a jump on every branch
    solutions = np.where(valid[..., None], solutions, np.nan)
    starts = solutions[:, 0].copy()
    starts[7, 2, 4] = np.nan  # a start with a NaN joint
    for max_step in (0.5, 0.2):
        walked = ClosedFormTracker(max_joint_step=max_step).track_solutions(
            solutions, valid, starts
        )
        reference = walk_reference(solutions, valid, starts, max_step)
        _same(walked, reference)
        assert {"", "unreachable", "jump"} <= set(reference.failure.ravel())  # all kinds met


def test_a_dense_path_is_the_walk_of_its_samples(planner16):
    """``track_path`` (one trajectory, one start) is the batch walk's row."""
    xy = (0.45, 0.10)
    W = planner16.world_tip_poses(xy)
    solutions, valid = planner16.tip_ik(W)
    k, b = np.argwhere(valid[:, 0])[0]
    one = planner16.dense_tracker.track_path(W[k], solutions[k, 0, b])
    batch = walk_reference(solutions, valid, solutions[:, 0], planner16.tracker.max_joint_step)
    np.testing.assert_array_equal(one.q[0, 0], batch.q[k, b])
