"""The planner's failure reasons against a brute-force labeller written here, independently.

The labeller follows README "Checks, in order" literally: IK at every waypoint of a rotation
(``ur5_ik``, the numpy reference, where the planner calls the compiled kernel), then per
start branch the tracked path's joint limits, speeds, and MuJoCo contacts at every executed
sample (the numpy reference walk of the closed-form tracker over the reference's solutions at
every recorded sample).
"""

from __future__ import annotations

import numpy as np
import pytest

from rotclone_sim.constants import SLICE_CENTER_Z
from rotclone_sim.kinematics.tracking import walk_reference
from rotclone_sim.kinematics.ur5_ik import ur5_ik
from rotclone_sim.planning import Planner, PlannerConfig

GRID = [(x, y) for x in np.arange(-0.6, 0.61, 0.2) for y in np.arange(-0.6, 0.61, 0.2)]
NAMED = [(0.6, 0.325), (-0.35, 0.0), (-0.175, 0.125), (-0.175, -0.125)]
"""The cells of issue 9: unreachable late in the path; contacts between waypoints."""
STAGE = {"unreachable": 0, "joint_limit": 1, "speed": 2, "contact": 3, "": 4}


def brute_force_reasons(planner: Planner, xy: tuple[float, float]) -> list[tuple]:
    """Per rotation: (feasible, reason, cost rounded to 1e-6 rad or None)."""
    spec, checker = planner.spec, planner.checker
    checker.set_slice_xy(xy)
    center = np.array([xy[0], xy[1], SLICE_CENTER_Z])
    wp_samples = np.searchsorted(planner.trajectory.t, planner.waypoints.t)
    out = []
    for theta in planner.thetas:
        W = planner.waypoints.placed(center, theta)
        solutions, valid = ur5_ik(W @ planner.T_tip_flange)  # (T, 8, 6)
        if not valid.any(axis=-1).all():
            out.append((False, "unreachable", None))
            continue
        dense = planner.trajectory.placed(center, theta)
        starts = np.where(valid[0][:, None], solutions[0], np.nan)
        step = planner.tracker.max_joint_step
        tracked = walk_reference(solutions[None], valid[None], starts[None], step)
        executed = walk_reference(
            *(a[None] for a in ur5_ik(dense @ planner.T_tip_flange)), starts[None], step
        )
        labels = []
        for b in range(8):
            if not valid[0, b]:
                continue
            q = tracked.q[0, b]
            if tracked.failed_at[0, b] >= 0:
                labels.append(("speed", None, b))
                continue
            cost = round(float(np.linalg.norm(np.diff(q, axis=0), axis=1).sum()), 6)
            shifts = np.arange(-2, 3)[:, None] * 2 * np.pi
            fits = (q.min(0) + shifts >= spec.lower) & (q.max(0) + shifts <= spec.upper)
            if not fits.any(axis=0).all():
                labels.append(("joint_limit", cost, b))
                continue
            speed = np.abs(np.diff(q, axis=0)) / np.diff(planner.waypoints.t)[:, None]
            if (speed > spec.max_velocity).any() or executed.failed_at[0, b] >= 0:
                labels.append(("speed", cost, b))
                continue
            hits = [s for s, c in enumerate(executed.q[0, b]) if checker.contacts(c)]
            if hits:
                pair = checker.contacts(executed.q[0, b, hits[0]])[0]
                assert np.searchsorted(wp_samples, hits[0], side="right") - 1 >= 0
                labels.append((_kind(pair), cost, b))
            else:
                labels.append(("", cost, b))
        reason, cost, _ = min(
            labels,
            key=lambda r: (
                -STAGE["contact" if r[0].endswith("collision") else r[0]],
                np.inf if r[1] is None else r[1],
                r[2],
            ),
        )
        out.append((reason == "", reason, cost if reason == "" else None))
    return out


def _kind(pair: tuple[str, str]) -> str:
    if {"table", "board"} & set(pair):
        return "table_collision"
    return "slice_collision" if "slice_proxy" in pair else "self_collision"


@pytest.mark.slow
@pytest.mark.parametrize("rotations", [1, 4])
def test_summaries_equal_the_brute_force_labeller(pickup_trajectory, rotations):
    planner = Planner(pickup_trajectory, PlannerConfig(rotations=rotations))
    for xy in GRID + NAMED:
        got = [
            (s.feasible, s.reason, None if s.cost is None else round(s.cost, 6))
            for s in planner.best_per_rotation(xy)
        ]
        assert got == brute_force_reasons(planner, xy), xy


def test_a_late_waypoint_without_ik_makes_the_cell_unreachable(planner1):
    """(0.6, 0.325): 8 starts, 4 branches from waypoint 19 and none from waypoint 30."""
    W = planner1.world_tip_poses((0.6, 0.325))[0]
    n_valid = ur5_ik(W @ planner1.T_tip_flange)[1].sum(-1)
    assert n_valid[0] == 8 and n_valid[19] == 4 and n_valid[30] == 0
    verdicts = planner1.plan((0.6, 0.325)).candidates
    assert {(v.reason, v.waypoint) for v in verdicts} == {("unreachable", 30)}


def test_contact_between_waypoints_rules_out_the_old_best(planner1):
    """(-0.6, 0.35): a candidate free at every waypoint puts wrist 1 into the table between
    waypoints 30 and 31 of its executed path; the planner does not pick it. (The take of
    physics model 2 had the case at (-0.55, 0.35); with the earlier, smaller collision
    geoms at (-0.35, 0): upper arm against wrist 2.)"""
    xy = (-0.6, 0.35)
    old = next(v for v in planner1.plan(xy).candidates if v.waypoint == 30)
    assert old.reason == "table_collision" and "wrist_1" in old.detail
    assert planner1.checker.first_collision(old.q) is None  # the waypoint-only verdict
    _, executed = planner1.dense_path(xy, old)
    assert any(planner1.checker.contacts(q) for q in executed)
    best = planner1.plan(xy).best
    assert best is None or (best.rotation_index, best.start_index) != (0, old.start_index)
