"""Pick and place on the UR5 (``rotclone pickup --place X,Y``): the shipped place take, its
place part retargeted to a plate on the table (``TaskTrajectory.with_place_target``), planned
and run in physics; and the one-line errors of a plate it cannot reach, a plate on the
board, a take without a place phase and a slice the take cannot release."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from rotclone_sim.cli.main import main
from rotclone_sim.constants import SHIPPED_DEMOS
from rotclone_sim.errors import ConfigError, DemoError
from rotclone_sim.models.tomato import get_preset
from rotclone_sim.motion.place import PLACE_LEAD, PlaceMotion
from rotclone_sim.motion.trajectory import TaskTrajectory
from rotclone_sim.physics.place import sliding_release_turn_deg
from rotclone_sim.planning.registry import PlannerChoice
from rotclone_sim.studies import PickupConfig, compare_location, run_pickup_study
from rotclone_sim.studies.place import check_releases, parse_place, place_planner
from rotclone_sim.transforms import rot_z

PLATE = (0.45, -0.20)
SLICE = (0.45, 0.10)


@pytest.fixture(scope="module")
def place_take() -> TaskTrajectory:
    return TaskTrajectory.from_file(SHIPPED_DEMOS["place"])


def test_the_place_take_is_the_tilt_take_then_the_place(place_take):
    tilt = TaskTrajectory.from_file(SHIPPED_DEMOS["tilt"])
    n = len(tilt.t)
    np.testing.assert_array_equal(place_take.T_slice_tip[:n], tilt.T_slice_tip)
    assert place_take.carry is not None and place_take.place_offset is not None
    assert np.all(place_take.carry[:n] == 0.0) and place_take.carry[-1] == 1.0
    assert np.all(np.diff(place_take.carry) >= -1e-9)  # the recorded IK's jitter
    assert place_take.phases is not None
    assert place_take.phases.names[-3:] == ("carry", "turn", "release")
    assert np.all(place_take.phases.max_delta_deg[-3:] == 0.0)  # the tube never tilts there


@pytest.mark.parametrize("theta", [0.0, 1.0, 2.5])
def test_the_place_part_lands_at_the_target_for_every_rotation(place_take, theta):
    """After the carry the tips sit lead_m from the plate target along the flat tines (as
    turned by theta), wherever the slice was and however the take is turned."""
    center = np.array([*SLICE, 0.016])
    W = place_take.with_place_target(PLATE).placed(center, theta)
    motion = PlaceMotion()
    k = np.searchsorted(place_take.t - place_take.t[0], 9.2 + motion.ends_s[2] + 1e-9)
    along = rot_z(theta) @ np.array([-1.0, 0.0, 0.0])  # the flat tines, turned
    np.testing.assert_allclose(W[k, :2, 3], np.array(PLATE) - PLACE_LEAD * along[:2], atol=1e-6)
    np.testing.assert_allclose(W[k, :3, 2], [0.0, 0.0, -1.0], atol=1e-9)
    # the pick part is the plain clone: the same as without a place target
    np.testing.assert_array_equal(W[:460], place_take.placed(center, theta)[:460])


def test_a_pickup_take_is_not_moved(place_take):
    tilt = TaskTrajectory.from_file(SHIPPED_DEMOS["tilt"])
    assert tilt.slice_frame_poses(SLICE, 0.3) is tilt.T_slice_tip
    assert place_take.slice_frame_poses(SLICE, 0.3) is place_take.T_slice_tip  # no target
    with pytest.raises(DemoError, match="no place phase"):
        tilt.with_place_target(PLATE)


def test_place_flag_parsing():
    assert parse_place("") is None and parse_place("0.45,-0.2") == (0.45, -0.2)
    for bad in ("0.45", "a,b", "1,2,3", "nan,0"):
        with pytest.raises(ConfigError, match="X,Y"):
            parse_place(bad)


def test_a_plate_on_the_board_is_refused():
    with pytest.raises(ConfigError, match="overlaps the board"):
        place_planner(PlannerChoice(), "firm", SLICE, (0.45, -0.05))


def test_a_slice_the_take_cannot_release_is_refused():
    """A slice whose grip holds it on vertical tines: four times the firm modulus."""
    planner, preset, _ = place_planner(PlannerChoice(), "firm", SLICE, PLATE)
    strong = dataclasses.replace(get_preset("firm"), tissue_modulus=2.0e6)
    with pytest.raises(ConfigError, match="cannot release"):
        check_releases(planner, strong, 0.0055)
    check_releases(planner, preset, 0.0055)  # the firm slice itself releases


def test_an_unreachable_plate_is_one_line(capsys):
    assert main(["pickup", "--place", "0.45,-1.0", "--rotations", "4"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no rotation of the pick-and-place take reaches" in err[0]


def test_a_take_without_a_place_phase_is_one_line(capsys):
    code = main(["pickup", "--place", "0.45,-0.2", "--demo", str(SHIPPED_DEMOS["vertical"])])
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no place phase" in err[0]


@pytest.mark.physics
def test_pick_and_place_on_the_ur5(tmp_path):
    study = run_pickup_study(PickupConfig(place="0.45,-0.20"), out=tmp_path / "place.json")
    r = study.place
    assert r is not None and study.result is r.pickup
    assert r.pickup.outcome == "held"
    assert r.outcome == "placed", r.to_json()
    assert r.landing_error_m < 0.01 and not r.face_down and r.tilt_deg < 5.0
    # the release as on the rig: not before the static angle, near the sliding model's
    assert r.release_turn_deg is not None and r.release_turn_deg >= r.static_release_deg
    sliding = sliding_release_turn_deg(get_preset("firm"), r.channel_at_turn_m, PlaceMotion())
    assert sliding is not None and abs(r.release_turn_deg - sliding) <= 10.0
    assert "place: placed" in study.text and (tmp_path / "place.json").is_file()


@pytest.mark.physics
def test_compare_runs_each_rotation_as_a_pick_and_place(tmp_path):
    config = PickupConfig(place="0.45,-0.20", planner=PlannerChoice(rotations=1))
    compared = compare_location(config, tmp_path, workers=1, progress=False)
    (outcome,) = compared.outcomes
    assert outcome.place is not None and outcome.result is outcome.place.pickup
    assert outcome.place.outcome == "placed"
    assert "1/1 feasible rotations placed it" in compared.text
    row = json.loads((tmp_path / "compare.json").read_text())["rotations"][0]
    assert row["place_outcome"] == "placed" and row["landing_error_m"] < 0.01


@pytest.mark.slow
@pytest.mark.parametrize("name", ["tube", "freeyaw"])
def test_every_planner_plans_the_place_part_at_the_plate(name):
    """The tube and free-yaw planners build their own executed poses: they take the place
    target too (the last tip lead_m from the plate's centre, the tube within its 2 mm cap
    of the turn and release phases)."""
    planner, _, _ = place_planner(PlannerChoice(planner=name), "firm", SLICE, PLATE)
    plan = planner.plan(SLICE)
    assert plan.best is not None
    tip = planner.tip_positions(plan.path_q[-1:])[0]
    assert abs(float(np.linalg.norm(tip[:2] - np.array(PLATE))) - PLACE_LEAD) < 0.0025


@pytest.mark.slow
def test_the_demo_places_too(tmp_path):
    argv = ["demo", "--place", "0.45,-0.20", "--rotations", "1", "--width", "64"]
    argv += ["--height", "48", "--workers", "1", "--no-progress", "--out", str(tmp_path)]
    assert main(argv) == 0
    doc = json.loads((tmp_path / "place.json").read_text())
    assert doc["outcome"] == "placed" and doc["pickup"]["outcome"] == "held"
    assert (tmp_path / "pickup.mp4").stat().st_size > 1000


def test_the_strip_refuses_a_place(tmp_path, capsys):
    assert main(["strip", "--place", "0.45,-0.2", "--out", str(tmp_path / "s.png")]) == 2
    assert "rotclone pickup --place" in capsys.readouterr().err
