"""Every file in scenes/: compiles, steps with noisy controls without warnings; the
composed scenes are up to date, the fork sits where the mounting transform says; a pickup
model's compile against what the process compiled before it (a known MuJoCo dependence)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest

from rotclone_sim.constants import SCENES_DIR
from rotclone_sim.models.robots import NIRYO_ONE, UR5
from rotclone_sim.models.scenes import build_scene, compile_scene, scene_xml
from rotclone_sim.transforms import make_transform, rotation_angle_between

SCENE_FILES = sorted(SCENES_DIR.glob("*.xml"))


def test_all_expected_scenes_exist():
    names = {p.name for p in SCENE_FILES}
    assert {
        "ur5.xml",
        "ur3.xml",
        "ur5e.xml",
        "ur10.xml",
        "panda.xml",
        "niryo_one.xml",
        "fork.xml",
        "ur5_tomato.xml",
        "niryo_one_tomato.xml",
    } <= names


@pytest.mark.parametrize("path", SCENE_FILES, ids=[p.name for p in SCENE_FILES])
def test_scene_steps_one_second_with_noisy_controls(path: Path):
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    if model.nkey:
        mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    rng = np.random.default_rng(0)
    lo, hi = model.actuator_ctrlrange.T
    while data.time < 1.0:
        if model.nu:
            noise = rng.normal(0, 0.05, model.nu)
            data.ctrl[:] = np.clip(model.key_ctrl[0] + noise, lo, hi)
        mujoco.mj_step(model, data)
    assert np.isfinite(data.qpos).all()
    assert not data.warning.number.any(), data.warning.number


@pytest.mark.parametrize("robot", ["ur5", "niryo_one"])
def test_exported_scene_is_up_to_date(robot):
    """The committed scenes/<robot>_tomato.xml is what `make scenes` writes now."""
    committed = (SCENES_DIR / f"{robot}_tomato.xml").read_text()
    assert scene_xml(build_scene(robot, visuals="procedural")) == committed


@pytest.mark.parametrize("spec", [UR5, NIRYO_ONE], ids=["ur5", "niryo_one"])
def test_fork_tip_is_where_the_mounting_transform_says(spec):
    model = compile_scene(build_scene(spec.name, slice_kind=None))
    data = mujoco.MjData(model)
    flange, tip = model.site("flange").id, model.site("fork/tip").id
    qadr = [model.jnt_qposadr[model.joint(n).id] for n in spec.joint_names]
    rng = np.random.default_rng(1)
    for _ in range(50):
        data.qpos[qadr] = rng.uniform(np.maximum(spec.lower, -np.pi), np.minimum(spec.upper, np.pi))
        mujoco.mj_kinematics(model, data)
        T_world_flange = make_transform(
            data.site_xmat[flange].reshape(3, 3), data.site_xpos[flange]
        )
        expected = T_world_flange @ spec.T_flange_tip
        assert np.linalg.norm(data.site_xpos[tip] - expected[:3, 3]) < 1e-12
        assert rotation_angle_between(data.site_xmat[tip].reshape(3, 3), expected[:3, :3]) < 1e-9


@pytest.mark.parametrize("robot", ["ur5", "niryo_one"])
def test_home_keyframe_has_no_robot_contacts(robot):
    model = mujoco.MjModel.from_xml_path(str(SCENES_DIR / f"{robot}_tomato.xml"))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    robot_bodies = {
        b
        for b in range(model.nbody)
        if model.body(b).name not in ("world", "board")
        and not model.body(b).name.startswith("slice")
    }
    touching = [
        (model.geom(c.geom1).name, model.geom(c.geom2).name)
        for c in data.contact[: data.ncon]
        if model.geom_bodyid[c.geom1] in robot_bodies or model.geom_bodyid[c.geom2] in robot_bodies
    ]
    assert touching == []


_COMPILE_AFTER = """
import dataclasses, hashlib, sys
from rotclone_sim.models.tomato import get_preset
from rotclone_sim.physics.pickup import build_pickup_model
if sys.argv[1] == "after":  # a slice of another size first, as a worker of a study does
    other = dataclasses.replace(get_preset("ripe"), diameter=0.060, thickness=0.0075)
    build_pickup_model("ur5", (0.30, -0.20), other)
m = build_pickup_model("ur5", (0.45, 0.10), "firm")
print(hashlib.sha256(m.body_mass.tobytes() + m.flex_stiffness.tobytes()).hexdigest())
"""


@pytest.mark.xfail(
    strict=True,
    raises=AssertionError,  # the two hashes differ; a script that fails is an error
    reason="MuJoCo 4.0.1's asset cache (mj_getCache) carries a compile's rounding into the "
    "next: flex node masses differ by up to 3e-15 of themselves (docs/planners.md); the next "
    "physics model turns the cache off and regenerates every baseline",
)
def test_a_pickup_model_is_the_same_whatever_its_process_compiled_before():
    """The same slice compiled alone in a fresh process and after a slice of another size:
    the same node masses and flex stiffness, to the bit."""

    def compiled(order: str) -> str:
        run = [sys.executable, "-c", _COMPILE_AFTER, order]
        return subprocess.run(run, capture_output=True, text=True, check=True).stdout

    assert compiled("alone") == compiled("after")
