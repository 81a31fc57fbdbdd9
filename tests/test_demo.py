"""Demonstration files: round trip, validation messages, the shipped recordings."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from rotclone_sim.authoring.demo_takes import (
    DEFAULT_SLICE_CENTER,
    record_scripted_demo,
    scripted_tip_trajectory,
)
from rotclone_sim.constants import SHIPPED_DEMOS
from rotclone_sim.errors import DemoError
from rotclone_sim.kinematics import niryo_one as nk
from rotclone_sim.models.robots import NIRYO_ONE
from rotclone_sim.motion.demonstration import Demonstration
from rotclone_sim.transforms import rotation_angle_between


@pytest.fixture(scope="module")
def shipped() -> dict[str, Demonstration]:
    return {kind: Demonstration.from_csv(path) for kind, path in SHIPPED_DEMOS.items()}


def _small_demo() -> Demonstration:
    t = np.arange(5) / 50.0
    q = np.linspace([0.1, -0.5, 0.3, 0.0, -1.0, 0.2], [0.2, -0.4, 0.4, 0.1, -0.9, 0.3], 5)
    return Demonstration(
        t,
        q,
        "niryo_one",
        DEFAULT_SLICE_CENTER,
        NIRYO_ONE.T_flange_mount,
        kind="tilt",
        description="test",
    )


@pytest.fixture
def good_file(tmp_path: Path) -> Path:
    path, _ = _small_demo().to_csv(tmp_path / "take.csv")
    return path


def test_round_trip_is_exact(tmp_path: Path) -> None:
    demo = _small_demo()
    csv_path, json_path = demo.to_csv(tmp_path / "sub" / "take.csv")
    assert json_path == tmp_path / "sub" / "take.json"
    back = Demonstration.from_csv(csv_path)
    for name in ("t", "q", "slice_center", "T_flange_mount"):
        np.testing.assert_array_equal(getattr(back, name), getattr(demo, name))
    assert (back.robot, back.kind, back.description) == ("niryo_one", "tilt", "test")
    assert back.source == csv_path
    assert back.rate_hz == pytest.approx(50.0)


def _edit_row(path: Path, row: int, column: int, text: str) -> None:
    lines = path.read_text().splitlines()
    fields = lines[row].split(",")
    fields[column] = text
    lines[row] = ",".join(fields)
    path.write_text("\n".join(lines) + "\n")


def _edit_sidecar(path: Path, **changes) -> None:
    sidecar = path.with_suffix(".json")
    meta = json.loads(sidecar.read_text())
    for key, value in changes.items():
        if value is None:
            del meta[key]
        else:
            meta[key] = value
    sidecar.write_text(json.dumps(meta))


def _drop_last_field(path: Path, row: int) -> None:
    lines = path.read_text().splitlines()
    lines[row] = lines[row].rsplit(",", 1)[0]
    path.write_text("\n".join(lines) + "\n")


def _drop_column(path: Path, column: int) -> None:
    rows = [line.split(",") for line in path.read_text().splitlines()]
    path.write_text("\n".join(",".join(r[:column] + r[column + 1 :]) for r in rows) + "\n")


def _rename_header(path: Path, old: str, new: str) -> None:
    lines = path.read_text().splitlines()
    lines[0] = lines[0].replace(old, new)
    path.write_text("\n".join(lines) + "\n")


def _append_column(path: Path) -> None:
    lines = path.read_text().splitlines()
    lines = [lines[0] + ",joint_7"] + [line + ",0.0" for line in lines[1:]]
    path.write_text("\n".join(lines) + "\n")


# (case, how to break the good file, text each message must hold: file, row, field)
MALFORMED = [
    ("no csv", lambda p: p.unlink(), ["take.csv", "not found"]),
    ("no sidecar", lambda p: p.with_suffix(".json").unlink(), ["take.json", "not found"]),
    ("sidecar key", lambda p: _edit_sidecar(p, rate_hz=None), ["take.json", "'rate_hz'"]),
    ("bad json", lambda p: p.with_suffix(".json").write_text("{"), ["take.json", "JSON"]),
    ("robot", lambda p: _edit_sidecar(p, robot="kuka"), ["take.json", "'robot'", "kuka"]),
    ("center", lambda p: _edit_sidecar(p, slice_center=[0, 1]), ["take.json", "slice_center"]),
    (
        "mount",
        lambda p: _edit_sidecar(p, T_flange_mount=np.full((4, 4), 2.0).tolist()),
        ["take.json", "T_flange_mount", "rigid"],
    ),
    ("rate", lambda p: _edit_sidecar(p, rate_hz=25.0), ["take.json", "'rate_hz'", "take.csv"]),
    ("missing column", lambda p: _drop_column(p, 3), ["take.csv", "header", "'joint_3'"]),
    ("no time", lambda p: _rename_header(p, "t,", "time,"), ["take.csv", "header", "'t'"]),
    ("extra joint", _append_column, ["take.csv", "header", "'joint_7'", "7 joint"]),
    ("short row", lambda p: _edit_row(p, 3, 6, ""), ["take.csv", "row 3", "'joint_6'"]),
    ("few fields", lambda p: _drop_last_field(p, 2), ["take.csv", "row 2", "6 fields"]),
    ("text", lambda p: _edit_row(p, 2, 4, "abc"), ["take.csv", "row 2", "'joint_4'", "number"]),
    ("nan", lambda p: _edit_row(p, 4, 1, "nan"), ["take.csv", "row 4", "'joint_1'", "finite"]),
    ("inf", lambda p: _edit_row(p, 1, 2, "-inf"), ["take.csv", "row 1", "'joint_2'", "finite"]),
    ("time order", lambda p: _edit_row(p, 4, 0, "0.04"), ["take.csv", "row 4", "'t'", "increase"]),
    ("limit", lambda p: _edit_row(p, 3, 2, "1.0"), ["take.csv", "row 3", "'joint_2'", "range"]),
    (
        "one row",
        lambda p: p.write_text("\n".join(p.read_text().splitlines()[:2]) + "\n"),
        ["take.csv", "1 data row", "at least 2"],
    ),
]


@pytest.mark.parametrize(("case", "breaker", "needles"), MALFORMED, ids=[m[0] for m in MALFORMED])
def test_malformed_file_raises_one_demo_error(good_file, case, breaker, needles) -> None:
    breaker(good_file)
    with pytest.raises(DemoError) as info:
        Demonstration.from_csv(good_file)
    message = str(info.value)
    for needle in needles:
        assert needle in message, f"{case}: {needle!r} not in {message!r}"
    assert ";" in message  # every message ends with how to fix it


def test_shipped_recordings_timing_and_limits(shipped) -> None:
    for kind, demo in shipped.items():
        assert demo.robot == "niryo_one" and demo.kind == kind
        np.testing.assert_allclose(np.diff(demo.t), 0.02, atol=1e-12)
        assert demo.t[0] == 0.0 and demo.rate_hz == pytest.approx(50.0)
        np.testing.assert_array_equal(demo.slice_center, DEFAULT_SLICE_CENTER)
        np.testing.assert_array_equal(demo.T_flange_mount, NIRYO_ONE.T_flange_mount)
        assert np.all(demo.q > NIRYO_ONE.lower) and np.all(demo.q < NIRYO_ONE.upper)
        speed = np.abs(np.diff(demo.q, axis=0)) / np.diff(demo.t)[:, None]
        assert np.all(speed < 0.95 * NIRYO_ONE.max_velocity)


def test_shipped_recordings_reproduce_the_scripted_tip_path(shipped) -> None:
    for kind, demo in shipped.items():
        t, T_slice_tip = scripted_tip_trajectory(kind)
        np.testing.assert_array_equal(demo.t, t)
        T = nk.tip_pose(demo.q)
        T[:, :3, 3] -= demo.slice_center
        assert np.abs(T[:, :3, 3] - T_slice_tip[:, :3, 3]).max() < 1e-6
        assert rotation_angle_between(T[:, :3, :3], T_slice_tip[:, :3, :3]).max() < 1e-5


def test_tilt_ends_with_tines_along_minus_x_face_up(shipped) -> None:
    T_end = nk.tip_pose(shipped["tilt"].q[-1])
    np.testing.assert_allclose(T_end[:3, 2], [-1, 0, 0], atol=1e-6)
    np.testing.assert_allclose(T_end[:3, 1], [0, 0, 1], atol=1e-6)


def test_shipped_recordings_are_what_the_script_records(shipped) -> None:
    for kind, demo in shipped.items():
        np.testing.assert_allclose(record_scripted_demo(kind).q, demo.q, atol=1e-9)


def test_shipped_recordings_have_no_collisions_in_the_niryo_scene(shipped) -> None:
    """The planner's contact rule on the Niryo: only the fork head may touch the slice."""
    from rotclone_sim.planning.collision import CollisionChecker

    checker = CollisionChecker("niryo_one")
    for demo in shipped.values():
        checker.set_slice_xy(tuple(demo.slice_center[:2]))
        assert checker.first_collision(demo.q) is None, demo.kind


