"""The separation proof against MuJoCo: its poses against ``mj_kinematics``, its gaps against
``mj_geomDistance``, its verdicts against ``mj_collision``, and the between-waypoint check it
speeds up against MuJoCo's contacts at every sample."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from rotclone_sim.planning.collision import CollisionChecker
from rotclone_sim.planning.reach import first_reaching
from rotclone_sim.planning.separation import SEPARATION_SLACK, SeparationProof

BOARD_PLACES = [(0.45, 0.10), (-0.3, 0.5), (0.0, -0.6), (0.7, 0.0)]


@pytest.fixture(scope="module", params=["ur5", "panda"])
def checker(request):
    return CollisionChecker(request.param)


def _configurations(checker, n: int, seed: int) -> np.ndarray:
    """(n, joints) random configurations within the joint ranges [rad]."""
    model = checker.model
    ranges = model.jnt_range[[model.jnt_qposadr.tolist().index(a) for a in checker._qadr]]
    lo, hi = np.maximum(ranges[:, 0], -np.pi), np.minimum(ranges[:, 1], np.pi)
    return np.random.default_rng(seed).uniform(lo, hi, (n, len(lo)))


def _distances(model, data, qadr, pairs, q, distmax: float) -> np.ndarray:
    """(P,) ``mj_geomDistance`` [m] of each pair (P, 2) at q (written to ``qpos[qadr]``),
    up to ``distmax`` [m]."""
    data.qpos[qadr] = q
    mujoco.mj_kinematics(model, data)
    return np.array([mujoco.mj_geomDistance(model, data, a, b, distmax, None) for a, b in pairs])


def _exact(checker, q, distmax: float = 0.2) -> np.ndarray:
    """(P,) ``mj_geomDistance`` of every collidable pair at q [m] (up to ``distmax``)."""
    return _distances(checker.model, checker.data, checker._qadr, checker.pairs, q, distmax)


def _unproven_mask(proof, path) -> np.ndarray:
    """(S,) whether each sample of ``path`` (S, n) [rad] is left unproven (none skipped)."""
    unproven = np.zeros(len(path), dtype=bool)
    unproven[list(proof.unproven(path, np.zeros(len(path), dtype=bool)))] = True
    return unproven


def _worst_reach_ratio(proof, distances, configurations, rng, scale: float) -> float:
    """The largest |change of a pair's exact distance| / (``proof.reach`` . |dq|) over steps
    dq uniform in +-``scale`` [rad] from each configuration, pairs apart at both ends
    (``distances(q)``: (P,) [m])."""
    worst = -np.inf
    for q in configurations:
        dq = rng.uniform(-scale, scale, len(q))
        before, after = distances(q), distances(q + dq)
        apart = (before >= 0) & (after >= 0)
        ratio = np.abs(after - before)[apart] / (proof.reach[apart] @ np.abs(dq))
        worst = max(worst, float(ratio.max()))
    return worst


def test_poses_are_mujocos(checker):
    proof, model, data = checker._separation, checker.model, checker.data
    worst = 0.0
    for xy in BOARD_PLACES:
        checker.set_slice_xy(xy)
        for q in _configurations(checker, 50, 1):
            pos, mat = proof.geom_poses(q)
            data.qpos[checker._qadr] = q
            mujoco.mj_kinematics(model, data)
            worst = max(
                worst,
                float(np.abs(pos - data.geom_xpos[proof.geoms]).max()),
                float(np.abs(mat.reshape(-1, 9) - data.geom_xmat[proof.geoms]).max()),
            )
    assert worst < 1e-12


def test_gaps_never_exceed_the_exact_distance(checker):
    """Every gap is a lower bound on the distance, and a tight one for pairs of capsules
    (the distance itself, to rounding)."""
    proof, model = checker._separation, checker.model
    capsule = int(mujoco.mjtGeom.mjGEOM_CAPSULE)
    capsules = (model.geom_type[checker.pairs] == capsule).all(axis=1)
    worst, capsule_worst = -np.inf, 0.0
    for xy in BOARD_PLACES:
        checker.set_slice_xy(xy)
        for q in _configurations(checker, 60, 2):
            gaps, exact = proof.gaps(q), _exact(checker, q)
            near = exact < 0.2
            worst = max(worst, float((gaps - exact)[near].max()))
            apart = near & capsules & (exact > 0)
            if apart.any():
                capsule_worst = max(capsule_worst, float(np.abs(gaps - exact)[apart].max()))
    assert worst < 1e-9
    assert capsule_worst < 1e-9


def test_every_contact_mujoco_reports_is_left_unproven(checker):
    """A configuration with a contact is never proven free, and each contact's pair has no
    gap above its threshold; most free ones are proven (else the proof does no work)."""
    proof = checker._separation
    checker.set_slice_xy((0.45, 0.10))
    q = _configurations(checker, 600, 3)
    colliding = np.array([checker.collides(c) for c in q])
    unproven = _unproven_mask(proof, q)
    assert colliding.sum() > 50
    assert unproven[colliding].all()
    assert (~unproven[~colliding]).mean() > 0.5


def test_a_wrong_pose_would_prove_a_contact_free():
    """Negative control for the test above: the same proof with every joint's zero off by
    0.3 rad proves some colliding configurations free."""
    checker = CollisionChecker()
    checker.set_slice_xy((0.45, 0.10))
    wrong = SeparationProof(checker.model, checker._qadr, checker.pairs)
    wrong._joint_ref = wrong._joint_ref + 0.3
    q = _configurations(checker, 600, 3)
    colliding = np.array([checker.collides(c) for c in q])
    unproven = _unproven_mask(wrong, q)
    assert not unproven[colliding].all()


def test_the_slack_is_above_mujocos_tolerance():
    checker = CollisionChecker()
    assert SEPARATION_SLACK >= 10 * checker.model.opt.ccd_tolerance


def _first_contact_at_every_sample(checker, dense, samples):
    """(waypoint before it, geoms) of the first sample strictly between waypoints with a
    MuJoCo contact, or None."""
    for s in range(samples[0] + 1, samples[-1]):
        if s in set(samples.tolist()):
            continue
        if pairs := checker.contacts(dense[s]):
            return int(np.searchsorted(samples, s) - 1), pairs[0]
    return None


@pytest.mark.parametrize("xy", [(-0.6, 0.35), (0.45, 0.10), (-0.175, -0.125), (0.3, -0.55)])
def test_between_waypoints_equals_mujoco_at_every_sample(planner16, xy):
    """Every tracked candidate of a cell whose path the dense tracker follows: the first
    contact between waypoints is MuJoCo's first at every executed sample, geoms included
    ((-0.6, 0.35) has one: wrist 1 in the table between waypoints 30 and 31)."""
    checker, samples = planner16.checker, planner16.waypoint_samples
    found = 0
    for v in planner16.plan(xy).candidates:
        if v.q is None or v.reason in ("unreachable", "speed"):
            continue
        _, dense = planner16.dense_path(xy, v)
        hit = checker.first_collision_between(v.q, dense, samples)
        expected = _first_contact_at_every_sample(checker, dense, samples)
        assert (None if hit is None else (hit.waypoint, hit.geoms)) == expected
        found += hit is not None
    if xy == (-0.6, 0.35):
        assert found > 0


TOY_ARM = """
<mujoco>
  <asset>
    <mesh name="wedge" vertex="0 0 0  0.2 0 0  0 0.1 0  0 0 0.05  0.2 0.1 0.05  0.05 0.08 0.02"/>
  </asset>
  <worldbody>
    <geom name="floor" type="box" size="0.5 0.5 0.02" pos="0 0 -0.3"/>
    <geom name="post" type="cylinder" size="0.03 0.1" pos="0.25 0.1 0" euler="0.3 0.2 0"/>
    <body name="link1">
      <joint name="j1" type="hinge" axis="0 0 1" pos="0.01 0 0" ref="0.2"/>
      <geom name="wedge" type="mesh" mesh="wedge" pos="0.05 -0.02 0.01" euler="0 0.4 0"/>
      <body name="link2" pos="0.2 0 0" euler="0.1 0 0.3">
        <joint name="j2" type="hinge" axis="0 1 0"/>
        <geom name="egg" type="ellipsoid" size="0.06 0.03 0.02" pos="0.08 0 0"/>
        <geom name="ball" type="sphere" size="0.03" pos="0.18 0.02 0"/>
      </body>
    </body>
  </worldbody>
