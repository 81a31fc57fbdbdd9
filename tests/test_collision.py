"""The contact checker and its allowed-contact rule, against MuJoCo's contact list."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from rotclone_sim.planning.collision import CollisionChecker, planning_model

HOME = np.array([0, -np.pi / 2, np.pi / 2, -np.pi / 2, -np.pi / 2, 0])


@pytest.fixture(scope="module")
def checker():
    return CollisionChecker()


SHOULDER_TABLE = {"shoulder_collision", "table"}
"""A pair whose capsules overlap in every configuration (-38 mm) though the cylinders are
22 mm apart."""


def test_home_is_free(checker):
    assert checker.contacts(HOME) == []
    assert checker.first_collision(HOME[None]) is None


def test_arm_through_the_table_is_a_table_collision(checker):
    hit = checker.first_collision(np.array([HOME, [0, 0.4, 0, 0, 0, 0]]))
    assert hit.waypoint == 1 and hit.kind == "table_collision"
    assert "table" in hit.geoms


def test_folded_arm_is_a_self_collision(checker):
    hit = checker.first_collision(np.array([[0, -1.6, 2.9, -1.6, 0, 0]]))
    assert hit is not None and hit.kind == "self_collision"
    # folded back, the forearm (with the fitted geoms, before wrist 1) meets the shoulder
    assert "shoulder_collision" in hit.geoms
    assert set(hit.geoms) - {"shoulder_collision"} <= {
        "forearm_link_collision",
        "wrist_1_collision",
    }


def test_fork_head_may_enter_the_slice_but_the_handle_may_not(checker):
    model = checker.model
    head = model.geom("fork/tine_0").id
    handle = model.geom("fork/handle").id
    sl = model.geom("slice_proxy").id

    def collides(a, b):
        return bool(
            model.geom_contype[a] & model.geom_conaffinity[b]
            or model.geom_contype[b] & model.geom_conaffinity[a]
        )

    assert not collides(head, sl)
    assert collides(handle, sl)
    assert collides(head, model.geom("board").id)


def test_moving_the_slice_equals_building_the_scene_there(checker):
    """set_slice_xy edits the model in place; a scene built at that spot agrees."""
    from rotclone_sim.models.scenes import build_scene, compile_scene

    xy = (0.3, 0.25)
    checker.set_slice_xy(xy)
    fresh = planning_model()
    fresh.body_pos[fresh.body("board").id] = compile_scene(
        build_scene("ur5", xy, slice_kind="rigid")
    ).body_pos[fresh.body("board").id]
    data = mujoco.MjData(fresh)
    rng = np.random.default_rng(5)
    for q in rng.uniform(-np.pi, np.pi, (300, 6)):
        data.qpos[:6] = q
        mujoco.mj_kinematics(fresh, data)
        mujoco.mj_collision(fresh, data)
        assert (data.ncon > 0) == bool(checker.contacts(q))


def _distances(checker, q) -> np.ndarray:
    """(P,) exact distance of every collidable pair at q (``mj_geomDistance``) [m]."""
    model, data = checker.model, checker.data
    data.qpos[checker._qadr] = q
    mujoco.mj_kinematics(model, data)
    return np.array(
        [mujoco.mj_geomDistance(model, data, a, b, 10.0, None) for a, b in checker.pairs]
    )


def test_a_pair_moves_together_by_at_most_its_pair_reach(checker):
    """Over random straight moves (each joint by at most 0.2 rad), no pair's exact distance
    changes by more than the variation times ``pair_reach``; half of it is passed (so the
    check would see a bound that leaves out a joint's motion)."""
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(60):
        q0 = rng.uniform(-np.pi, np.pi, 6)
        dq = rng.uniform(-0.2, 0.2, 6)
        change = np.abs(_distances(checker, q0 + dq) - _distances(checker, q0))
        bound = np.abs(dq) @ checker.pair_reach
        assert (change <= bound + 1e-9).all()
        worst = max(worst, float((change / np.maximum(bound, 1e-12)).max()))
    assert worst > 0.5


def test_a_joint_moving_both_geoms_leaves_their_distance(checker):
    """The pan joint turns the whole arm: every arm-arm pair keeps its distance, so its
    pair reach has no pan term; pairs with the table do."""
    q = HOME + 0.3
    turned = q + np.array([0.7, 0, 0, 0, 0, 0])
    d0, d1 = _distances(checker, q), _distances(checker, turned)
    no_pan = checker.pair_reach[0] == 0.0
    assert no_pan.any() and (~no_pan).any()
    np.testing.assert_allclose(d1[no_pan], d0[no_pan], atol=1e-9)
    assert np.abs(d1[~no_pan] - d0[~no_pan]).max() > 1e-3


def _overestimates(checker, n: int = 300) -> float:
    """The most ``clearances`` reads above the exact distance (``mj_geomDistance``) of any
    pair, over ``n`` random collision-free configurations [m]."""
    rng = np.random.default_rng(3)
    worst, free = 0.0, 0
    while free < n:
        q = rng.uniform(-np.pi, np.pi, 6)
        if checker.collides(q):
            continue
        free += 1
        worst = max(worst, float((checker.clearances(q[None])[0] - _distances(checker, q)).max()))
    return worst


def test_clearances_never_read_more_than_the_exact_distance(checker):
    """The between-waypoint proof needs lower bounds: every pair, in free configurations."""
    assert _overestimates(checker) <= 1e-9


def test_the_midphase_would_hide_pairs_within_the_margin():
    """Negative control: the distance model with MuJoCo's midphase on (its bounding volumes
    compiled without the margin) misses pairs within it and reads the margin instead."""
    broken = CollisionChecker()
    broken._distance_model.opt.disableflags &= ~int(mujoco.mjtDisableBit.mjDSBL_MIDPHASE)
    assert _overestimates(broken, 100) > 0.01


def test_refined_clearances_stay_below_the_exact_distance(checker):
    """Where only overlapping capsules leave a segment unproven, the real geoms' distance
    replaces theirs: still a lower bound in free configurations, and above the capsules'
    for the pairs that overlap as capsules in every configuration (the shoulder and the
    table)."""
    rng = np.random.default_rng(11)
    names = checker._geom_names
    shoulder = next(
        i for i, (a, b) in enumerate(checker.pairs) if {names[a], names[b]} == SHOULDER_TABLE
    )
    free = [q for q in rng.uniform(-np.pi, np.pi, (400, 6)) if not checker.collides(q)][:60]
    path = np.array(free)
    d = checker.clearances(path)
    only_shoulder = np.zeros((len(path) - 1, len(checker.pairs)))
    only_shoulder[:, shoulder] = 1.0  # the shoulder pair alone unproven on every segment
    refined = checker._refined(path, d, only_shoulder)  # bound [m]: 1 m for that pair
    exact = np.array([_distances(checker, q) for q in path])
    assert (refined <= exact + 1e-12).all()
    assert (d[:, shoulder] < 0).all() and (refined[:, shoulder] > 0.02).all()
    # a pair with clear ends left unproven too: those segments are sampled anyway, so the
    # capsules are not refined
    clear = np.flatnonzero((d > 0).all(axis=0))[0]
    only_shoulder[:, clear] = 1.0
    np.testing.assert_array_equal(checker._refined(path, d, only_shoulder), d)