def _withdrawal_m(T_tip: np.ndarray) -> float:
    """Sum of the tip steps back along the tines' axis (toward the roots) [m], T_tip (T, 4, 4):
    each step projected on the mean of its two ends' tine axes."""
    step = np.diff(T_tip[:, :3, 3], axis=0)
    axis = T_tip[:-1, :3, 2] + T_tip[1:, :3, 2]
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    return float(np.clip(-np.einsum("ij,ij->i", step, axis), 0.0, None).sum())


def test_the_tilt_never_draws_the_tines_back_along_their_channels(shipped) -> None:
    """From the pierce's start to the tilt's end (the tines in the flesh) the recorded tips
    move along the tines' normal only. Negative control: the scripted take with the offset's
    x travel taken out, so that the tips rise straight up as in model 7, draws them back by
    over a millimetre."""
    from rotclone_sim.authoring.demo_takes import take_phases
    from rotclone_sim.motion.takes import tilt_offset

    phases = take_phases("tilt")
    ends = dict(zip(phases.names, phases.until_s, strict=True))

    def in_flesh(t: np.ndarray) -> np.ndarray:
        return (t >= ends["approach"]) & (t <= ends["tilt"])

    demo = shipped["tilt"]
    assert _withdrawal_m(nk.tip_pose(demo.q[in_flesh(demo.t)])) < 1e-5

    t, T_script = scripted_tip_trajectory("tilt")
    phi = np.arccos(np.clip(-T_script[:, 2, 2], -1.0, 1.0))
    T_straight_up = T_script.copy()
    T_straight_up[:, 0, 3] -= tilt_offset(phi)[:, 0]
    assert _withdrawal_m(T_straight_up[in_flesh(t)]) > 1e-3


