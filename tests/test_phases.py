"""Demo phases: the sidecar field, its validation, how it travels and is resampled."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from rotclone_sim.authoring.demo_takes import KINDS, record_scripted_demo, take_phases
from rotclone_sim.constants import SHIPPED_DEMOS
from rotclone_sim.errors import DemoError
from rotclone_sim.motion.demonstration import Demonstration
from rotclone_sim.motion.phases import Phases
from rotclone_sim.motion.trajectory import TaskTrajectory

GOOD = [
    {"name": "approach", "until_s": 0.03},
    {"name": "pierce", "until_s": 0.05, "max_eps_m": 0.002, "max_delta_deg": 0.0},
    {"name": "lift", "until_s": 0.08, "max_delta_deg": 1.5},
]
"""Phases of the 5-sample recording ``take.csv`` (t = 0, 0.02, .., 0.08 s)."""


@pytest.fixture
def take(tmp_path: Path) -> Path:
    """5 samples of the shipped pickup in the slice (t 3.0..3.08 s, re-timed to 0..0.08 s)
    with ``GOOD`` as phases."""
    lines = SHIPPED_DEMOS["tilt"].read_text().splitlines()
    rows = [line.split(",", 1)[1] for line in lines[151:156]]
    path = tmp_path / "take.csv"
    path.write_text(
        "\n".join([lines[0]] + [f"{k / 50.0!r},{r}" for k, r in enumerate(rows)]) + "\n"
    )
    meta = json.loads(SHIPPED_DEMOS["tilt"].with_suffix(".json").read_text())
    meta["phases"] = GOOD
    path.with_suffix(".json").write_text(json.dumps(meta))
    return path


def test_shipped_demos_carry_their_takes_phases() -> None:
    for kind in KINDS:
        phases = Demonstration.from_csv(SHIPPED_DEMOS[kind]).phases
        assert phases is not None and phases.to_json() == take_phases(kind).to_json()
    tilt = take_phases("tilt")
    assert tilt.names == ("approach", "pierce", "tilt", "lift")
    # the tilt ends after its pause; the lift takes the slow peel, the lift and the hold
    np.testing.assert_array_equal(tilt.until_s, [1.7, 2.7, 5.2, 9.2])
    np.testing.assert_array_equal(tilt.max_eps_m, [math.inf, 0.002, 0.002, math.inf])
    np.testing.assert_array_equal(tilt.max_delta_deg, [math.inf, 0, 0, 0])
    assert take_phases("vertical").names == ("approach", "pierce", "lift")


def test_record_demos_writes_the_shipped_sidecars(tmp_path: Path) -> None:
    """The sidecars (phases included) are what ``record-demos`` writes, byte for byte."""
    for kind in KINDS:
        _, sidecar = record_scripted_demo(kind).to_csv(tmp_path / SHIPPED_DEMOS[kind].name)
        assert sidecar.read_bytes() == SHIPPED_DEMOS[kind].with_suffix(".json").read_bytes()


def test_phases_load_travel_and_round_trip(take: Path, tmp_path: Path) -> None:
    demo = Demonstration.from_csv(take)
    assert demo.phases is not None and demo.phases.to_json() == GOOD
    assert demo.phases.names == ("approach", "pierce", "lift")
    np.testing.assert_array_equal(demo.phases.max_eps_m, [math.inf, 0.002, math.inf])
    back = Demonstration.from_csv(demo.to_csv(tmp_path / "again.csv")[0])
    assert back.phases is not None and back.phases.to_json() == GOOD
    trajectory = TaskTrajectory.from_file(take)
    assert trajectory.phases is not None and trajectory.phases.to_json() == GOOD
    assert trajectory.sparsified().phases is trajectory.phases
    # a pose file's optional sidecar holds only the phases
    poses = trajectory.to_pose_csv(tmp_path / "poses.csv")
    assert json.loads(poses.with_suffix(".json").read_text()) == {"phases": GOOD}
    again = TaskTrajectory.from_file(poses)
    assert again.phases is not None and again.phases.to_json() == GOOD
    poses.with_suffix(".json").unlink()
    assert TaskTrajectory.from_file(poses).phases is None


def test_without_phases_the_sidecar_reads_as_before(take: Path) -> None:
    meta = json.loads(take.with_suffix(".json").read_text())
    del meta["phases"]
    take.with_suffix(".json").write_text(json.dumps(meta))
    assert Demonstration.from_csv(take).phases is None
    assert TaskTrajectory.from_file(take).phases is None


def _brute_caps(phases: Phases, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per waypoint, the min caps over the phases of fine samples of its two segments."""
    starts = np.concatenate([[-np.inf], phases.until_s[:-1]])
    ends = np.concatenate([phases.until_s[:-1], [np.inf]])

    def phase_of(s: float) -> int:  # phase k spans (until[k-1], until[k]]
        return next(
            k for k in range(len(phases)) if starts[k] < s <= ends[k] or k == 0 and s <= ends[0]
        )

    eps, delta = np.full(len(t), np.inf), np.full(len(t), np.inf)
    for j in range(len(t) - 1):
        for s in np.linspace(t[j], t[j + 1], 2001)[1:-1]:
            k = phase_of(s)
            for w in (j, j + 1):
                eps[w] = min(eps[w], phases.max_eps_m[k])
                delta[w] = min(delta[w], phases.max_delta_deg[k])
    return eps, delta


