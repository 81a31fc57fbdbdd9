"""The MJCF of a UR arm written from its DH table (``models.ur_arms``): ``scenes/ur3.xml``,
``ur5e.xml``, ``ur10.xml`` (``rotclone scenes``). The UR5 keeps its hand-fitted
``scenes/ur5.xml``.

Body layout: one body a DH link, each body's frame the DH frame i-1 turned by its joint
about z, so qpos are the DH joint angles and the site ``flange`` (tool0) is the DH product
0T6(q) (tests/test_arms.py). Link i's fixed part Tz(d_i) Tx(a_i) Rx(alpha_i) places body
i+1. Collision geoms (capsules, class ``collision``) follow the links:

- lengths and positions from the DH table and the published centres of mass: the upper
  arm and forearm lie along x of DH frames 2 and 3 at the height z of their published
  centre of mass (the lateral offset of the real links, which the DH table folds into d4);
  as in scenes/ur5.xml, each wrist link holds the housing of the next joint (wrist_1 one
  about joint 5's axis at DH frame 4, wrist_2 one about joint 6's at frame 5), wrist_3 a
  disc under the flange;
- radii: ROS-Industrial ur_description's hand-measured UR5 radii (ur5.urdf.xacro:
  shoulder 0.060, upper arm 0.054, elbow 0.060, forearm 0.040, wrist 0.045 m), scaled by
  the arm's |a2| / 0.425 (shoulder to forearm) and d5 / 0.09465 (wrists): an estimate, no
  maker's figure of the link radii was found.

Masses and centres of mass are the published ones (``UrDh``); inertias are those of a solid
cylinder of the link's main capsule, the larger one on every axis (an estimate). The
actuators' force ranges are the arm's published torque limits (``UrJointLimits``); servo
gains, damping and armature are the UR5 scene's (not figures of the arm).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from rotclone_sim.models.mjcf_text import arm_tail, numbers
from rotclone_sim.models.ur_arms import UR_JOINT_NAMES, UrDh, UrJointLimits

UR5_RADII = {"shoulder": 0.060, "upper_arm": 0.054, "elbow": 0.060, "forearm": 0.040}
"""ur_description ur5.urdf.xacro's measured UR5 radii [m] (scaled by |a2| / 0.425)."""
UR5_WRIST_RADIUS = 0.045
"""ur5.urdf.xacro's measured UR5 wrist radius [m] (scaled by d5 / 0.09465)."""
UR5_WRIST_HALF = 0.053
"""Half-length [m] of the UR5 scene's wrist housings (scenes/ur5.xml, fitted to the
ur_description meshes), scaled by d5 / 0.09465."""
UR5_WRIST_FACE_RADIUS = 0.039
"""Radius [m] of the UR5 scene's wrist_1 face (scenes/ur5.xml), scaled by d5 / 0.09465."""
UR5_A2, UR5_D5 = 0.425, 0.09465
"""The UR5's |a2| and d5 [m] (facts.md), the references of the scaling."""
BODIES = (
    "shoulder_link",
    "upper_arm_link",
    "forearm_link",
    "wrist_1_link",
    "wrist_2_link",
    "wrist_3_link",
)
JOINTS = UR_JOINT_NAMES
ACTUATORS = ("shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3")
HOME = (0.0, -math.pi / 2, math.pi / 2, -math.pi / 2, -math.pi / 2, 0.0)
"""The home keyframe [rad] (the UR5 scene's)."""
WHY = "the shoulder sits on it at every pan angle."
"""Why the base's contacts with the shoulder and upper arm are excluded (a file comment)."""
_TWO_PI = repr(2 * math.pi)
_PI = repr(math.pi)


def _fixed(dh: UrDh, i: int) -> np.ndarray:
    """(4, 4) link i's fixed part Tz(d_i) Tx(a_i) Rx(alpha_i), i = 0..5."""
    ca, sa = math.cos(dh.alpha[i]), math.sin(dh.alpha[i])
    return np.array(
        [[1, 0, 0, dh.a[i]], [0, ca, -sa, 0], [0, sa, ca, dh.d[i]], [0, 0, 0, 1]], float
    )