</mujoco>
"""


def _toy_arm():
    """The toy arm's model, data, geom pairs of different bodies (P, 2) and their proof."""
    model = mujoco.MjModel.from_xml_string(TOY_ARM)
    pairs = np.array([(a, b) for a in range(model.ngeom) for b in range(a + 1, model.ngeom)])
    pairs = pairs[model.geom_bodyid[pairs[:, 0]] != model.geom_bodyid[pairs[:, 1]]]
    return model, mujoco.MjData(model), pairs, SeparationProof(model, np.array([0, 1]), pairs)


def _in_contact(model, data, q) -> bool:
    """Whether MuJoCo reports a contact at the toy arm's configuration q (2,) [rad]."""
    data.qpos[:] = q
    mujoco.mj_kinematics(model, data)
    mujoco.mj_collision(model, data)
    return data.ncon > 0


def test_mesh_ellipsoid_and_sphere_gaps_are_lower_bounds():
    """A toy arm with the shapes the UR arms lack (a mesh off its frame, an ellipsoid, a
    sphere, joints with a reference angle): gaps below ``mj_geomDistance``, poses as
    MuJoCo's, and no configuration with a contact proven free."""
    model, data, pairs, proof = _toy_arm()
    q = np.random.default_rng(4).uniform(-np.pi, np.pi, (400, 2))
    colliding, worst = [], -np.inf
    for config in q:
        colliding.append(_in_contact(model, data, config))
        pos, _ = proof.geom_poses(config)  # a mesh's: its bounding box's centre
        xmat = data.geom_xmat[proof.geoms].reshape(-1, 3, 3)
        centre = data.geom_xpos[proof.geoms] + np.einsum(
            "gij,gj->gi", xmat, model.geom_aabb[proof.geoms, :3]
        )
        np.testing.assert_allclose(pos, centre, atol=1e-12)
        exact = [mujoco.mj_geomDistance(model, data, a, b, 1.0, None) for a, b in pairs]
        worst = max(worst, float((proof.gaps(config) - exact).max()))
    unproven = _unproven_mask(proof, q)
    assert worst < 1e-6  # MuJoCo's convex solver: ccd_tolerance
    assert sum(colliding) > 20 and unproven[np.array(colliding)].all()
    assert (~unproven).sum() > 100


