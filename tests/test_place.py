"""The place phase (``motion.place``), the outcome ``placed`` (``physics.place``) and its
controls on the fork rig (``physics.rig_place``, docs/physics.md "Pick and place").

The rig runs: the shipped tilt take, carried to a plate beside the board and turned
vertical above it, places the firm and the ripe slice (on the plate, off the fork, still)
within a centimetre of the target; the slice leaves the fork not before the turn at which
its weight's share along the tines beats the grip (the static model) and near the turn at
which a rigid slice sliding from there leaves the tips (the sliding model, checked against
a stepped integration). Controls: a 45 deg turn
keeps the firm slice on the fork (the static model holds it to 59 deg); a slice that the
fork never carried is not placed even when it rests on the plate, at the target, at rest.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

from rotclone_sim.errors import ConfigError
from rotclone_sim.models.tomato import get_preset
from rotclone_sim.motion.place import PLACE_LEAD, PlaceMotion, place_path
from rotclone_sim.motion.takes import min_jerk
from rotclone_sim.physics.place import (
    RELEASED_FRACTION,
    RESTING_FRACTION,
    SETTLED_SPEED,
    place_outcome,
    release_turn_deg,
    sliding_release_turn_deg,
)
from rotclone_sim.physics.rig import _take_path
from rotclone_sim.physics.rig_place import PlaceRigRun, run_rig_place
from rotclone_sim.physics.tissue import STANDARD_GRAVITY

TAKE_DEPTH_M = 0.0055
"""The shipped take's pierce below the slice's top [m]: each tine's channel."""


@functools.cache
def _run(preset: str, turn_deg: float = 90.0, **kwargs):
    return run_rig_place(
        PlaceRigRun(get_preset(preset), motion=PlaceMotion(turn_deg=turn_deg), **kwargs)
    )


def test_place_path_carries_turns_and_retreats():
    _, poses, _ = _take_path("tilt")
    offset = (0.05, 0.22)
    t, path, carry = place_path(poses[-1], offset)
    motion = PlaceMotion()
    assert np.allclose(np.diff(t), t[1] - t[0]) and t[-1] == pytest.approx(motion.ends_s[-1])
    assert carry[0] < 1e-3 and np.all(np.diff(carry) >= 0) and carry[-1] == 1.0
    # it starts where the take ended (one sample on), the tines flat and still pointing -x
    assert np.abs(path[0, :3, 3] - poses[-1, :3, 3]).max() < 1e-4
    assert np.allclose(path[0, :3, 2], poses[-1, :3, 2], atol=1e-6)
    # after the turn the tips point straight down, lead_m short of the target along the
    # flat tines, height_m above its centre; the retreat draws them straight up
    turned = np.searchsorted(t, motion.ends_s[2] + 1e-9)
    assert np.allclose(path[turned:, :3, 2], [0.0, 0.0, -1.0], atol=1e-9)
    stop = np.array(offset) + PLACE_LEAD * np.array([1.0, 0.0])
    assert np.allclose(path[turned:, :2, 3], stop, atol=1e-9)
    assert path[turned, 2, 3] == pytest.approx(motion.height_m)
    assert path[-1, 2, 3] == pytest.approx(motion.height_m + motion.retreat_m)
    # the tines turn about the tip in the vertical plane through them: no yaw, no roll
    assert np.allclose(path[:, 1, 2], 0.0, atol=1e-9)


def test_place_path_turns_only_as_far_as_asked():
    _, poses, _ = _take_path("tilt")
    _, path, _ = place_path(poses[-1], (0.0, 0.22), PlaceMotion(turn_deg=45.0))
    below = np.degrees(np.arcsin(-path[-1, 2, 2]))
    assert below == pytest.approx(45.0)


@pytest.mark.parametrize(
    "kwargs", [{"turn_deg": 120.0}, {"turn_s": 0.0}, {"height_m": -0.01}, {"lead_m": np.nan}]
)
def test_place_motion_refuses_bad_figures(kwargs):
    with pytest.raises(ConfigError):
        PlaceMotion(**kwargs)


def test_plate_overlapping_the_board_is_refused():
    with pytest.raises(ConfigError, match="plate_offset"):
        PlaceRigRun(get_preset("firm"), plate_offset=(0.0, 0.1))


def test_the_rule_in_its_order():
    rest = (1.0, 0.0, 0.0)
    assert place_outcome(False, 1.0, 0.0, rest, 0.0) == "placed"
    assert place_outcome(True, 1.0, 0.0, rest, 0.0) == "unstable"
    assert place_outcome(False, 0.5, 0.0, rest, 0.0) == "not_carried"
    assert place_outcome(False, 1.0, RELEASED_FRACTION, rest, 0.0) == "kept"
    assert place_outcome(False, 1.0, 0.0, (RESTING_FRACTION - 0.01, 0.0, 0.0), 0.0) == "off_plate"
    assert place_outcome(False, 1.0, 0.0, (1.0, 0.0, RELEASED_FRACTION), 0.0) == "off_plate"
    assert place_outcome(False, 1.0, 0.0, (0.0, 1.0, 0.0), 0.0) == "off_plate"
    assert place_outcome(False, 1.0, 0.0, rest, 2 * SETTLED_SPEED) == "moving"


