"""Numeric IK starts (``kinematics.chain``, ``kinematics.numeric_ik``): the chain's FK and
Jacobian against MuJoCo's, the starts against many random-seed solves and against the
UR5's closed-form branches."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from rotclone_sim.errors import ConfigError
from rotclone_sim.kinematics.chain import SerialChain
from rotclone_sim.kinematics.numeric_ik import NumericIK, cluster, rotation_vector, wrap
from rotclone_sim.kinematics.ur5_ik import ur5_ik
from rotclone_sim.models.robots import get_robot
from rotclone_sim.planning.collision import planning_model
from rotclone_sim.transforms import invert, make_transform

ARMS = ("ur5", "niryo_one")


@pytest.fixture(scope="module", params=ARMS)
def arm(request):
    spec = get_robot(request.param)
    model = planning_model(spec.name)
    return spec, model, SerialChain.from_model(model, spec.joint_names, "fork/tip")


def _random_q(spec, n: int, seed: int) -> np.ndarray:
    lo, hi = np.maximum(spec.lower, -np.pi), np.minimum(spec.upper, np.pi)
    return np.random.default_rng(seed).uniform(lo, hi, (n, 6))


def test_the_chain_is_mujocos_kinematics_and_jacobian(arm):
    spec, model, chain = arm
    data = mujoco.MjData(model)
    site = model.site("fork/tip").id
    qadr = [model.jnt_qposadr[model.joint(n).id] for n in spec.joint_names]
    dof = [model.jnt_dofadr[model.joint(n).id] for n in spec.joint_names]
    q = _random_q(spec, 50, 0)
    T, J = chain.jacobian(q)
    for k in range(len(q)):
        data.qpos[qadr] = q[k]
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        jp, jr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
        mujoco.mj_jacSite(model, data, jp, jr, site)
        np.testing.assert_allclose(T[k, :3, 3], data.site_xpos[site], atol=1e-12)
        np.testing.assert_allclose(T[k, :3, :3].ravel(), data.site_xmat[site], atol=1e-12)
        np.testing.assert_allclose(J[k], np.vstack([jp[:, dof], jr[:, dof]]), atol=1e-12)


def test_the_chain_refuses_joints_that_are_not_the_sites_chain():
    spec = get_robot("ur5")
    model = planning_model("ur5")
    with pytest.raises(ConfigError, match="the joints moving site 'fork/tip'"):
        SerialChain.from_model(model, spec.joint_names[::-1], "fork/tip")


def test_rotation_vector_inverts_rodrigues_up_to_pi():
    rng = np.random.default_rng(0)
    axes = rng.normal(size=(200, 3))
    axes /= np.linalg.norm(axes, axis=1)[:, None]
    angles = np.concatenate([rng.uniform(0, np.pi, 197), [0.0, np.pi - 1e-9, np.pi]])
    K = np.zeros((200, 3, 3))
    K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -axes[:, 2], axes[:, 1], -axes[:, 0]
    K -= np.swapaxes(K, 1, 2)
    s, c = np.sin(angles)[:, None, None], np.cos(angles)[:, None, None]
    R = np.eye(3) + s * K + (1 - c) * K @ K
    v = rotation_vector(R)
    got = np.linalg.norm(v, axis=1)
    np.testing.assert_allclose(got, angles, atol=1e-7)
    same = np.abs(np.sum(v * axes, axis=1))  # at pi the sign of the axis is free
    np.testing.assert_allclose(same[angles > 1e-6], angles[angles > 1e-6], atol=1e-6)


def test_cluster_merges_2pi_variants_and_keeps_distinct_solutions():
    lower, upper = np.full(6, -2 * np.pi), np.full(6, 2 * np.pi)
    a = np.array([0.1, -0.2, 0.3, 1.0, -1.0, 3.1])
    b = a + np.array([0, 0, 0, 0, 0.5, 0])
    q = np.stack([a, a + 2 * np.pi * np.array([1, 0, -1, 0, 0, -1]), b, a + 1e-5])
    out = cluster(q, lower, upper, 1e-3)
    assert len(out) == 2
    assert np.abs(wrap(out - a)).max(axis=1).min() < 1e-4
    assert np.abs(wrap(out - b)).max(axis=1).min() < 1e-4
    # a wrapped angle outside narrower limits is moved back inside by 2 pi
    narrow = cluster(np.array([[0, 0, 0, 0, 0, -3.5]]), lower, np.full(6, 4.0), 1e-3)
    np.testing.assert_allclose(narrow[0, 5], 2 * np.pi - 3.5)


def test_the_starts_reach_the_pose_within_the_limits_and_repeat_for_a_seed(arm):
    spec, _, chain = arm
    ik = NumericIK(chain, spec.lower, spec.upper, seed=3)
    again = NumericIK(chain, spec.lower, spec.upper, seed=3)
    for q0 in _random_q(spec, 3, 1):
        T = chain.forward(q0)
        starts = ik.starts(T)
        assert len(starts) >= 1
        assert ((starts >= spec.lower) & (starts <= spec.upper)).all()
        reached = chain.forward(starts)
        assert np.abs(reached[:, :3, 3] - T[:3, 3]).max() < 1e-8
        assert np.abs(reached[:, :3, :3] - T[:3, :3]).max() < 1e-7
        # the configuration the pose came from is among them
        assert np.abs(wrap(starts - q0)).max(axis=1).min() < 1e-6
        np.testing.assert_array_equal(starts, again.starts(T))


def test_the_starts_cover_the_solutions_of_many_random_seed_solves(arm):
    spec, _, chain = arm
    ik = NumericIK(chain, spec.lower, spec.upper)  # the planner's defaults
    many = NumericIK(chain, spec.lower, spec.upper, n_seeds=2000, seed=12345)
    for q0 in _random_q(spec, 3, 2):
        T = chain.forward(q0)
        starts = ik.starts(T)
        q, reached = many.solve(T, many._seeds)
        found = cluster(q[reached], spec.lower, spec.upper, ik.cluster_tol)
        for f in found:
            assert np.abs(wrap(starts - f)).max(axis=1).min() < ik.cluster_tol, (q0, f)


def test_the_ur5_starts_are_its_closed_form_branches():
    spec = get_robot("ur5")
    chain = SerialChain.from_model(planning_model("ur5"), spec.joint_names, "fork/tip")
    ik = NumericIK(chain, spec.lower, spec.upper)
    for q0 in _random_q(spec, 4, 5):
        T = chain.forward(q0)
        branches, valid = ur5_ik(T @ invert(spec.T_flange_tip))
        expected = branches[valid]
        within = ((expected >= spec.lower) & (expected <= spec.upper)).all(axis=1)
        starts = ik.starts(T)
        assert len(starts) == within.sum()
        for b in expected[within]:
            assert np.abs(wrap(starts - b)).max(axis=1).min() < 1e-6


def test_an_unreachable_pose_has_no_start():
    spec = get_robot("niryo_one")
    chain = SerialChain.from_model(planning_model(spec.name), spec.joint_names, "fork/tip")
    far = make_transform(np.eye(3), np.array([1.5, 0.0, 0.1]))
    assert NumericIK(chain, spec.lower, spec.upper).starts(far).shape == (0, 6)


@pytest.mark.parametrize("name", ["niryo_one", "panda"])
def test_the_compiled_solve_is_the_numpy_reference(name):
    """The kernel ``solve`` (numba) against ``solve_reference`` (numpy), from the planner's
    seeds to reachable and unreachable poses, the Panda with its last joint held: the same
    seeds reach, at the same configurations up to the rounding of converged iterates."""
    spec = get_robot(name)
    chain = SerialChain.from_model(planning_model(spec.name), spec.joint_names, "fork/tip")
    ik = NumericIK(chain, spec.lower, spec.upper)
    n = len(spec.joint_names)
    lo, hi = np.maximum(spec.lower, -np.pi), np.minimum(spec.upper, np.pi)
    poses = list(chain.forward(np.random.default_rng(4).uniform(lo, hi, (6, n))))
    poses.append(make_transform(np.eye(3), np.array([1.5, 0.0, 0.1])))  # out of reach
    hold = -1 if n == 7 else None
    agree = compared = 0
    for T in poses:
        q, reached = ik.solve(T, ik._seeds, hold)
        q_ref, reached_ref = ik.solve_reference(T, ik._seeds, hold)
        assert ((q >= spec.lower) & (q <= spec.upper)).all()
        if hold is not None:
            held = np.clip(ik._seeds, ik.lower, ik.upper)[:, hold]
            np.testing.assert_array_equal(q[:, hold], held)
        both = reached & reached_ref
        np.testing.assert_allclose(q[both], q_ref[both], atol=1e-8)
        agree += int((reached == reached_ref).sum())
        compared += len(reached)
    assert not ik.solve(poses[-1], ik._seeds, hold)[1].any()
    # a seed that ends within rounding of the tolerance may be counted on one side only
    assert agree >= compared - 2, (agree, compared)
