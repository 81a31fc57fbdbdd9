"""The UR family as target arms (``models.ur_arms``, ``models.ur_mjcf``, ``--robot``): each
arm's MJCF steps cleanly, its flange is its DH product, the DH tables agree with
ROS-Industrial ur_description's joint origins, the closed-form IK inverts each arm's FK,
and the planner plans each arm (and refuses what it must)."""

from __future__ import annotations

import math
import tarfile
import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco
import numpy as np
import pytest

from rotclone_sim.cli.main import main
from rotclone_sim.errors import ConfigError, RotcloneError
from rotclone_sim.kinematics.ur5_dh import forward
from rotclone_sim.kinematics.ur5_ik import ur5_ik
from rotclone_sim.kinematics.ur5_ik_numba import ur5_ik_numba
from rotclone_sim.models.robots import CLOSED_FORM_ROBOTS, get_robot
from rotclone_sim.models.ur_arms import UR_DH, UR_JOINT_LIMITS
from rotclone_sim.models.ur_mjcf import ur_mjcf
from rotclone_sim.planning.registry import PlannerChoice
from rotclone_sim.studies.plan import PlanConfig, plan_slice
from rotclone_sim.studies.shipped import GENERATED_ARMS

UR_ARMS = CLOSED_FORM_ROBOTS
"""ur3, ur5, ur5e, ur10."""
XACRO_ARMS = ("ur3", "ur5", "ur10")
"""The arms whose ``urdf/<arm>.urdf.xacro`` the pinned rtb-data archive's ur_description
holds (it has no e-Series file: the UR5e has no second source here)."""
XACRO_DIR = "rtb-data-1.0.1/rtbdata/xacro/ur_description/urdf"


def _random_q(n: int, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-np.pi, np.pi, (n, 6))


@pytest.mark.parametrize("name", UR_ARMS)
def test_the_arm_compiles_and_steps_with_noisy_controls_without_a_warning(name):
    spec = get_robot(name)
    model = mujoco.MjModel.from_xml_path(str(spec.mjcf_path))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    rng = np.random.default_rng(1)
    for _ in range(100):
        data.ctrl[:] = model.key("home").ctrl + rng.normal(0.0, 0.05, model.nu)
        mujoco.mj_step(model, data)
    assert all(w.number == 0 for w in data.warning), [w.number for w in data.warning]
    assert np.isfinite(data.qpos).all()
    assert model.nu == 6 and [model.joint(n).id for n in spec.joint_names] == list(range(6))


@pytest.mark.parametrize("name", GENERATED_ARMS)
def test_the_committed_scene_is_the_generators_output(name):
    text = ur_mjcf(name, UR_DH[name], UR_JOINT_LIMITS[name])
    assert get_robot(name).mjcf_path.read_text() == text


@pytest.mark.parametrize("name", UR_ARMS)
def test_the_flange_site_is_the_dh_product(name):
    spec = get_robot(name)
    model = mujoco.MjModel.from_xml_path(str(spec.mjcf_path))
    data = mujoco.MjData(model)
    site = model.site("flange").id
    qadr = [model.jnt_qposadr[model.joint(n).id] for n in spec.joint_names]
    q = _random_q(200, seed=2)
    T = forward(q, spec.dh)
    for k, config in enumerate(q):
        data.qpos[qadr] = config
        mujoco.mj_kinematics(model, data)
        np.testing.assert_allclose(data.site_xpos[site], T[k, :3, 3], atol=1e-9, rtol=0)
        np.testing.assert_allclose(
            data.site_xmat[site].reshape(3, 3), T[k, :3, :3], atol=1e-9, rtol=0
        )


def test_the_arms_differ_and_the_ur5_default_is_the_ur5_table():
    q = _random_q(50, seed=3)
    np.testing.assert_array_equal(forward(q), forward(q, UR_DH["ur5"]))
    tips = {name: forward(q, UR_DH[name])[:, :3, 3] for name in UR_ARMS}
    for a in UR_ARMS:
        for b in UR_ARMS:
            if a < b:
                assert np.abs(tips[a] - tips[b]).max() > 0.01, (a, b)


def _archive() -> Path:
    """The pinned rtb-data archive (cached, else fetched); the test is skipped, with the
    reason, when it can be had neither way."""
    from rotclone_sim.authoring.ur5_description import download_archive

    try:
        return download_archive(Path("~/.cache/rotclone_sim").expanduser())
    except RotcloneError as error:
        pytest.skip(f"the rtb-data archive (ur_description) is not available: {error}")