def _smooth_paths(checker, n_legs: int, seed: int, step: float = 0.004) -> np.ndarray:
    """(S, joints) random configurations joined by straight joint-space legs of steps of at
    most ``step`` [rad]: paths along which a proof carries over."""
    ends = _configurations(checker, n_legs + 1, seed)
    legs = []
    for a, b in zip(ends[:-1], ends[1:], strict=True):
        n = int(np.ceil(np.abs(b - a).max() / step))
        legs.append(a + (b - a) * np.linspace(0.0, 1.0, n, endpoint=False)[:, None])
    return np.concatenate(legs)


def test_pair_reach_bounds_the_change_of_every_exact_distance(checker):
    """Between two configurations no pair's ``mj_geomDistance`` changes by more than
    ``pair_reach`` . |dq|, for steps of 0.01 rad and of up to 1 rad."""
    checker.set_slice_xy((0.45, 0.10))
    rng = np.random.default_rng(5)
    configurations = _configurations(checker, 40, 6)
    worst = max(
        _worst_reach_ratio(
            checker._separation, lambda q: _exact(checker, q, 10.0), configurations, rng, scale
        )
        for scale in (0.01, 1.0)
    )
    assert worst < 1.0
    assert worst > 0.05  # the bound is not so loose that it proves nothing along a path


@pytest.mark.parametrize("scale", [1.0, 0.02])
def test_a_proof_carried_along_a_path_never_proves_a_contact_free(checker, scale):
    """Along smooth paths through random configurations: every sample with a MuJoCo contact
    is left unproven, the samples proven have every pair's exact distance above its margin,
    and the carried proof leaves no sample unproven that a proof at every sample proves.
    Negative control (``scale`` 0.02): a reach bound 50 times too small carries proofs into
    contacts."""
    proof, model = checker._separation, checker.model
    checker.set_slice_xy((0.45, 0.10))
    path = _smooth_paths(checker, 12, 7)
    true_reach = proof.reach
    proof.reach = true_reach * scale
    try:
        unproven = _unproven_mask(proof, path)
    finally:
        proof.reach = true_reach
    colliding = np.array([checker.collides(q) for q in path])
    assert colliding.sum() > 50 and (~colliding).sum() > 1000
    if scale < 1.0:
        assert not unproven[colliding].all()
        return
    assert unproven[colliding].all()
    each = np.array([(proof.gaps(q) <= proof._threshold).any() for q in path])
    assert not (unproven & ~each).any()
    margin = model.geom_margin[checker.pairs].max(axis=1)
    for k in np.flatnonzero(~unproven)[::25]:
        assert (_exact(checker, path[k], 0.05) > margin).all()


def test_the_first_sample_reaching_a_slack_is_found_as_by_a_scan():
    """``first_reaching`` (doubling, then bisection) against a scan of every sample."""
    rng = np.random.default_rng(8)
    for _ in range(300):
        n = int(rng.integers(2, 60))
        travelled = np.cumsum(rng.exponential(0.01, (n, 3)) * (rng.random((n, 3)) < 0.7), axis=0)
        rate, r, slack = rng.uniform(0, 1, 3), int(rng.integers(0, n)), float(rng.exponential(0.02))
        moved = (travelled - travelled[r]) @ rate
        later = np.flatnonzero((np.arange(n) > r) & (moved >= slack))
        expected = int(later[0]) if len(later) else n
        assert first_reaching(travelled, rate, r, slack) == expected


def test_pair_reach_holds_for_an_offset_hinge_a_mesh_and_an_ellipsoid():
    """The toy arm (a hinge off its body's origin, a mesh off its frame, an ellipsoid, a
    sphere): no pair's ``mj_geomDistance`` changes by more than ``pair_reach`` . |dq|, and
    a proof carried along a smooth path never proves a contact free."""
    model, data, pairs, proof = _toy_arm()
    rng = np.random.default_rng(9)
    configurations = rng.uniform(-np.pi, np.pi, (200, 2))

    def distances(q):
        return _distances(model, data, np.array([0, 1]), pairs, q, 10.0)

    assert _worst_reach_ratio(proof, distances, configurations, rng, 0.5) < 1.0
    path = np.concatenate(
        [np.linspace(a, b, 300) for a, b in rng.uniform(-np.pi, np.pi, (8, 2, 2))]
    )
    colliding = np.array([_in_contact(model, data, q) for q in path])
    unproven = _unproven_mask(proof, path)
    assert colliding.sum() > 20 and unproven[colliding].all()
    assert (~unproven).sum() > 500