@pytest.mark.physics
@pytest.mark.parametrize("preset", ["firm", "ripe"])
def test_the_turn_places_the_slice(preset):
    r = _run(preset)
    assert r.pickup.outcome == "held" and r.carried_before >= 0.99
    assert r.outcome == "placed", r.to_json()
    assert r.carried_fraction == 0.0  # no link left, no fork contact
    assert r.plate_support == pytest.approx(1.0, abs=0.02) and r.board_support == 0.0
    assert r.landing_error_m < 0.01
    assert r.tilt_deg < 5.0 and not r.face_down and not r.folded
    assert not r.warnings


def _slid_off_by_steps(preset, channel_m: float, motion: PlaceMotion, h: float = 1e-5):
    """The sliding model by fixed steps (semi-implicit Euler), for the test: the turn
    [deg] at which the stuck-then-sliding slice has slid ``channel_m`` (None: never). Its
    grip is the static angle's, ``g sin(beta*)`` per unit mass at the full channel."""
    stick = np.radians(release_turn_deg(preset, channel_m))
    grip = STANDARD_GRAVITY * np.sin(stick)  # per unit mass at the full channel [m/s^2]
    s = v = 0.0
    for t in np.arange(0.0, motion.turn_s + motion.hold_s, h):
        beta = np.radians(motion.turn_deg) * min_jerk(min(t / motion.turn_s, 1.0))
        a = STANDARD_GRAVITY * np.sin(beta) - grip * (channel_m - s) / channel_m
        if v > 0.0 or a > 0.0:
            v += a * h
            s += v * h
        if s >= channel_m:
            return float(np.degrees(beta))
    return None


@pytest.mark.parametrize("preset", ["firm", "ripe"])
def test_the_sliding_model_agrees_with_a_stepped_integration(preset):
    motion, slice_ = PlaceMotion(), get_preset(preset)
    got = sliding_release_turn_deg(slice_, TAKE_DEPTH_M, motion)
    assert got == pytest.approx(_slid_off_by_steps(slice_, TAKE_DEPTH_M, motion), abs=0.05)
    # it slides off only after it has come unstuck, and the firm slice stays on at 45 deg
    assert release_turn_deg(slice_, TAKE_DEPTH_M) < got < motion.turn_deg
    assert (
        sliding_release_turn_deg(get_preset("firm"), TAKE_DEPTH_M, PlaceMotion(turn_deg=45.0))
        is None
    )


@pytest.mark.physics
@pytest.mark.parametrize("preset", ["firm", "ripe"])
def test_the_slice_leaves_the_fork_as_the_sliding_model_says(preset):
    """Not before its weight's share along the tines beats the grip (the static model, of
    the channel the turn met); then as a rigid slice sliding along the tines would
    (``sliding_release_turn_deg``: firm 62 deg, ripe 21 deg at the channels measured).
    What that model leaves out (the slice swings on the tines, its links are damped springs)
    may move the angle 10 deg either way."""
    r = _run(preset)
    motion = PlaceMotion()
    assert r.release_turn_deg is not None and r.release_s is not None
    assert 0.0 < r.release_s < motion.turn_s
    # the channels the turn met are the pierce's (5.25 mm measured)
    assert abs(r.channel_at_turn_m - TAKE_DEPTH_M) < 0.0005
    assert r.release_turn_deg >= r.static_release_deg
    predicted = sliding_release_turn_deg(get_preset(preset), r.channel_at_turn_m, motion)
    assert predicted is not None
    assert abs(r.release_turn_deg - predicted) <= 10.0, (r.release_turn_deg, predicted)


@pytest.mark.physics
def test_a_45_degree_turn_keeps_the_firm_slice():
    """Negative control: at 45 deg the weight's share along the tines (0.71) is below the
    firm grip's share (0.86, release at 59 deg), so the laws hold it on the fork."""
    assert release_turn_deg(get_preset("firm"), TAKE_DEPTH_M) > 45.0 + 10.0
    r = _run("firm", 45.0)
    assert r.outcome == "kept"
    assert r.carried_fraction == pytest.approx(1.0, abs=0.05)
    assert r.plate_support == 0.0 and r.release_s is None


@pytest.mark.physics
def test_a_slice_the_fork_never_carried_is_not_placed():
    """Negative control: the slice starts on the plate at the target and the fork hovers
    1 cm above the board through the whole take: at the end the slice rests on the plate,
    off the fork, still, on target - everything placed asks but having been carried."""
    r = _run("firm", slice_on_plate=True, depth_m=-0.01)
    assert r.pickup.outcome == "missed" and r.carried_before == 0.0
    assert r.outcome == "not_carried"
    supports = (r.plate_support, r.board_support, r.table_support)
    assert place_outcome(False, 1.0, r.carried_fraction, supports, r.max_speed_m_s) == "placed"
    assert r.landing_error_m < 0.001


@pytest.mark.parametrize("channel_m", [float("nan"), float("inf"), -0.001])
def test_a_channel_that_is_no_length_is_refused_in_one_line(channel_m):
    with pytest.raises(ValueError, match="channel_m = .*finite length >= 0"):
        sliding_release_turn_deg(get_preset("firm"), channel_m, PlaceMotion())
    with pytest.raises(ValueError, match="channel_m = .*finite length >= 0"):
        release_turn_deg(get_preset("firm"), channel_m)  # was NaN for NaN