def _xacro_chain(text: str) -> tuple[list[tuple[np.ndarray, np.ndarray]], np.ndarray, np.ndarray]:
    """From a ur_description ``<arm>.urdf.xacro``: per arm joint (6) its origin (4, 4) and
    axis (3,), then base_link -> base and wrist_3_link -> tool0 (4, 4). Its ``${...}``
    expressions are evaluated over its properties (numbers and arithmetic only)."""
    root = ET.fromstring(text)
    env: dict[str, float] = {"pi": math.pi}

    def value(s: str) -> float:
        s = s.strip()
        if s.startswith("${") and s.endswith("}"):
            return float(eval(s[2:-1], {"__builtins__": {}}, dict(env)))  # noqa: S307
        return float(s)

    for prop in (e for e in root.iter() if str(e.tag).endswith("}property")):
        try:
            env[prop.get("name")] = value(prop.get("value", ""))
        except (NameError, SyntaxError, ValueError, TypeError):
            pass  # a non-numeric property (a prefix, a flag)

    def origin(joint) -> np.ndarray:
        from rotclone_sim.authoring.ur5_description import _rpy_matrix

        o = joint.find("origin")
        xyz = [value(v) for v in _split(o.get("xyz"))]
        rpy = [value(v) for v in _split(o.get("rpy", "0 0 0"))]
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = _rpy_matrix(rpy), xyz
        return T

    joints = {j.get("name").replace("${prefix}", ""): j for j in root.iter("joint")}
    chain = [
        (origin(joints[n]), np.array(joints[n].find("axis").get("xyz").split(), float))
        for n in get_robot("ur5").joint_names
    ]
    return (
        chain,
        origin(joints["base_link-base_fixed_joint"]),
        origin(joints["wrist_3_link-tool0_fixed_joint"]),
    )


def _split(text: str) -> list[str]:
    """The three entries of an xyz/rpy attribute, ``${...}`` expressions kept whole."""
    out, depth, word = [], 0, ""
    for ch in text.strip() + " ":
        depth += (ch == "{") - (ch == "}")
        if ch.isspace() and depth == 0:
            if word:
                out.append(word)
            word = ""
        else:
            word += ch
    return out


def _axis_rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    """(4, 4) rotation by ``angle`` about the unit ``axis`` (3,) (Rodrigues)."""
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    T = np.eye(4)
    T[:3, :3] = np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K
    return T


@pytest.mark.parametrize("name", XACRO_ARMS)
def test_the_dh_table_matches_ur_description_joint_origins(name):
    """FK through the URDF joint origins and axes (a chain laid out unlike the DH frames:
    shoulder and elbow offsets, 90 degree pitches) gives the same tool0 pose in UR's base
    frame as this project's DH product, to 1e-9 m."""
    with tarfile.open(_archive()) as tar:
        text = tar.extractfile(f"{XACRO_DIR}/{name}.urdf.xacro").read().decode()
    chain, T_baselink_base, T_wrist3_tool0 = _xacro_chain(text)
    q = _random_q(100, seed=4)
    T_dh = forward(q, UR_DH[name])
    for k, config in enumerate(q):
        T = np.linalg.inv(T_baselink_base)
        for (T_origin, axis), angle in zip(chain, config, strict=True):
            T = T @ T_origin @ _axis_rotation(axis, angle)
        T = T @ T_wrist3_tool0
        np.testing.assert_allclose(T[:3, 3], T_dh[k, :3, 3], atol=1e-9, rtol=0)
        np.testing.assert_allclose(T[:3, :3], T_dh[k, :3, :3], atol=1e-9, rtol=0)


@pytest.mark.parametrize("name", UR_ARMS)
def test_ik_round_trip_every_branch(name):
    """FK(IK(T)) = T on all 8 branches of poses of random configurations, for the numpy
    reference and the compiled kernel, each given the arm's table."""
    dh = UR_DH[name]
    q = _random_q(300, seed=5)
    q = q[np.abs(np.sin(q[:, 4])) > 0.05]  # away from the wrist singularity
    T = forward(q, dh)
    for solve in (ur5_ik, ur5_ik_numba):
        solutions, valid = solve(T, dh=dh)
        full = valid.all(axis=-1)
        assert full.mean() > 0.5, (name, solve.__name__, full.mean())  # most poses: 8 of 8
        back = forward(solutions[full], dh)  # (n, 8, 4, 4)
        np.testing.assert_allclose(back, np.broadcast_to(T[full, None], back.shape), atol=1e-9)
        # and the pose of each configuration is among its own solutions
        assert valid.any(axis=-1).all()


def test_the_ur5s_ik_is_not_another_arms():
    """The table matters: a UR3 pose solved with the UR5's table does not come back."""
    T = forward(_random_q(50, seed=6), UR_DH["ur3"])
    solutions, valid = ur5_ik_numba(T)
    back = forward(np.where(valid[..., None], solutions, 0.0), UR_DH["ur3"])
    assert not np.allclose(back[valid], np.broadcast_to(T[:, None], back.shape)[valid], atol=1e-3)


def _plan(robot: str, x: float, y: float, rotations: int = 8):
    choice = PlannerChoice(robot=robot, rotations=rotations)
    return plan_slice(PlanConfig(x=x, y=y, planner=choice), progress=False).plan