def test_tilt_offset_is_the_integral_of_the_tines_normal() -> None:
    """``tilt_offset`` against a numerical integral of n(phi) dr, r growing as u^2 from 60 deg
    and scaled to a 10 mm rise: the closed form's end offset and its path."""
    from rotclone_sim.motion.takes import TILT_RISE, TILT_RISE_FROM_DEG, tilt_offset

    a = np.radians(TILT_RISE_FROM_DEG)
    phi = np.linspace(0.0, np.pi / 2, 20001)
    u = np.clip((phi - a) / (np.pi / 2 - a), 0.0, 1.0)
    normal = np.stack([-np.cos(phi), np.zeros_like(phi), np.sin(phi)], axis=-1)
    d_r = np.diff(u**2)[:, None] * 0.5 * (normal[1:] + normal[:-1])
    path = np.concatenate([np.zeros((1, 3)), np.cumsum(d_r, axis=0)])
    path *= TILT_RISE / path[-1, 2]
    np.testing.assert_allclose(tilt_offset(phi), path, atol=1e-9)
    np.testing.assert_allclose(tilt_offset(np.pi / 2), [-0.00176, 0.0, TILT_RISE], atol=1e-5)
    np.testing.assert_array_equal(tilt_offset(np.array([0.0, a])), np.zeros((2, 3)))