@pytest.mark.parametrize(
    "t",
    [
        np.array([0.0, 0.02, 0.04, 0.06, 0.08]),  # waypoints on phase ends
        np.array([0.0, 0.035, 0.08]),  # a phase inside one segment
        np.array([0.0, 0.01, 0.045, 0.07, 0.08]),
    ],
)
def test_caps_at_waypoints_against_brute_force(t: np.ndarray) -> None:
    phases = Phases.from_json(GOOD, "test")
    eps, delta = phases.caps_at(t)
    want_eps, want_delta = _brute_caps(phases, t)
    np.testing.assert_array_equal(eps, want_eps)
    np.testing.assert_array_equal(delta, want_delta)
    # offsets interpolated between waypoints stay inside each phase's caps
    fine = np.linspace(0, 0.08, 801)
    k = phases.index(fine)
    assert (np.interp(fine, t, np.minimum(eps, 1.0)) <= np.minimum(phases.max_eps_m[k], 1.0)).all()
    np.testing.assert_array_equal(
        phases.index([0.0, 0.03, 0.0301, 0.05, 0.08, 9.0]), [0, 0, 1, 1, 2, 2]
    )


def _with(k: int, **item) -> list:
    phases = [dict(p) for p in GOOD]
    phases[k] = {key: v for key, v in {**phases[k], **item}.items() if v is not None}
    return phases


# (case, phases value, text the message must hold besides the file name)
BAD = [
    ("not a list", {"name": "pierce"}, "field 'phases'"),
    ("empty", [], "field 'phases'"),
    ("not an object", [GOOD[0], 3, GOOD[2]], "field 'phases[1]'"),
    ("unknown key", _with(1, max_eps=0.002), "'phases[1]': unknown key 'max_eps'"),
    ("no name", _with(0, name=None), "'phases[0]': key 'name' missing"),
    ("no until", _with(2, until_s=None), "'phases[2]': key 'until_s' missing"),
    ("empty name", _with(1, name=" "), "'phases[1].name'"),
    ("name number", _with(1, name=4), "'phases[1].name'"),
    ("until text", _with(1, until_s="0.05"), "'phases[1].until_s'"),
    ("until bool", _with(1, until_s=True), "'phases[1].until_s'"),
    ("until nan", _with(1, until_s=math.nan), "'phases[1].until_s'"),
    ("negative eps", _with(1, max_eps_m=-0.001), "'phases[1].max_eps_m'"),
    ("negative delta", _with(2, max_delta_deg=-1), "'phases[2].max_delta_deg'"),
    ("nan eps", _with(1, max_eps_m=math.nan), "'phases[1].max_eps_m'"),
    ("inf delta", _with(1, max_delta_deg=math.inf), "'phases[1].max_delta_deg'"),
    ("unordered", _with(1, until_s=0.02), "'phases[1].until_s'"),
    ("repeated time", _with(1, until_s=0.03), "'phases[1].until_s'"),
    ("short", _with(2, until_s=0.07), "'phases[2].until_s'"),
    ("before start", _with(0, until_s=0.0), "'phases[0].until_s'"),
    (
        "starts at end",
        [GOOD[0], _with(1, until_s=0.08)[1], _with(2, until_s=0.09)[2]],
        "'phases[2]'",
    ),
    (
        "after end",
        [*GOOD[:2], _with(2, until_s=0.1)[2], {"name": "y", "until_s": 0.2}],
        "'phases[3]'",
    ),
]


@pytest.mark.parametrize(("case", "value", "needle"), BAD, ids=[b[0] for b in BAD])
def test_bad_phases_raise_one_error_naming_the_field(take, case, value, needle) -> None:
    sidecar = take.with_suffix(".json")
    meta = json.loads(sidecar.read_text())
    meta["phases"] = value
    sidecar.write_text(json.dumps(meta))
    with pytest.raises(DemoError) as info:
        Demonstration.from_csv(take)
    message = str(info.value)
    assert str(sidecar) in message and needle in message, f"{case}: {message!r}"
    assert ";" in message  # and how to fix it
    # the same value in a pose file's sidecar
    poses = _small_trajectory().to_pose_csv(take.with_name("poses.csv"))
    assert TaskTrajectory.from_file(poses).phases is None
    pose_sidecar = poses.with_suffix(".json")
    pose_sidecar.write_text(json.dumps({"phases": value}))
    with pytest.raises(DemoError) as info:
        TaskTrajectory.from_file(poses)
    assert str(pose_sidecar) in str(info.value) and needle in str(info.value)


def _small_trajectory() -> TaskTrajectory:
    """Five poses at t = 0, 0.02, .., 0.08 s, no phases."""
    return TaskTrajectory(np.arange(5) / 50.0, np.broadcast_to(np.eye(4), (5, 4, 4)).copy())


def test_phases_built_in_code_are_checked() -> None:
    with pytest.raises(DemoError, match="phases\\[1\\].until_s"):
        Phases(("a", "b"), [1.0, 0.5], [np.inf, np.inf], [np.inf, np.inf])
    with pytest.raises(DemoError, match="must"):
        Phases(("a",), [1.0, 2.0], [np.inf], [np.inf])
    demo = Demonstration.from_csv(SHIPPED_DEMOS["vertical"])
    with pytest.raises(DemoError, match="Demonstration: field 'phases\\[1\\]'"):
        Demonstration(
            demo.t[:10],
            demo.q[:10],
            demo.robot,
            demo.slice_center,
            demo.T_flange_mount,
            phases=demo.phases,
        )
