"""Visual link shells of the Niryo One, each in its body frame of ``scenes/niryo_one.xml``.

Body frames are the URDF joint frames (``rotclone_sim.kinematics.niryo_one``): base_link is the
base frame; shoulder_link rotates about its z (joint_2 at z = 0.080 with axis -y);
arm_link runs along its x to joint_3 at x = 0.210; elbow_link carries joint_4 at
(0.0415, 0.030, 0); forearm_link runs along its z to joint_5 at z = 0.180; wrist_link
carries joint_6 at (0.0164, -0.0055, 0); hand_link has the flange at z = 0.0073 (its z is
the flange normal). The shapes are simple cylinders and rounded boxes sized like the real
arm (about 0.44 m reach); the collision primitives of the MJCF sit inside them.
"""

from __future__ import annotations

import trimesh

from rotclone_sim.authoring.meshes.shapes import cylinder_along, rounded_box, union

_X, _Y, _Z = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)


def _base_link() -> trimesh.Trimesh:
    """Foot plate and column up to the joint_1 bearing (z = 0.103) [m]."""
    return union(
        [
            rounded_box([0.16, 0.16, 0.016], 0.006, center=(0.0, 0.0, 0.008)),
            cylinder_along((0.0, 0.0, 0.055), _Z, 0.06, 0.078),
            cylinder_along((0.0, 0.0, 0.097), _Z, 0.052, 0.012),
        ]
    )


def _shoulder_link() -> trimesh.Trimesh:
    """Turntable and the bracket holding the joint_2 bearing [m]."""
    return union(
        [
            cylinder_along((0.0, 0.0, 0.004), _Z, 0.05, 0.016),
            rounded_box([0.07, 0.075, 0.07], 0.012, center=(0.0, 0.0, 0.045)),
            cylinder_along((0.0, 0.0, 0.080), _Y, 0.035, 0.08),
        ]
    )


def _arm_link() -> trimesh.Trimesh:
    """Upper arm between the joint_2 and joint_3 bearings (along x) [m]."""
    return union(
        [
            rounded_box([0.17, 0.05, 0.045], 0.012, center=(0.105, 0.0, 0.0)),
            cylinder_along((0.0, 0.0, 0.0), _Z, 0.032, 0.056),
            cylinder_along((0.21, 0.0, 0.0), _Z, 0.03, 0.054),
        ]
    )


def _elbow_link() -> trimesh.Trimesh:
    """Elbow housing around joint_3 with the joint_4 bearing at (0.0415, 0.03, 0) [m]."""
    return union(
        [
            cylinder_along((0.0, 0.0, 0.0), _Z, 0.028, 0.05),
            rounded_box([0.05, 0.05, 0.046], 0.01, center=(0.018, 0.02, 0.0)),
            cylinder_along((0.034, 0.03, 0.0), _X, 0.025, 0.016),
        ]
    )


def _forearm_link() -> trimesh.Trimesh:
    """Forearm tube along z to the wrist bracket at joint_5 (z = 0.180) [m]."""
    return union(
        [
            cylinder_along((0.0, 0.0, 0.075), _Z, 0.023, 0.13),
            cylinder_along((0.0, 0.0, 0.150), _Z, 0.019, 0.03),
            rounded_box([0.04, 0.012, 0.03], 0.004, center=(0.0, 0.022, 0.172)),
            rounded_box([0.04, 0.012, 0.03], 0.004, center=(0.0, -0.022, 0.172)),
        ]
    )


def _wrist_link() -> trimesh.Trimesh:
    """Wrist hub on joint_5 (axis z) reaching to joint_6 at (0.0164, -0.0055, 0) [m]."""
    return union(
        [
            cylinder_along((0.0, 0.0, 0.0), _Z, 0.016, 0.032),
            rounded_box([0.022, 0.026, 0.03], 0.005, center=(0.006, -0.003, 0.0)),
        ]
    )


def _hand_link() -> trimesh.Trimesh:
    """Tool flange disc on joint_6 (axis z), its face at z = 0.0073 [m]."""
    return union(
        [
            cylinder_along((0.0, 0.0, -0.001), _Z, 0.016, 0.008),
            cylinder_along((0.0, 0.0, 0.005), _Z, 0.012, 0.0046),
        ]
    )


def niryo_one_meshes() -> dict[str, trimesh.Trimesh]:
    """Visual meshes keyed by file stem (the body name), each in its body frame [m].

    ``make assets`` writes them as ``assets/meshes/niryo_one/<stem>.stl``.
    """
    return {
        "base_link": _base_link(),
        "shoulder_link": _shoulder_link(),
        "arm_link": _arm_link(),
        "elbow_link": _elbow_link(),
        "forearm_link": _forearm_link(),
        "wrist_link": _wrist_link(),
        "hand_link": _hand_link(),
    }
