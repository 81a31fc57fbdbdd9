"""The dinner fork: dimensions, the tip frame, and its MJCF model.

Fork frame F ("mount"): origin at the end of the handle, which is clamped on the robot
flange; +z runs along the handle away from the flange; x is across the fork's width.
The head is bent by ``BEND_ANGLE`` about x at the end of the handle, so the tines run along
``z_tip = (0, sin b, cos b)``. The tip frame (site ``tip``) sits at the centre of the four
tine tips: z along the tines (pointing out), y the face normal (the side a slice rests on
when the tines are horizontal), x = y cross z across the width. The bend lets the handle
clear the board when the tines lie flat: then the handle rises at ``BEND_ANGLE``.

``add_skewer`` gives the tines their collision bits: they pass through the slice (MuJoCo
cannot pierce a flex; ``physics.skewer`` models their hold on the flesh) and touch the board.

Figures from reference/facts.md: length 178-203 mm, head 19-25 mm wide, 4 tines 35-45 mm
long, 3 mm wide with 3-4 mm gaps, mass 40-85 g.
"""

from __future__ import annotations

import numpy as np

from rotclone_sim.constants import TINE_LENGTH, TINE_OFFSETS, TINE_RADIUS
from rotclone_sim.errors import SceneError
from rotclone_sim.transforms import make_transform, rot_x

HANDLE_LENGTH = 0.140
"""Mount to the bend, along F's z [m]."""
BEND_ANGLE = np.deg2rad(30.0)
"""Angle between handle and tines, about F's x [rad]."""
HANDLE_RADIUS = 0.003
"""Collision radius of the handle capsule [m]."""
NECK_LENGTH = 0.035
"""The last part of the handle before the bend [m]: it lifts the slice's edge when the
tines lie flat under it, so it belongs to the head."""
MASS = 0.050
"""Total mass [kg]."""

BEND_POINT_F = np.array([0.0, 0.0, HANDLE_LENGTH])
"""Where the head bends off the handle (the tine roots), in F [m]."""
R_MOUNT_TIP = rot_x(-BEND_ANGLE)
"""Orientation of the tip frame in F: z_tip = (0, sin b, cos b)."""
T_MOUNT_TIP = make_transform(R_MOUNT_TIP, BEND_POINT_F + TINE_LENGTH * R_MOUNT_TIP[:, 2])
"""Pose of the tip frame in the mount frame F, (4, 4)."""
TINE_CONTYPE = 2
"""contype of the tines: bit 2 only, so the slice (bit 1) passes through them."""
TINE_CONAFFINITY = 2
"""conaffinity of the tines: a board or table they should touch needs bit 2 (e.g. 3)."""


def build_fork_mjcf(mesh_dir: str):
    """The fork as a dm_control ``mjcf.RootElement`` (model ``fork``, one body ``fork``).

    Geoms (the fork head, which the pickup lets touch the slice: ``neck``, ``palm`` and
    ``tine_0`` .. ``tine_3`` of class ``tine``; the rest: ``handle``), one visual mesh.
    Sites: ``mount`` (frame F) and ``tip`` (the tip frame). Args: mesh_dir, the folder
    holding ``fork.stl`` (``make assets`` writes it).
    """
    from dm_control import mjcf

    from rotclone_sim.transforms import quat_wxyz

    root = mjcf.RootElement(model="fork")
    root.compiler.angle = "radian"
    root.compiler.autolimits = "true"
    root.compiler.meshdir = mesh_dir
    visual = root.default.add("default", dclass="visual")
    visual.geom.set_attributes(type="mesh", contype=0, conaffinity=0, group=2, density=0)
    collision = root.default.add("default", dclass="collision")
    collision.geom.set_attributes(group=3, type="capsule", rgba=(0.7, 0.7, 0.75, 1))
    tine = collision.add("default", dclass="tine")
    tine.geom.set_attributes(size=(TINE_RADIUS,))
    root.asset.add("mesh", name="fork", file="fork.stl")

    body = root.worldbody.add("body", name="fork")
    body.add("geom", dclass="visual", mesh="fork", rgba=(0.82, 0.83, 0.86, 1))
    neck_start = BEND_POINT_F - np.array([0.0, 0.0, NECK_LENGTH])
    for name, start, end in (
        ("handle", np.array([0.0, 0.0, 0.006]), neck_start),
        ("neck", neck_start, BEND_POINT_F - np.array([0.0, 0.0, 0.004])),
    ):
        body.add(
            "geom",
            name=name,
            dclass="collision",
            size=(HANDLE_RADIUS,),
            fromto=np.concatenate([start, end]),
        )
    body.add(
        "geom",
        name="palm",
        dclass="collision",
        type="box",
        size=(0.011, 0.0015, 0.005),
        pos=BEND_POINT_F + 0.003 * R_MOUNT_TIP[:, 2],
        quat=quat_wxyz(R_MOUNT_TIP),
    )
    for i, x in enumerate(TINE_OFFSETS):
        root_pt = BEND_POINT_F + np.array([x, 0.0, 0.0])
        tip_pt = root_pt + (TINE_LENGTH - TINE_RADIUS) * R_MOUNT_TIP[:, 2]
        body.add("geom", name=f"tine_{i}", dclass="tine", fromto=np.concatenate([root_pt, tip_pt]))
    # Mass: 50 g, spread as a slender rod along the handle (centre of mass mid-fork).
    com = T_MOUNT_TIP[:3, 3] / 2
    length = float(np.linalg.norm(T_MOUNT_TIP[:3, 3]))
    i_perp = MASS * length**2 / 12
    body.add("inertial", pos=com, mass=MASS, diaginertia=(i_perp, i_perp, MASS * 0.006**2 / 2))
    body.add("site", name="mount", size=(0.004,), rgba=(0, 0, 1, 1), group=4)
    body.add(
        "site",
        name="tip",
        pos=T_MOUNT_TIP[:3, 3],
        quat=quat_wxyz(R_MOUNT_TIP),
        size=(0.003,),
        rgba=(1, 0, 0, 1),
        group=4,
    )
    return root


def add_skewer(root) -> None:
    """Give the tines their collision bits: they touch the board and table, not the slice.

    Args:
        root: dm_control ``mjcf.RootElement`` holding the attached fork (``fork/tine_i``).
    """
    for i in range(len(TINE_OFFSETS)):
        tine = root.find("geom", f"fork/tine_{i}")
        if tine is None:
            raise SceneError(
                f"add_skewer: no geom fork/tine_{i}; attach the fork of "
                "rotclone_sim.models.fork.build_fork_mjcf under the prefix 'fork'"
            )
        tine.contype = TINE_CONTYPE
        tine.conaffinity = TINE_CONAFFINITY