def _capsule(name: str, radius: float, p0, p1, cls: str = "collision") -> str:
    return f'<geom name="{name}" class="{cls}" size="{radius!r}" fromto="{numbers((*p0, *p1))}"/>'


def _in_body(dh: UrDh, i: int, p) -> np.ndarray:
    """A point p (3,) of DH frame i+1 (the end of link i) in the body frame of link i."""
    return (_fixed(dh, i) @ np.array([*p, 1.0]))[:3]


def link_geoms(dh: UrDh) -> list[list[tuple[str, float, ArrayLike, ArrayLike]]]:
    """Per link (6), its capsules: (name, radius [m], end points (3,) and (3,) in the body
    frame [m]); see the module docstring."""
    s = abs(dh.a[1]) / UR5_A2
    w = dh.d[4] / UR5_D5
    r = {k: v * s for k, v in UR5_RADII.items()}
    rw = UR5_WRIST_RADIUS * w
    off2, off3 = dh.centers_of_mass[1][2], dh.centers_of_mass[2][2]
    d1, a2, a3, d4, d6 = dh.d[0], dh.a[1], dh.a[2], dh.d[3], dh.d[5]
    h = UR5_WRIST_HALF * w - rw  # segment half-length: the capsule ends at +-UR5_WRIST_HALF w
    return [
        [
            ("shoulder_column", r["shoulder"], (0, 0, r["shoulder"] + 0.005), (0, 0, d1)),
            ("shoulder", r["shoulder"], _in_body(dh, 0, (0, 0, 0)), _in_body(dh, 0, (0, 0, off2))),
        ],
        [
            ("upper_arm", r["upper_arm"],
             _in_body(dh, 1, (-a2, 0, off2)), _in_body(dh, 1, (0, 0, off2))),
            ("elbow", r["elbow"], _in_body(dh, 1, (0, 0, off3)), _in_body(dh, 1, (0, 0, off2))),
        ],
        [("forearm", r["forearm"], _in_body(dh, 2, (-a3, 0, off3)), _in_body(dh, 2, (0, 0, off3)))],
        [
            ("wrist_1_stem", UR5_WRIST_FACE_RADIUS * w, (0, 0, off3), (0, 0, d4)),
            ("wrist_1", rw, _in_body(dh, 3, (0, 0, -h)), _in_body(dh, 3, (0, 0, h))),
        ],
        [("wrist_2", rw, _in_body(dh, 4, (0, 0, -h)), _in_body(dh, 4, (0, 0, h)))],
        [("wrist_3", rw * 0.9, (0, 0, d6 - 0.03 * w), (0, 0, d6 - 0.9 * rw))],
    ]  # fmt: skip


def _inertial(dh: UrDh, i: int, geoms) -> str:
    """Link i's published mass at its published centre of mass (body frame); the inertia
    of a solid cylinder of its main capsule, its larger moment on every axis."""
    _, radius, p0, p1 = geoms[0]
    length = float(np.linalg.norm(np.asarray(p1, float) - np.asarray(p0, float))) + 2 * radius
    m = dh.masses[i]
    inertia = max(m * (3 * radius**2 + length**2) / 12, m * radius**2 / 2)
    pos = _in_body(dh, i, dh.centers_of_mass[i])
    return f'<inertial pos="{numbers(pos)}" mass="{m!r}" diaginertia="{numbers([inertia] * 3)}"/>'


