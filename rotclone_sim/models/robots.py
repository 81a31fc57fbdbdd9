"""Registry of the two arms: model files, joint names, limits and the fork mounting.

Both arms carry the same fork (``rotclone_sim.models.fork``). ``T_flange_mount`` is the fixed pose
of the fork's mount frame F in the arm's ``flange`` site frame: F's z (the handle) lies on
the flange normal, pointing away from the arm.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rotclone_sim.constants import SCENES_DIR
from rotclone_sim.errors import ConfigError
from rotclone_sim.models.fork import T_MOUNT_TIP
from rotclone_sim.transforms import make_transform, rot_y


@dataclass(frozen=True)
class RobotSpec:
    """Static description of one arm.

    Attributes:
        name: registry key, also the MJCF model name.
        mjcf_path: the arm-only model in ``scenes/``.
        joint_names: the six hinge joints, base to wrist.
        lower: (6,) joint lower limits [rad].
        upper: (6,) joint upper limits [rad].
        max_velocity: (6,) joint speed limits [rad/s].
        T_flange_mount: (4, 4) pose of the fork mount frame in the ``flange`` site frame.
    """

    name: str
    mjcf_path: Path
    joint_names: tuple[str, ...]
    lower: np.ndarray
    upper: np.ndarray
    max_velocity: np.ndarray
    T_flange_mount: np.ndarray

    @property
    def T_flange_tip(self) -> np.ndarray:
        """(4, 4) pose of the fork tip frame in the flange frame."""
        return self.T_flange_mount @ T_MOUNT_TIP


_TWO_PI = 2.0 * np.pi

UR5 = RobotSpec(
    name="ur5",
    mjcf_path=SCENES_DIR / "ur5.xml",
    joint_names=(
        "shoulder_pan_joint",
        "shoulder_lift_joint",
        "elbow_joint",
        "wrist_1_joint",
        "wrist_2_joint",
        "wrist_3_joint",
    ),
    # +-2 pi on every joint but the elbow, which the real arm cannot pass beyond +-pi.
    lower=np.array([-_TWO_PI, -_TWO_PI, -np.pi, -_TWO_PI, -_TWO_PI, -_TWO_PI]),
    upper=np.array([_TWO_PI, _TWO_PI, np.pi, _TWO_PI, _TWO_PI, _TWO_PI]),
    max_velocity=np.full(6, np.pi),  # 180 deg/s
    T_flange_mount=np.eye(4),  # flange z is its normal
)

NIRYO_ONE = RobotSpec(
    name="niryo_one",
    mjcf_path=SCENES_DIR / "niryo_one.xml",
    joint_names=tuple(f"joint_{i}" for i in range(1, 7)),
    lower=np.array([-3.05433, -1.5708, -1.397485, -3.05433, -1.74533, -2.57436]),
    upper=np.array([3.05433, 0.640187, np.pi / 2, 3.05433, 1.91986, 2.57436]),
    max_velocity=np.array([2.2, 2.0, 2.0, 2.0, 2.5, 3.14]),
    # flange x is its normal: Ry(+pi/2) turns F's z onto it (F's y stays on flange y).
    T_flange_mount=make_transform(rot_y(np.pi / 2), np.zeros(3)),
)

ROBOTS: dict[str, RobotSpec] = {spec.name: spec for spec in (UR5, NIRYO_ONE)}


def get_robot(name: str) -> RobotSpec:
    """The spec registered as ``name`` ('ur5' or 'niryo_one')."""
    try:
        return ROBOTS[name]
    except KeyError:
        raise ConfigError(f"robot: unknown name {name!r}; use one of {sorted(ROBOTS)}") from None
