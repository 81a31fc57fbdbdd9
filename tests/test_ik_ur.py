"""Closed-form UR5 IK against the DH forward product."""

from __future__ import annotations

import numpy as np

from rotclone_sim.kinematics.ur5_dh import forward
from rotclone_sim.kinematics.ur5_ik import (
    N_BRANCHES,
    equivalent_solutions,
    ur5_ik,
    ur5_ik_all,
    wrap_angle,
)
from rotclone_sim.models.robots import UR5


def test_every_solution_reproduces_the_pose_and_every_branch_is_found():
    """10,000 poses made by FK of random configurations: each returned solution reproduces
    its pose to 1e-9, the generating configuration is always among them, and it falls in
    each of the 8 branches (each branch's formula is exercised and complete)."""
    rng = np.random.default_rng(11)
    q_true = rng.uniform(-np.pi, np.pi, (10_000, 6))
    T = forward(q_true)
    q, valid = ur5_ik(T)
    err = np.abs(forward(q[valid])[:, :3, :] - np.repeat(T, N_BRANCHES, 0)[valid.ravel(), :3, :])
    assert err.max() < 1e-9
    diff = np.abs(wrap_angle(q - q_true[:, None, :])).max(axis=-1)
    assert (np.nanmin(diff, axis=1) < 1e-7).all()
    branch_of_truth = np.nanargmin(diff, axis=1)
    counts = np.bincount(branch_of_truth, minlength=N_BRANCHES)
    assert (counts > 500).all(), counts
    # Returned branches are distinct solutions.
    both = valid[:, :, None] & valid[:, None, :] & ~np.eye(N_BRANCHES, dtype=bool)
    pair = np.abs(wrap_angle(q[:, :, None] - q[:, None, :])).max(-1)
    assert (pair[both] > 1e-9).all()


def test_unreachable_pose_has_no_solution():
    T = np.eye(4)
    T[:3, 3] = [2.0, 0.0, 0.3]
    q, valid = ur5_ik(T)
    assert not valid.any() and np.isnan(q).all()


def test_2pi_variants_inside_limits():
    q = np.array([[0.5, -1.0, 2.0, -0.3, 1.2, -2.5]])
    variants = equivalent_solutions(q, UR5.lower, UR5.upper)
    # +-2 pi joints: two variants each; the +-pi elbow: one.
    assert variants.shape == (2**5, 6)
    assert ((variants >= UR5.lower) & (variants <= UR5.upper)).all()
    np.testing.assert_allclose(
        forward(variants), np.broadcast_to(forward(q[0]), (32, 4, 4)), atol=1e-12
    )


def test_ik_all_returns_fk_exact_solutions():
    T = forward(np.array([0.3, -1.2, 1.4, -1.8, -1.57, 0.2]))
    solutions = ur5_ik_all(T, UR5.lower, UR5.upper)
    assert len(solutions) == 8 * 32
    assert np.abs(forward(solutions) - T).max() < 1e-9
