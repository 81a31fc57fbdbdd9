"""Pictures of each composed scene mid-pickup (``rotclone stills``, the README images)."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from rotclone_sim.constants import DEFAULT_DEMO, DEFAULT_SLICE_XY
from rotclone_sim.errors import RotcloneError
from rotclone_sim.models.robots import get_robot
from rotclone_sim.models.scenes import build_scene, compile_scene
from rotclone_sim.motion.demonstration import Demonstration
from rotclone_sim.motion.trajectory import TaskTrajectory
from rotclone_sim.planning.planner import Planner
from rotclone_sim.show.render import FrameRenderer, write_image


def mid_tilt_index(T_tip: np.ndarray) -> int:
    """Index of the pose whose tines are closest to 45 deg from vertical, (T, 4, 4) poses."""
    return int(np.argmin(np.abs(T_tip[:, 2, 2] + np.cos(np.pi / 4))))


def write_stills(out: Path, width: int, height: int) -> list[Path]:
    """Render the Niryo One replaying its recording and the UR5 running its plan, both
    mid-tilt, from the ``overview`` and ``pickup`` cameras; returns the PNGs written.

    The scenes are composed afresh (``build_scene``), so the UR5 wears the real
    ur_description meshes when ``make meshes`` has cached them (``visual_source``)."""
    demo = Demonstration.from_csv(DEFAULT_DEMO)
    trajectory = TaskTrajectory.from_demo(demo)
    plan = Planner(trajectory).plan(DEFAULT_SLICE_XY["ur5"])
    if plan.path_q is None:
        raise RotcloneError(f"stills: no feasible plan at {plan.target_xy}")
    mid = mid_tilt_index(trajectory.T_slice_tip)
    poses = {"niryo_one": demo.q[mid], "ur5": plan.path_q[mid]}
    written = []
    for robot, q in poses.items():
        model = compile_scene(build_scene(robot))
        data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
        for name, angle in zip(get_robot(robot).joint_names, q, strict=True):
            data.qpos[model.jnt_qposadr[model.joint(name).id]] = angle
        mujoco.mj_forward(model, data)
        with FrameRenderer(model, width, height) as renderer:
            for camera in ("overview", "pickup"):
                image = renderer.render(data, camera)
                written.append(write_image(Path(out) / f"{robot}_tomato_{camera}.png", image))
    return written
