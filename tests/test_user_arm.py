"""A user's MJCF arm (``--robot path/to/arm.xml``, ``models.user_arm``): read with its
limits and speeds, refused in one line when malformed, planned from numeric IK starts with
mink tracking, and checked against the closed-form UR5 planner."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from rotclone_sim.cli.main import main
from rotclone_sim.constants import SCENES_DIR
from rotclone_sim.errors import ConfigError
from rotclone_sim.kinematics.ur5_dh import forward
from rotclone_sim.models.robots import get_robot
from rotclone_sim.planning.registry import PlannerChoice

# The UR5's DH table (reference/facts.md; docs/arms.md): d, a, alpha per joint [m, rad].
UR5_D = (0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823)
UR5_A = (0.0, -0.425, -0.39225, 0.0, 0.0, 0.0)
UR5_ALPHA = (math.pi / 2, 0.0, 0.0, math.pi / 2, -math.pi / 2, 0.0)
SPEEDS = (math.pi,) * 6
"""Joint speed limits [rad/s] the test arm names: the UR5's 180 deg/s (facts.md)."""


def dh_arm_xml(
    d=UR5_D,
    a=UR5_A,
    alpha=UR5_ALPHA,
    flange: bool = True,
    ranged: bool = True,
    speeds=SPEEDS,
    joints: int = 6,
) -> str:
    """A UR5-shaped 6-DOF MJCF from a DH table: body i is DH frame i-1 turned by joint i
    about z, so qpos are the DH angles and the site 'flange' is 0T6(q); thin capsules on
    the upper arm and forearm, a column at the base. ``joints`` < 6 leaves the last joints
    out (their bodies welded)."""
    limits = ' range="-6.283185307179586 6.283185307179586"' if ranged else ""
    inertial = '<inertial pos="0 0 0" mass="0.5" diaginertia="0.001 0.001 0.001"/>'
    body = ""
    tail = ""
    for i in range(6):
        pos = "0 0 0" if i == 0 else f"{a[i - 1]} 0 {d[i - 1]}"
        quat = (
            "1 0 0 0"
            if i == 0
            else f"{math.cos(alpha[i - 1] / 2)} {math.sin(alpha[i - 1] / 2)} 0 0"
        )
        geom = ""
        if i in (1, 2):  # the upper arm and the forearm along x of DH frames 2 and 3
            geom = f'<geom type="capsule" size="0.03" fromto="0 0 0.12 {a[i]} 0 0.12"/>'
        body += f'<body name="link{i + 1}" pos="{pos}" quat="{quat}">{inertial}'
        if i < joints:
            body += f'<joint name="j{i + 1}" axis="0 0 1"{limits}/>'
        body += geom
        tail += "</body>"
    site = f"{math.cos(alpha[5] / 2)} {math.sin(alpha[5] / 2)} 0 0"
    if flange:
        body += f'<site name="flange" pos="{a[5]} 0 {d[5]}" quat="{site}"/>'
    custom = ""
    if speeds is not None:
        custom = (
            f'<custom><numeric name="max_velocity" size="{len(speeds)}" '
            f'data="{" ".join(map(str, speeds))}"/></custom>'
        )
    return (
        '<mujoco model="dh_arm"><compiler angle="radian" autolimits="true"/>'
        f"{custom}<worldbody>"
        '<geom name="column" type="cylinder" size="0.04 0.03" pos="0 0 0.03"/>'
        f"{body}{tail}</worldbody></mujoco>"
    )


@pytest.fixture(scope="module")
def arm_path(tmp_path_factory) -> str:
    path = tmp_path_factory.mktemp("arm") / "dh_arm.xml"
    path.write_text(dh_arm_xml())
    return str(path)


def test_the_arm_is_read_with_its_joints_limits_and_speeds(arm_path, tmp_path):
    spec = get_robot(arm_path)
    assert spec.name == arm_path and spec.dh is None
    assert spec.joint_names == tuple(f"j{i}" for i in range(1, 7))
    np.testing.assert_array_equal(spec.lower, np.full(6, -2 * math.pi))
    np.testing.assert_array_equal(spec.max_velocity, SPEEDS)
    other = tmp_path / "slow.xml"
    other.write_text(dh_arm_xml(speeds=(1.0, 1.5, 2.0, 2.5, 3.0, 3.5)))
    np.testing.assert_array_equal(get_robot(str(other)).max_velocity, [1, 1.5, 2, 2.5, 3, 3.5])
    other.write_text(dh_arm_xml(speeds=None))
    np.testing.assert_array_equal(get_robot(str(other)).max_velocity, np.full(6, np.pi))


def test_its_flange_is_the_dh_product(arm_path):
    model = mujoco.MjModel.from_xml_path(arm_path)
    data = mujoco.MjData(model)
    site = model.site("flange").id
    for q in np.random.default_rng(0).uniform(-np.pi, np.pi, (50, 6)):
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        T = forward(q)  # the UR5's DH product (kinematics.ur5_dh)
        np.testing.assert_allclose(data.site_xpos[site], T[:3, 3], atol=1e-9)
        np.testing.assert_allclose(data.site_xmat[site].reshape(3, 3), T[:3, :3], atol=1e-9)


def _pre_contact(choice: PlannerChoice, xy) -> list[tuple[str, float | None]]:
    planner = choice.build()
    (rotation,) = planner.pre_contact(xy, planner.thetas)
    out = [(v.reason, None if v.cost is None else round(v.cost, 6)) for v in rotation]
    return sorted(out, key=lambda r: (r[0], -1.0 if r[1] is None else r[1]))


