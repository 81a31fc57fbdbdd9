"""Pickups in physics on the other arms of ``studies.plan.PICKUP_ROBOTS``: the plan at a
reachable cell executed by the arm's own MJCF and servos (``physics.pickup.pickup``, the
arm read from the plan) holds both presets, the servos track it, the forces balance and
MuJoCo raises no warning."""

from __future__ import annotations

import pytest

from rotclone_sim.physics.pickup import pickup
from rotclone_sim.studies.plan import PlannerChoice

pytestmark = pytest.mark.physics

CELLS = {"ur3": (0.3, 0.1), "ur5e": (0.45, 0.1), "ur10": (0.6, 0.1), "niryo_one": (0.0, 0.33)}
"""A reachable cell of each arm (the Niryo One's: beside its own recording)."""
TRACKING_RAD = 0.05
"""The servos follow the plan within this [rad]: a bound on a servo that tracks, far from the
Panda's 1.6 rad that does not (measured: 0.0026-0.0028 on the UR arms, 0.016 on the Niryo
One)."""


@pytest.fixture(scope="module", params=sorted(CELLS))
def plan(request):
    return PlannerChoice(robot=request.param, rotations=16).build().plan(CELLS[request.param])


@pytest.mark.parametrize("tomato", ["firm", "ripe"])
def test_the_arm_picks_the_slice_up(plan, tomato):
    assert plan.best is not None
    r = pickup(plan, tomato)
    assert r.outcome == "held" and not r.warnings
    assert r.max_tracking_error_rad < TRACKING_RAD
    assert r.balance.net_ratio == pytest.approx(1.0, abs=0.05)
    assert r.fork_penetration_m <= 0.001


def test_compare_runs_every_rotation_on_the_plans_arm():
    """``rotclone compare`` on the UR3: each feasible rotation runs on the UR3 (it once ran
    the UR3's joint path on the UR5, whose fork then missed the slice by 25-44 cm)."""
    from rotclone_sim.studies.rotations import compare_rotations

    planner = PlannerChoice(robot="ur3", rotations=8).build()
    outcomes = compare_rotations(planner, CELLS["ur3"], workers=1)
    assert outcomes and all(o.result.outcome == "held" for o in outcomes)
    assert max(o.result.slice_to_tip_m for o in outcomes) < 0.05