def test_a_plan_for_the_ur3_at_a_reachable_cell():
    plan = _plan("ur3", 0.25, 0.10)
    assert plan.best is not None and plan.best.feasible
    assert plan.config["robot"] == "ur3"
    # the plan's path is the UR3's: its fork tip reaches the slice (MuJoCo FK of the UR3 scene)
    spec = get_robot("ur3")
    T = forward(plan.path_q, spec.dh) @ spec.T_flange_tip
    assert np.linalg.norm(T[:, :2, 3] - (0.25, 0.10), axis=1).min() < 0.02


def test_the_ur3_refuses_a_cell_beyond_its_reach_with_the_reason():
    plan = _plan("ur3", 1.5, 0.0)  # |a2| + |a3| = 0.457 m
    assert plan.best is None
    assert plan.candidates and {v.reason for v in plan.candidates} == {"unreachable"}


@pytest.mark.parametrize("robot", ["ur5e", "ur10"])
def test_the_other_arms_plan_at_the_ur5_cell(robot):
    plan = _plan(robot, 0.45, 0.10)
    assert plan.best is not None and plan.config["robot"] == robot


@pytest.mark.parametrize("command", ["plan", "sweep"])
def test_the_flag_with_a_bad_name_names_the_field_and_the_choices(command, capsys, tmp_path):
    args = [command, "--robot", "ur7"]
    args += ["--x", "0.3", "--y", "0.1"] if command == "plan" else ["--out", str(tmp_path / "s")]
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err
    assert "robot: unknown 'ur7'" in err and all(name in err for name in UR_ARMS), err
    assert not (tmp_path / "s").exists()


@pytest.mark.parametrize(
    ("command", "robot", "runs"),
    [
        ("pickup", "panda", "ur3, ur5, ur5e, ur10, niryo_one"),
        ("compare", "panda", "ur3, ur5, ur5e, ur10, niryo_one"),
        ("place-accuracy", "ur3", "ur5"),
    ],
)
def test_physics_commands_refuse_another_arm_in_one_line(command, robot, runs, capsys):
    assert main([command, "--robot", robot]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (
        f"rotclone {command}: error: robot: {robot}; this physics runs only {runs} so far; "
        f"plan it with `rotclone plan --robot {robot}` (or sweep), or leave --robot out"
    )


def test_the_ur5_given_by_table_is_bit_identical_to_the_default():
    from rotclone_sim.kinematics.ur5_ik_numba import _K, kernel_constants

    assert kernel_constants(UR_DH["ur5"]) == _K
    T = forward(_random_q(200, seed=7))
    for solve in (ur5_ik, ur5_ik_numba):
        q0, v0 = solve(T)
        q1, v1 = solve(T, dh=UR_DH["ur5"])
        np.testing.assert_array_equal(q0, q1)
        np.testing.assert_array_equal(v0, v1)


def test_the_arms_speed_limits_are_their_own():
    assert get_robot("ur10").max_velocity[0] == pytest.approx(math.radians(120))
    assert get_robot("ur3").max_velocity[5] == pytest.approx(math.radians(360))
    for name in UR_ARMS:
        model = mujoco.MjModel.from_xml_path(str(get_robot(name).mjcf_path))
        np.testing.assert_array_equal(
            model.actuator_forcerange[:, 1], UR_JOINT_LIMITS[name].max_effort
        )


def test_a_ur5_plan_and_sweep_identity_leave_the_arm_out(tmp_path):
    from rotclone_sim.sweep.config import SweepConfig

    assert "robot" not in SweepConfig().identity()
    assert SweepConfig(robot="ur3").identity()["robot"] == "ur3"
    assert "robot" not in _plan("ur5", 0.45, 0.10, rotations=1).config


def test_a_sweep_folder_of_one_arm_is_not_resumed_for_another(tmp_path, capsys):
    cell = ["--xmin", "0.3", "--xmax", "0.3", "--ymin", "0.1", "--ymax", "0.1"]
    out = str(tmp_path / "sweep")
    args = ["sweep", *cell, "--rotations", "1", "--out", out, "--no-progress"]
    assert main([*args, "--robot", "ur3"]) == 0
    capsys.readouterr()
    assert main(args) == 2
    err = capsys.readouterr().err
    assert "field robot: 'ur3' there, 'ur5' now" in err, err


def test_a_table_the_closed_form_cannot_solve_is_refused():
    from dataclasses import replace

    with pytest.raises(ConfigError, match="dh: not a UR-structured table"):
        replace(UR_DH["ur3"], a=(0.05, -0.24365, -0.21325, 0.0, 0.0, 0.0))
    with pytest.raises(ConfigError, match="dh.d: 5 values; give 6"):
        replace(UR_DH["ur3"], d=(0.1519, 0.0, 0.0, 0.11235, 0.08535))