@pytest.mark.parametrize("xy", [(0.45, 0.10), (0.2, 0.1), (0.0, 0.3)])
def test_its_checks_before_contacts_are_the_closed_form_ur5s(arm_path, xy):
    # the UR5's kinematics, limits and speeds: the numeric starts tracked by mink give the
    # closed-form planner's candidates before contacts (reasons, costs to 1e-6 rad)
    closed = _pre_contact(PlannerChoice(robot="ur5", rotations=1), xy)
    assert _pre_contact(PlannerChoice(robot=arm_path, rotations=1), xy) == closed


def test_it_plans_at_a_reachable_cell_and_refuses_out_of_reach(arm_path):
    planner = PlannerChoice(robot=arm_path, rotations=1).build()
    plan = planner.plan((0.45, 0.10))
    assert plan.best is not None and plan.config["tracker"] == "mink"
    np.testing.assert_allclose(
        plan.tip_pos, planner.world_tip_poses((0.45, 0.10))[0, :, :3, 3], atol=1e-6
    )
    far = planner.plan((1.5, 0.0))  # |a2| + |a3| = 0.817 m
    assert far.best is None and {(v.reason, v.waypoint) for v in far.candidates} == {
        ("unreachable", 0)
    }


def test_the_ur5_model_file_as_a_user_arm_gets_the_closed_form_planners_verdicts():
    path = str(SCENES_DIR / "ur5.xml")
    for xy in [(0.45, 0.10), (0.2, 0.1)]:
        closed = PlannerChoice(robot="ur5", rotations=1).build().plan(xy)
        mine = PlannerChoice(robot=path, rotations=1).build().plan(xy)
        got = sorted(
            (v.reason, None if v.cost is None else round(v.cost, 6))
            for v in mine.candidates
            if v.reason
        )
        assert (mine.best is None) == (closed.best is None)
        if closed.best is not None and mine.best is not None:
            assert mine.best.cost == pytest.approx(closed.best.cost, abs=1e-6)
        want = sorted(
            (v.reason, None if v.cost is None else round(v.cost, 6))
            for v in closed.candidates
            if v.reason
        )
        assert got == want


def test_the_panda_model_file_as_a_user_arm_plans_as_the_registered_panda(tmp_path):
    """Seven joints: scenes/panda.xml with Franka's joint speeds added as ``max_velocity``
    plans as ``--robot panda`` (the same starts, reasons and best cost)."""
    from rotclone_sim.models.panda_arm import PANDA_MAX_VELOCITY

    speeds = " ".join(repr(v) for v in PANDA_MAX_VELOCITY)
    text = (
        (SCENES_DIR / "panda.xml")
        .read_text()
        .replace(
            "</mujoco>",
            f'<custom><numeric name="max_velocity" size="7" data="{speeds}"/></custom></mujoco>',
        )
    )
    path = tmp_path / "panda_copy.xml"
    path.write_text(text)
    assert len(get_robot(str(path)).joint_names) == 7
    xy = (0.45, 0.10)
    registered = PlannerChoice(robot="panda", rotations=2).build().plan(xy)
    mine = PlannerChoice(robot=str(path), rotations=2).build().plan(xy)
    assert [(v.reason, v.cost) for v in mine.candidates] == [
        (v.reason, v.cost) for v in registered.candidates
    ]


def test_an_arm_of_five_joints_is_refused(tmp_path):
    path = tmp_path / "arm.xml"
    path.write_text(dh_arm_xml(joints=5, speeds=None))
    with pytest.raises(ConfigError, match="give 6 or 7 hinge joints, base to tip"):
        get_robot(str(path))


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (dh_arm_xml(flange=False), "has no site named 'flange'; add one"),
        (dh_arm_xml(ranged=False), "joint 'j1' has no range; give it range="),
        (dh_arm_xml(speeds=(1.0, 2.0)), "numeric max_velocity is [1.0, 2.0]; give 6 positive"),
        ("<mujoco><worldbody><body></mujoco>", "does not compile"),
    ],
    ids=["no-flange", "no-range", "speeds", "not-mjcf"],
)
def test_a_malformed_arm_is_refused_naming_the_field_and_the_fix(tmp_path, text, message):
    path = tmp_path / "arm.xml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=None) as error:
        get_robot(str(path))
    assert message in str(error.value) and "\n" not in str(error.value)


def test_the_command_line_takes_it_and_refuses_a_missing_file_in_one_line(arm_path, capsys):
    assert main(["plan", "--robot", arm_path, "--x", "0.45", "--y", "0.1", "--rotations", "1"]) == 0
    capsys.readouterr()
    assert main(["plan", "--robot", "nowhere/arm.xml", "--x", "0.45", "--y", "0.1"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (
        "rotclone plan: error: robot: nowhere/arm.xml does not exist; give an MJCF arm file (.xml)"
    )
    assert (
        main(["plan", "--planner", "tube", "--robot", arm_path, "--x", "0.45", "--y", "0.1"]) == 2
    )
    assert "planner tube: built on the 8 closed-form IK branches" in capsys.readouterr().err


def test_a_sweep_of_the_arm_is_not_resumed_once_its_file_changed(tmp_path, capsys):
    arm = tmp_path / "arm.xml"
    arm.write_text(dh_arm_xml())
    cell = ["--xmin", "0.45", "--xmax", "0.45", "--ymin", "0.1", "--ymax", "0.1"]
    out = str(tmp_path / "sweep")
    args = ["sweep", "--robot", str(arm), *cell, "--rotations", "1", "--out", out]
    assert main([*args, "--no-progress"]) == 0
    assert main([*args, "--no-progress"]) == 0  # the same file: resumed, nothing to do
    assert "all were done already" in capsys.readouterr().out
    arm.write_text(dh_arm_xml(speeds=(1.0,) * 6))
    assert main([*args, "--no-progress"]) == 2
    assert "robot_sha256" in capsys.readouterr().err
