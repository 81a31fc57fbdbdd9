"""Pickup in physics: the behaviour the skewer model must show on the UR5 and the Niryo."""

from __future__ import annotations

import numpy as np
import pytest

from rotclone_sim.errors import ConfigError
from rotclone_sim.physics.pickup import perturbed_slice_xy, pickup, replay_demo, run_pickup
from tests.conftest import PICKUP_DEMO, VERTICAL_DEMO

# Ten spread-out feasible locations (checked by the planner in the test).
SPREAD = [
    (0.45, 0.10),
    (0.30, -0.40),
    (-0.50, 0.20),
    (0.0, 0.55),
    (-0.35, -0.45),
    (0.60, -0.15),
    (-0.20, 0.35),
    (0.15, -0.65),
    (-0.65, -0.10),
    (0.40, 0.45),
]


@pytest.fixture(scope="module")
def spread_plans(planner16):
    plans = [planner16.plan(xy) for xy in SPREAD]
    assert all(p.best is not None for p in plans)
    return plans


@pytest.mark.physics
@pytest.mark.parametrize("tomato", ["firm", "ripe"])
def test_tilt_demo_picks_up_at_ten_locations(spread_plans, tomato):
    results = [pickup(plan, tomato=tomato) for plan in spread_plans]
    failed = [
        (p.target_xy, r.outcome, r.carried_fraction)
        for p, r in zip(spread_plans, results, strict=True)
        if r.outcome != "held"
    ]
    assert not failed
    for r in results:
        # force balance: the fork carries the slice's whole weight, within 3 %, all of it on
        # the channels: no contact of the fork body pushes it down
        assert 0.97 <= r.carried_fraction <= 1.03 and r.success
        assert r.balance.net_ratio == pytest.approx(1.0, abs=0.05)
        assert r.balance.contact_down_n <= 0.2 * 0.025 * 9.81
        assert r.fork_penetration_m <= 0.001  # the fork body stays outside the flesh
        assert r.slice_height_m > 0.05 and r.stayed_captured
        assert r.warnings == {} and r.max_tracking_error_rad < 0.02
        assert r.left_board_s is not None and r.peak_bend_m > 0.001


def _plan_raised(demo, dz: float):
    """The plan at ``SPREAD[0]`` of a recording with its whole tip path raised by dz [m]."""
    from rotclone_sim.motion.trajectory import TaskTrajectory
    from rotclone_sim.planning.planner import Planner

    trajectory = TaskTrajectory.from_file(demo)
    T = trajectory.T_slice_tip.copy()
    T[:, 2, 3] += dz
    plan = Planner(TaskTrajectory(trajectory.t, T)).plan(SPREAD[0])
    assert plan.best is not None
    return plan


@pytest.mark.physics
@pytest.mark.parametrize("tomato", ["firm", "ripe"])
def test_vertical_lift_releases_the_slice(tomato):
    """The calibration point (docs/physics.md): tines held vertical release the slice.

    The physical check is the outcome: the tines went into the flesh (far deeper than the
    prick below) and still the slice stayed on the board. How many skewer events it took is
    a detail that differs across CPUs (``slips > 0`` failed on an AMD EPYC, issue 18; model 3
    gave 75 and 83 here, 74 and 84 with the path moved by 1e-6 rad), so it is not asserted.
    """
    r = pickup(_plan_raised(VERTICAL_DEMO, 0.0), tomato=tomato)
    assert r.outcome == "missed" and r.slice_height_m < 0.01
    assert r.max_embedded_m > 4 * 0.0012  # went in (0.021 to 0.023 m measured), not a prick
    assert abs(r.carried_fraction) < 0.02  # the board carries it


@pytest.mark.physics
def test_a_prick_then_a_vertical_lift_is_missed():
    """Negative control: the vertical take 5 mm higher, tips 0.5 mm into the slice."""
    r = pickup(_plan_raised(VERTICAL_DEMO, 0.005), tomato="firm")
    assert r.outcome == "missed" and r.max_embedded_m < 4 * 0.0012


@pytest.mark.physics
def test_hovering_2_cm_above_is_missed():
    """Negative control: the tilt take with the tips 2 cm above the slice's top."""
    r = pickup(_plan_raised(PICKUP_DEMO, 0.0055 + 0.02), tomato="firm")
    assert r.outcome == "missed" and r.captures == 0 and r.max_embedded_m == 0.0


@pytest.mark.physics
def test_a_target_beside_the_slice_is_a_miss(planner16):
    """The slice lies 5 cm beside the target, across the fork (along the tilt axis)."""
    plan = planner16.plan(SPREAD[0])
    theta = plan.best.rotation_rad
    across = np.array([-np.sin(theta), np.cos(theta)])  # Rz(theta) applied to +y
    slice_xy = tuple(np.array(plan.target_xy) + 0.05 * across)
    result = run_pickup(plan.path_q, plan.path_t, "ur5", slice_xy, "firm")
    assert result.outcome == "missed"
    assert result.captures == 0 and result.slice_height_m < 0.01


