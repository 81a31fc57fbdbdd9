"""The planner: rotation bookkeeping, costs, verdicts, and tracker agreement."""

from __future__ import annotations

import numpy as np
import pytest

from rotclone_sim.errors import ConfigError
from rotclone_sim.planning import REASONS, Planner, PlannerConfig
from rotclone_sim.planning.plan import best_rotation

LOCATIONS = [(0.45, 0.10), (0.30, -0.40), (-0.50, 0.20), (0.0, 0.55), (-0.35, -0.45)]


def test_rotation_zero_of_16_equals_the_unrotated_plan(planner16, planner1):
    for xy in LOCATIONS:
        rot0 = [v for v in planner16.plan(xy).candidates if v.rotation_index == 0]
        unrotated = list(planner1.plan(xy).candidates)
        assert [(v.start_index, v.feasible, v.reason, v.waypoint, v.cost) for v in rot0] == [
            (v.start_index, v.feasible, v.reason, v.waypoint, v.cost) for v in unrotated
        ]


def test_rotating_never_costs_more_than_the_unrotated_best(planner16, planner1):
    for xy in LOCATIONS:
        rotated, unrotated = planner16.plan(xy), planner1.plan(xy)
        if unrotated.best is not None:
            assert rotated.best is not None
            assert rotated.best.cost <= unrotated.best.cost + 1e-12


def test_cost_is_the_path_length_of_the_returned_q(planner16):
    doc = planner16.plan(LOCATIONS[0]).to_json()
    q = np.array(doc["best"]["q"])
    assert doc["best"]["cost"] == pytest.approx(
        np.linalg.norm(np.diff(q, axis=0), axis=1).sum(), rel=1e-12
    )
    assert set(doc) >= {"target_xy", "candidates", "best"}
    assert set(doc["candidates"][0]) >= {
        "rotation_rad",
        "start_index",
        "feasible",
        "reason",
        "waypoint",
        "cost",
    }
    assert len(doc["best"]["t"]) == len(q) == len(doc["best"]["tip_pos"])


def test_unreachable_target_gives_null_best_with_reasons(planner16):
    plan = planner16.plan((2.0, 0.0))
    assert plan.best is None and plan.to_json()["best"] is None
    assert {v.reason for v in plan.candidates} == {"unreachable"}
    assert all(v.waypoint == 0 for v in plan.candidates)


def test_reasons_are_known_and_infeasible_have_a_waypoint(planner16):
    for xy in LOCATIONS:
        for v in planner16.plan(xy).candidates:
            assert v.feasible == (v.reason == "")
            assert v.feasible or (v.reason in REASONS and v.waypoint is not None and v.detail)


def test_replayed_plan_puts_the_tip_on_the_rotated_demo(planner16):
    """MuJoCo FK of the planned q against the rotated, translated task trajectory."""
    import mujoco

    from rotclone_sim.transforms import rotation_angle_between

    plan = planner16.plan(LOCATIONS[1])
    model = planner16.checker.model
    data = mujoco.MjData(model)
    site = model.site("fork/tip").id
    target = planner16.world_tip_poses(plan.target_xy)[plan.best.rotation_index]
    for q, T in zip(plan.best.q, target, strict=True):
        data.qpos[:6] = q
        mujoco.mj_kinematics(model, data)
        assert np.linalg.norm(data.site_xpos[site] - T[:3, 3]) < 1e-9
        assert rotation_angle_between(data.site_xmat[site].reshape(3, 3), T[:3, :3]) < 1e-9


def test_joint_paths_respect_limits_and_speeds(planner16):
    plan = planner16.plan(LOCATIONS[2])
    q = plan.best.q
    spec = planner16.spec
    assert ((q >= spec.lower) & (q <= spec.upper)).all()
    speed = np.abs(np.diff(q, axis=0)) / np.diff(plan.t)[:, None]
    assert (speed <= spec.max_velocity).all()


CELL_CASES = [*LOCATIONS, (-0.1, -0.1), (0.05, -0.1), (-1.0, -1.0)]
"""Feasible cells, a self-collision, a speed failure and an unreachable cell (N = 16)."""


def test_the_cells_best_is_the_best_of_every_rotations(planner16, monkeypatch):
    """``cheapest`` (one cost order over every rotation, a waypoint contact settling a
    candidate) against the best of the per-rotation summaries, with fewer contact checks
    in the feasible cells and in the self-colliding one."""
    checks = {"calls": 0}
    contact_verdict = planner16.contact_verdict

    def counted(*args, **kwargs):
        checks["calls"] += 1
        return contact_verdict(*args, **kwargs)

    monkeypatch.setattr(planner16, "contact_verdict", counted)
    reasons, calls = set(), []
    for xy in CELL_CASES:
        before = checks["calls"]
        best = planner16.cheapest(xy)
        mid = checks["calls"]
        assert best == best_rotation(planner16.best_per_rotation(xy)), xy
        calls.append((mid - before, checks["calls"] - mid))
        reasons.add(best.reason)
    assert reasons == {"", "self_collision", "speed", "unreachable"}
    feasible = calls[: len(LOCATIONS)]
    assert all(c < e for c, e in feasible), calls
    contact = calls[len(LOCATIONS)]  # its reason: the lowest rotation's cheapest contact
    assert contact[0] < contact[1], calls


@pytest.mark.slow
def test_cheapest_first_early_stop_gives_the_exhaustive_summaries(planner16):
    for xy in LOCATIONS:
        fast = planner16.best_per_rotation(xy)
        full = planner16.plan(xy).rotation_summaries()
        assert fast == full


@pytest.mark.slow
def test_mink_and_closed_form_trackers_agree(pickup_trajectory):
    """On feasible candidates both trackers give the same path to 1e-3 rad."""
    cf = Planner(pickup_trajectory, PlannerConfig(rotations=4))
    mk = Planner(pickup_trajectory, PlannerConfig(rotations=4, tracker="mink"))
    a, b = cf.plan(LOCATIONS[0]), mk.plan(LOCATIONS[0])
    compared = 0
    for va, vb in zip(a.candidates, b.candidates, strict=True):
        assert (va.rotation_index, va.start_index) == (vb.rotation_index, vb.start_index)
        assert (va.feasible, va.reason) == (vb.feasible, vb.reason)
        if va.feasible:
            assert np.abs(va.q - vb.q).max() < 1e-3
            compared += 1
    assert compared >= 4


@pytest.mark.parametrize(
    "kwargs",
    [dict(rotations=0), dict(tracker="ik"), dict(cost="fun"), dict(max_step_m=float("nan"))],
)
def test_bad_config_raises_one_clear_error(kwargs):
    with pytest.raises(ConfigError):
        PlannerConfig(**kwargs)


def test_nan_target_raises(planner16):
    with pytest.raises(ConfigError, match="target_xy"):
        planner16.plan((float("nan"), 0.0))
