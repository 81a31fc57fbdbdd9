"""The compiled UR5 IK kernel against the numpy reference ``ur5_ik``."""

from __future__ import annotations

import numpy as np
import pytest

from rotclone_sim.kinematics.ur5_dh import forward
from rotclone_sim.kinematics.ur5_ik import ur5_ik, wrap_angle
from rotclone_sim.kinematics.ur5_ik_numba import ur5_ik_branch, ur5_ik_numba

AGREE_RAD = 1e-9
"""Kernel and reference differ only in rounding; near a singularity the formulas amplify
it (about 1e-11 rad seen), well inside the 1e-9 the solutions reproduce their poses to."""


def _assert_same(T: np.ndarray, tol: float = AGREE_RAD) -> None:
    (q_ref, v_ref), (q, v) = ur5_ik(T), ur5_ik_numba(T)
    assert q.shape == q_ref.shape and v.shape == v_ref.shape
    np.testing.assert_array_equal(v, v_ref)
    assert np.isnan(q[~v]).all()
    assert np.abs(wrap_angle(q[v] - q_ref[v])).max(initial=0.0) < tol


@pytest.mark.slow
def test_same_solutions_and_validity_on_10k_random_poses():
    rng = np.random.default_rng(11)
    _assert_same(forward(rng.uniform(-np.pi, np.pi, (10_000, 6))))


def _near_singular_poses(joint: int, offset: float, n: int = 2000) -> np.ndarray:
    """FK of random configurations with ``joint`` at +-offset [rad] from 0 (joint 4,
    theta5: the wrist singularity; joint 2, theta3: the straight elbow)."""
    rng = np.random.default_rng(joint)
    q = rng.uniform(-np.pi, np.pi, (n, 6))
    q[:, joint] = offset * rng.choice([-1.0, 1.0], n)
    return forward(q)


@pytest.mark.parametrize("joint", [2, 4])
@pytest.mark.parametrize("offset", [1e-3, 1e-4, 1e-5, 1e-6])
def test_same_results_near_singularities(joint, offset):
    """Same validity; the angles agree to 1e-9 rad, or to 1e-6 rad within 1e-4 rad of the
    singularity, where the formulas amplify rounding (3e-7 rad seen at 1e-6 rad)."""
    _assert_same(_near_singular_poses(joint, offset), AGREE_RAD if offset >= 1e-3 else 1e-6)


def test_exact_wrist_singularity_has_the_same_validity():
    _assert_same(_near_singular_poses(4, 0.0), 1e-6)


@pytest.mark.parametrize(("joint", "offset"), [(4, 1e-7), (4, 1e-8), (2, 1e-8), (2, 0.0)])
def test_inside_the_rounding_band_every_solution_still_reproduces_its_pose(joint, offset):
    """Within about 1e-7 rad of a singularity whether a solution passes the 1e-8 FK check
    is decided by rounding, so kernel and reference may keep different ones; each kept
    solution must still reproduce its pose, and nearly all are kept by both."""
    T = _near_singular_poses(joint, offset)
    (_, v_ref), (q, v) = ur5_ik(T), ur5_ik_numba(T)
    pose = np.broadcast_to(T[:, None], (*v.shape, 4, 4))[v]
    assert np.abs(forward(q[v])[:, :3] - pose[:, :3]).max() < 1e-8
    assert (v != v_ref).mean() < 0.1


def test_shoulder_singularity_and_unreachable_poses():
    """Wrist centre on the base axis (r = 0 < |d4|) and far outside the workspace."""
    T = np.tile(np.eye(4), (3, 1, 1))
    T[0, :3, 3] = [0.0, 0.0, 0.5 + 0.0823]  # tool z up: wrist centre on the z axis
    T[1, :3, 3] = [2.0, 0.0, 0.3]
    T[2, :3, 3] = [0.10915, 0.0, 0.0823]  # wrist centre at r = |d4| exactly
    _assert_same(T)
    assert not ur5_ik_numba(T[:2])[1].any()


def test_batch_shapes_follow_the_input():
    T = forward(np.random.default_rng(2).uniform(-np.pi, np.pi, (3, 5, 6)))
    q, valid = ur5_ik_numba(T)
    assert q.shape == (3, 5, 8, 6) and valid.shape == (3, 5, 8)
    _assert_same(T)
    q1, v1 = ur5_ik_numba(T[0, 0])
    assert q1.shape == (8, 6) and v1.shape == (8,)


