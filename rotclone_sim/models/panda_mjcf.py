"""The MJCF of the Franka Emika Panda written from its modified DH table
(``models.panda_arm``): ``scenes/panda.xml`` (``rotclone scenes``).

Body layout: one body a link, body i's frame the MDH frame i turned by joint i about z,
placed in body i-1 by Rx(alpha_{i-1}) Tx(a_{i-1}) Tz(d_i) (Tz commutes with the joint's
Rz); so qpos are the MDH joint angles and the site ``flange`` (frame F, Tz(0.107) in frame 7)
is the MDH product (tests/test_panda.py). Collision capsules follow the links between the
joint axes; their radii (0.06 m shoulder and upper arm, 0.055 m elbow and forearm, 0.045 m
wrist) are **an estimate** (no maker's figure of the link radii was found). Masses are
the published ones (``PANDA_MASSES``), each at its body's origin with the inertia of a 0.06 m solid
sphere of that mass (an estimate, enough to step the model); the actuators' force ranges
are Franka's torque limits. Servo gains and damping are not figures of the arm (physics
does not run it).
"""

from __future__ import annotations

import math
from pathlib import Path

from rotclone_sim.models.mjcf_text import arm_tail, numbers
from rotclone_sim.models.panda_arm import (
    PANDA_FLANGE_D,
    PANDA_LOWER,
    PANDA_MASSES,
    PANDA_MAX_TORQUE,
    PANDA_MDH,
    PANDA_READY,
    PANDA_UPPER,
)

JOINTS = tuple(f"panda_joint{i}" for i in range(1, 8))
BODIES = tuple(f"panda_link{i}" for i in range(1, 8))
CAPSULES: tuple[tuple[tuple[str, float, tuple[float, ...]], ...], ...] = (
    (("link1", 0.06, (0, 0, -0.19, 0, 0, -0.06)),),
    (("link2", 0.06, (0, 0, 0, 0, -0.20, 0)),),
    (("link3", 0.055, (0, 0, -0.12, 0, 0, -0.03)),),
    (
        ("elbow", 0.055, (0, 0, -0.05, 0, 0, 0.05)),
        ("link4", 0.05, (-0.0825, 0.07, 0, -0.0825, 0.25, 0)),
    ),
    (("link5", 0.05, (0, 0, -0.22, 0, 0, -0.08)),),
    (("link6", 0.045, (0, 0, -0.03, 0.088, 0, -0.03)),),
    (("link7", 0.04, (0, 0, -0.03, 0, 0, 0.06)),),
)
"""Per body: (name, radius [m], fromto in the body frame [m]) of its collision capsules
(module docstring: an estimate)."""
WHY = "link 1 stands on it at every angle, link 2 turns about joint 2 above it."
"""Why the base's contacts with links 1 and 2 are excluded (a comment in the file)."""
BASE_RADIUS, BASE_HEIGHT = 0.06, 0.14
"""The base column under link 1 [m] (an estimate)."""


def _body(i: int, indent: str) -> list[str]:
    a, d, alpha = PANDA_MDH[i]
    pos = (a, -d * math.sin(alpha), d * math.cos(alpha))  # Rx(alpha) Tx(a) Tz(d)
    quat = (math.cos(alpha / 2), math.sin(alpha / 2), 0.0, 0.0)
    inertia = 0.4 * PANDA_MASSES[i] * 0.06**2
    lines = [
        f'{indent}<body name="{BODIES[i]}" pos="{numbers(pos)}" quat="{numbers(quat)}">',
        f'{indent}  <inertial pos="0 0 0" mass="{PANDA_MASSES[i]!r}" '
        f'diaginertia="{numbers((inertia,) * 3)}"/>',
        f'{indent}  <joint name="{JOINTS[i]}" '
        f'range="{numbers((PANDA_LOWER[i], PANDA_UPPER[i]))}"/>',
    ]
    for name, radius, fromto in CAPSULES[i]:
        lines.append(
            f'{indent}  <geom name="{name}" class="collision" size="{radius!r}" '
            f'fromto="{numbers(fromto)}"/>'
        )
    if i + 1 < len(PANDA_MDH):
        lines += _body(i + 1, indent + "  ")
    else:
        lines.append(f'{indent}  <site name="flange" pos="0 0 {PANDA_FLANGE_D!r}" group="5"/>')
    return [*lines, f"{indent}</body>"]


def panda_mjcf() -> str:
    """The arm-only MJCF of the Panda (module docstring)."""
    actuators = [
        f'    <position name="actuator{i + 1}" joint="{j}" '
        f'ctrlrange="{numbers((PANDA_LOWER[i], PANDA_UPPER[i]))}" '
        f'forcerange="{numbers((-PANDA_MAX_TORQUE[i], PANDA_MAX_TORQUE[i]))}"/>'
        for i, j in enumerate(JOINTS)
    ]
    body = "\n".join(_body(0, "      "))
    return f"""<!-- Franka Emika Panda, written by rotclone_sim.models.panda_mjcf from its
     modified DH table (models.panda_arm: Franka's robot and interface specifications, via
     RTB's DH.Panda). Regenerate with `rotclone scenes`; do not edit by hand. qpos are the
     MDH joint angles; the site `flange` is frame F, the MDH product. -->
<mujoco model="panda">
  <compiler angle="radian" autolimits="true"/>
  <option integrator="implicitfast"/>

  <default>
    <default class="panda">
      <joint axis="0 0 1" armature="0.1" damping="1" actuatorgravcomp="true"/>
      <position kp="500" kv="50"/>
      <default class="collision">
        <geom type="capsule" group="3" rgba="0.92 0.92 0.92 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="panda_link0" childclass="panda">
      <geom name="base" class="collision" type="cylinder"
        size="{BASE_RADIUS!r} {BASE_HEIGHT / 2!r}" pos="0 0 {BASE_HEIGHT / 2!r}"/>
{body}
    </body>
  </worldbody>

{arm_tail("panda_link0", ("panda_link1", "panda_link2"), WHY, actuators, PANDA_READY)}"""


def write_panda_mjcf(out_dir: Path) -> Path:
    """Write ``<out_dir>/panda.xml`` (``panda_mjcf``); returns its path."""
    from rotclone_sim.writer import write_text

    return write_text(Path(out_dir) / "panda.xml", panda_mjcf())
