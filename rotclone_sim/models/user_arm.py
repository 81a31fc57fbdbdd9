"""A user's own arm from an MJCF file (``--robot path/to/arm.xml``).

What the file must hold: a site named ``flange`` whose z axis is the flange normal (the
fork's handle is mounted along it, as on the UR arms), and six or seven hinge joints, each
with a ``range``, that move the flange as one serial chain, base to tip (one joint a body;
a seventh is the redundant joint, sampled over its range as the Panda's q7). The arm's base
frame is the world frame of the file: mounted on the table top at the origin, z up. Joint
speed limits are read from an optional ``<custom><numeric name="max_velocity" size="6"
data="..."/></custom>`` [rad/s] (one per joint); without it every joint gets
``DEFAULT_MAX_VELOCITY``. The arm has no closed-form IK: the planner finds its starts
numerically (``kinematics.numeric_ik``) and tracks them with mink.
"""

from __future__ import annotations

import functools
from pathlib import Path

import mujoco
import numpy as np

from rotclone_sim.errors import ConfigError
from rotclone_sim.models.robots import RobotSpec

DEFAULT_MAX_VELOCITY = np.pi
"""Joint speed limit [rad/s] of a user arm whose file names none: 180 deg/s, the UR5's
(reference/facts.md)."""
JOINT_COUNTS = (6, 7)
"""Joints a user arm may have (what the numeric IK starts solve, ``kinematics.numeric_ik``)."""


def user_arm_spec(path: str) -> RobotSpec:
    """The ``RobotSpec`` of the MJCF arm at ``path`` (name: ``path`` as given), read once
    per process. Raises ConfigError naming the file, the field and the fix."""
    return _read(path, Path(path).stat().st_mtime_ns if Path(path).is_file() else 0)


@functools.cache
def _read(path: str, _mtime: int) -> RobotSpec:
    file = Path(path)
    if not file.is_file():
        raise ConfigError(f"robot: {path} does not exist; give an MJCF arm file (.xml)")
    try:
        model = mujoco.MjModel.from_xml_path(str(file))
    except ValueError as error:
        first = str(error).strip().splitlines()[0] if str(error).strip() else "error"
        raise ConfigError(f"robot: {path} does not compile ({first}); fix the MJCF") from None
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "flange")
    if site < 0:
        raise ConfigError(
            f"robot: {path} has no site named 'flange'; add one where the fork mounts "
            "(its z axis the flange normal)"
        )
    joints = []
    body = int(model.site_bodyid[site])
    while body != 0:
        joints += [j for j in range(model.njnt) if model.jnt_bodyid[j] == body][::-1]
        body = int(model.body_parentid[body])
    joints.reverse()
    names = [model.joint(j).name for j in joints]
    if len(joints) not in JOINT_COUNTS or any(
        model.jnt_type[j] != mujoco.mjtJoint.mjJNT_HINGE for j in joints
    ):
        raise ConfigError(
            f"robot: {path}: the joints moving site 'flange' are {names}; give 6 or 7 "
            "hinge joints, base to tip"
        )
    for j, name in zip(joints, names, strict=True):
        if not name:
            raise ConfigError(f"robot: {path}: joint {j} has no name; name every arm joint")
        if not model.jnt_limited[j]:
            raise ConfigError(
                f'robot: {path}: joint {name!r} has no range; give it range="lower upper" [rad]'
            )
    speed = np.full(len(joints), DEFAULT_MAX_VELOCITY)
    numeric = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, "max_velocity")
    if numeric >= 0:
        adr, size = model.numeric_adr[numeric], model.numeric_size[numeric]
        speed = np.array(model.numeric_data[adr : adr + size], float)
        if len(speed) != len(joints) or not (np.isfinite(speed).all() and (speed > 0).all()):
            raise ConfigError(
                f"robot: {path}: numeric max_velocity is {speed.tolist()}; give "
                f"{len(joints)} positive joint speeds [rad/s]"
            )
    ranges = model.jnt_range[joints]
    return RobotSpec(
        name=path,
        mjcf_path=file,
        joint_names=tuple(names),
        lower=ranges[:, 0].copy(),
        upper=ranges[:, 1].copy(),
        max_velocity=speed,
        T_flange_mount=np.eye(4),  # the flange's z is its normal
    )