def test_nan_and_inf_poses_have_no_solution():
    """A pose with a NaN or an infinite entry anywhere: every branch invalid and NaN, as in
    the reference."""
    T = forward(np.random.default_rng(3).uniform(-np.pi, np.pi, (6, 6)))
    T[0, 0, 3] = np.nan
    T[1, 1, 1] = np.nan
    T[2, 2, 3] = np.inf
    T[3, 0, 0] = -np.inf
    T[4] = np.nan
    T[5, :3, :3] = np.inf
    (q_ref, v_ref), (q, v) = ur5_ik(T), ur5_ik_numba(T)
    assert not v_ref.any() and not v.any()
    assert np.isnan(q).all() and np.isnan(q_ref).all()


def _rigid(rng: np.random.Generator) -> np.ndarray:
    X = forward(rng.uniform(-np.pi, np.pi, 6))
    X[:3, 3] = rng.uniform(-0.2, 0.2, 3)
    return X


def test_the_tool_argument_is_the_product_on_the_right():
    rng = np.random.default_rng(4)
    W, X = forward(rng.uniform(-np.pi, np.pi, (5000, 6))), _rigid(rng)
    q, v = ur5_ik_numba(W @ np.linalg.inv(X), tool=X)
    q_ref, v_ref = ur5_ik(W)
    np.testing.assert_array_equal(v, v_ref)
    assert np.abs(wrap_angle(q[v] - q_ref[v])).max() < AGREE_RAD
    np.testing.assert_array_equal(ur5_ik_numba(W, tool=np.eye(4))[0], ur5_ik_numba(W)[0])
    with pytest.raises(ValueError, match="tool"):
        ur5_ik_numba(W, tool=np.eye(3))


def test_the_planners_call_agrees_with_the_reference_on_its_poses(planner16):
    """``Planner.tip_ik``, the planner's IK, against the numpy reference on the poses it
    solves: every waypoint of the 16 rotations over a 0.2 m grid of the table, and every
    recorded sample (the dense check's poses) at a few cells. Same validity of every
    branch; the angles agree to 1e-9 rad (2.4e-13 seen on a 0.05 m grid)."""
    ticks = np.round(np.arange(-1.0, 1.01, 0.2), 10)
    cells = [planner16.world_tip_poses((x, y)) for x in ticks for y in ticks]
    center = np.array([0.45, 0.10, planner16.config.slice_center_z])
    cells += [planner16.trajectory.placed(center, th) for th in planner16.thetas[::4]]
    for W in cells:
        (q_ref, v_ref), (q, v) = ur5_ik(W @ planner16.T_tip_flange), planner16.tip_ik(W)
        np.testing.assert_array_equal(v, v_ref)
        assert np.isnan(q[~v]).all()
        assert np.abs(wrap_angle(q[v] - q_ref[v])).max(initial=0.0) < AGREE_RAD


def test_without_a_cache_folder_the_kernel_is_compiled_in_the_process(monkeypatch):
    """numba refuses ``cache=True`` (RuntimeError: no locator) where no cache folder is
    writable; ``_jit`` then compiles without the disk cache."""
    from rotclone_sim.kinematics import ur5_ik_numba as module

    real_njit = module.numba.njit

    def njit(fn, cache=False, **options):
        if cache:
            raise RuntimeError("cannot cache function 'f': no locator available for file 'x'")
        return real_njit(fn, cache=cache, **options)

    monkeypatch.setattr(module.numba, "njit", njit)
    add = module._jit(lambda x: x + 1.0)
    assert add(1.0) == 2.0 and type(add._cache).__name__ == "NullCache"


@pytest.mark.parametrize("branch", range(8))
def test_one_branch_is_that_branch_of_all_eight_bit_for_bit(branch):
    """Random poses and poses near both singularities (the FK edge check's band): the one
    branch's angles and validity are those of the eight-branch call, NaN where invalid."""
    rng = np.random.default_rng(branch)
    T = np.concatenate(
        [forward(rng.uniform(-np.pi, np.pi, (2000, 6))), _near_singular_poses(4, 1e-7, 500)]
    ).reshape(5, 500, 4, 4)
    q_all, v_all = ur5_ik_numba(T)
    q, v = ur5_ik_branch(T, branch)
    assert q.shape == (5, 500, 6) and v.shape == (5, 500)
    np.testing.assert_array_equal(v, v_all[..., branch])
    np.testing.assert_array_equal(q, q_all[..., branch, :])  # NaN where both are invalid
    assert 0 < v.sum() < v.size


@pytest.mark.parametrize("branch", [-1, 8, 2.0, None])
def test_a_branch_outside_0_to_7_is_refused(branch):
    with pytest.raises(ValueError, match="branch: .*give an IK branch 0-7"):
        ur5_ik_branch(np.eye(4), branch)