@pytest.mark.physics
def test_outcome_does_not_depend_on_the_rotation(planner16):
    """Different rotations of one target: the same outcome, ripe slice."""
    xy = SPREAD[3]
    plan = planner16.plan(xy)
    best_of = {}
    for v in plan.candidates:
        if v.feasible and (
            v.rotation_index not in best_of or v.cost < best_of[v.rotation_index].cost
        ):
            best_of[v.rotation_index] = v
    chosen = [best_of[k] for k in sorted(best_of)][::5]
    assert len(chosen) >= 3
    outcomes = []
    for v in chosen:
        t, q = planner16.dense_path(xy, v)
        outcomes.append(run_pickup(q, t, "ur5", xy, "ripe").outcome)
    assert outcomes == ["held"] * len(outcomes)


@pytest.mark.physics
def test_niryo_replays_its_own_recording():
    from rotclone_sim.motion.demonstration import Demonstration

    result = replay_demo(Demonstration.from_csv(PICKUP_DEMO), tomato="ripe")
    assert result.outcome == "held" and result.warnings == {}


@pytest.mark.physics
@pytest.mark.render
def test_rendering_does_not_change_the_physics(spread_plans):
    from rotclone_sim.show.render import PickupFilm

    plan = spread_plans[1]
    film = PickupFilm(width=160, height=120)
    try:
        filmed = pickup(plan, tomato="firm", hold_s=0.2, on_frame=film, frame_dt=0.2)
    finally:
        film.close()
    plain = pickup(plan, tomato="firm", hold_s=0.2)
    assert len(film.frames) > 30 and film.frames[0].shape == (120, 320, 3)
    assert film.frames[-1].std() > 5  # not a black frame
    skip = {"wall_s", "events"}
    for key, value in plain.to_json().items():
        if key not in skip | {"real_time_factor"}:
            assert filmed.to_json()[key] == value, key


def test_same_seed_same_numbers(spread_plans):
    a = perturbed_slice_xy((0.4, 0.1), 7, 0.003)
    assert a == perturbed_slice_xy((0.4, 0.1), 7, 0.003)
    assert np.hypot(a[0] - 0.4, a[1] - 0.1) == pytest.approx(0.003)
    assert a != perturbed_slice_xy((0.4, 0.1), 8, 0.003)


@pytest.mark.parametrize(
    "q, t",
    [
        (np.full((3, 6), np.nan), np.arange(3.0)),
        (np.zeros((3, 5)), np.arange(3.0)),
        (np.zeros((3, 6)), np.array([0.0, 1.0, 1.0])),
    ],
)
def test_bad_paths_raise_one_clear_error(q, t):
    with pytest.raises(ConfigError):
        run_pickup(q, t)


def test_unknown_preset_raises():
    with pytest.raises(ConfigError, match="firm"):
        run_pickup(np.zeros((2, 6)), np.arange(2.0), tomato="overripe")


def test_the_step_times_are_mujocos_to_the_bit():
    """``step_times`` against ``data.time`` of a stepped model (the loop reads its
    schedule by step; a reset of MuJoCo's data stops it)."""
    import mujoco

    from rotclone_sim.physics.pickup import step_times

    model = mujoco.MjModel.from_xml_string(
        '<mujoco><option timestep="0.002"/><worldbody><body><freejoint/>'
        '<geom size="0.01"/></body></worldbody></mujoco>'
    )
    data = mujoco.MjData(model)
    times = step_times(model.opt.timestep, 6000)
    seen = []
    for _ in times:
        seen.append(data.time)
        mujoco.mj_step(model, data)
    np.testing.assert_array_equal(times, seen)
    assert times[-1] != 5999 * 0.002  # adding one at a time is not the product


def test_the_reference_along_a_run_is_its_reading_at_each_time():
    """``_Reference.along`` (the whole run's schedule at once) against ``at`` per time, to
    the bit: before, on and after the path, at its knots and between."""
    from rotclone_sim.physics.pickup import _Reference

    rng = np.random.default_rng(5)
    t_ref = np.cumsum(rng.uniform(0.01, 0.05, 40)) - 0.01
    t_ref -= t_ref[0]
    reference = _Reference(rng.normal(0, 1, (40, 6)), t_ref)
    taus = np.concatenate([rng.uniform(-0.3, t_ref[-1] + 0.3, 500), t_ref, [0.0, -1e-9]])
    q, qdot, on = reference.along(taus)
    for i, tau in enumerate(taus):
        want_q, want_qdot, want_on = reference.at(tau)
        np.testing.assert_array_equal(q[i], want_q)
        np.testing.assert_array_equal(qdot[i], want_qdot)
        assert on[i] == want_on
    assert on.any() and not on.all()