def _body_lines(dh: UrDh, i: int, geoms, indent: str) -> list[str]:
    """The MJCF lines of link i's body and, nested, of the links after it."""
    if i == 0:
        place = 'pos="0 0 0"'
    else:
        T = _fixed(dh, i - 1)
        half = dh.alpha[i - 1] / 2
        quat = numbers((math.cos(half), math.sin(half), 0, 0))
        place = f'pos="{numbers(T[:3, 3])}" quat="{quat}"'
    wrist = ' class="size_wrist"' if i >= 3 else ""
    limit = f' range="-{_PI} {_PI}"' if JOINTS[i] == "elbow_joint" else ""
    inner = indent + "  "
    lines = [
        f'{indent}<body name="{BODIES[i]}" {place} gravcomp="1">',
        inner + _inertial(dh, i, geoms[i]),
        f'{inner}<joint name="{JOINTS[i]}"{wrist}{limit}/>',
    ]
    for name, radius, p0, p1 in geoms[i]:
        lines.append(inner + _capsule(f"{name}_collision", radius, p0, p1))
        lines.append(inner + _capsule(f"{name}_visual", radius * 0.98, p0, p1, "visual"))
    if i < 5:
        lines += _body_lines(dh, i + 1, geoms, inner)
    else:
        lines.append(
            f'{inner}<site name="flange" pos="{numbers((0, 0, dh.d[5]))}" size="0.005" '
            'rgba="1 0.5 0 1" group="4"/>'
        )
    return [*lines, f"{indent}</body>"]


def ur_mjcf(name: str, dh: UrDh, limits: UrJointLimits) -> str:
    """The arm-only MJCF of the UR arm ``name`` with the DH table ``dh`` and the torque
    limits of ``limits`` (module docstring)."""
    geoms = link_geoms(dh)
    base_r = 0.075 * abs(dh.a[1]) / UR5_A2
    actuators = []
    for i, (act, joint) in enumerate(zip(ACTUATORS, JOINTS, strict=True)):
        cls = "size_wrist" if i >= 3 else name
        extra = f' ctrlrange="-{_PI} {_PI}"' if joint == "elbow_joint" else ""
        effort = limits.max_effort[i]
        extra += f' forcerange="{-effort!r} {effort!r}"'
        actuators.append(f'    <position class="{cls}" name="{act}" joint="{joint}"{extra}/>')
    body = "\n".join(_body_lines(dh, 0, geoms, "      "))
    return f"""<!-- {name.upper()}, written by rotclone_sim.models.ur_mjcf from its DH table
     (models.ur_arms: {dh.source}). Regenerate with `rotclone scenes`; do not edit by hand.
     qpos are the DH joint angles; the site `flange` is tool0, the DH product 0T6(q). -->
<mujoco model="{name}">
  <compiler angle="radian" autolimits="true"/>
  <option integrator="implicitfast"/>

  <default>
    <default class="{name}">
      <joint axis="0 0 1" range="-{_TWO_PI} {_TWO_PI}" armature="0.1" damping="0.5"
        actuatorgravcomp="true"/>
      <position ctrlrange="-{_TWO_PI} {_TWO_PI}" kp="2000" kv="180"/>
      <default class="size_wrist">
        <joint armature="0.02" damping="0.1"/>
        <position kp="500" kv="25"/>
      </default>
      <default class="visual">
        <geom type="capsule" contype="0" conaffinity="0" group="2" density="0"
          rgba="0.78 0.79 0.80 1"/>
      </default>
      <default class="collision">
        <geom type="capsule" group="3" rgba="0.6 0.6 0.65 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base" childclass="{name}">
      <geom name="base_collision" class="collision" type="cylinder"
        size="{base_r!r} 0.013" pos="0 0 0.013"/>
      <geom name="base_visual" class="visual" type="cylinder" size="{base_r!r} 0.013"
        pos="0 0 0.013" rgba="0.20 0.20 0.22 1"/>
{body}
    </body>
  </worldbody>

{arm_tail("base", ("shoulder_link", "upper_arm_link"), WHY, actuators, HOME)}"""


def write_ur_mjcf(name: str, dh: UrDh, limits: UrJointLimits, out_dir: Path) -> Path:
    """Write ``<out_dir>/<name>.xml`` (``ur_mjcf``); returns its path."""
    from rotclone_sim.writer import write_text

    return write_text(Path(out_dir) / f"{name}.xml", ur_mjcf(name, dh, limits))
