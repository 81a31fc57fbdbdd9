"""Visual meshes of the UR5, each in its body frame of ``scenes/ur5.xml``.

Grey aluminium tubes and housings, blue joint caps: enough to read as a UR arm in a video.
"""

from __future__ import annotations

import trimesh

from rotclone_sim.authoring.meshes.shapes import capsule_between, cylinder_along, union

Y = (0.0, 1.0, 0.0)
Z = (0.0, 0.0, 1.0)


def _housing(center, axis, radius: float, length: float) -> trimesh.Trimesh:
    """A joint housing: a cylinder with slightly rounded rims."""
    return union(
        [
            cylinder_along(center, axis, radius, length - 0.01),
            cylinder_along(center, axis, radius - 0.005, length),
        ]
    )


def _cap(center, axis, radius: float) -> trimesh.Trimesh:
    """A thin blue joint cap on the end of a housing."""
    return cylinder_along(center, axis, radius * 0.92, 0.006)


def ur5_meshes() -> dict[str, trimesh.Trimesh]:
    """File stem -> mesh [m] in the frame of the body that uses it."""
    return {
        "base": union(
            [
                cylinder_along((0, 0, 0.03), Z, 0.075, 0.06),
                cylinder_along((0, 0, 0.075), Z, 0.062, 0.03),
            ]
        ),
        "shoulder": _housing((0, 0, -0.005), Z, 0.06, 0.12),
        "shoulder_caps": _cap((0, 0.066, 0), Y, 0.06),
        "upper_arm": union(
            [
                _housing((0, 0, 0), Y, 0.06, 0.13),
                capsule_between((0, -0.06, 0.05), (0, -0.06, 0.375), 0.045),
            ]
        ),
        "upper_arm_caps": _cap((0, 0.066, 0), Y, 0.06),
        "forearm": union(
            [
                _housing((0, 0.005, 0), Y, 0.055, 0.12),
                capsule_between((0, 0, 0.05), (0, 0, 0.35), 0.035),
                cylinder_along((0, 0, 0.37), Z, 0.04, 0.05),
            ]
        ),
        "forearm_caps": _cap((0, -0.058, 0), Y, 0.055),
        "wrist_1": _housing((0, 0.045, 0), Y, 0.04, 0.11),
        "wrist_2": _housing((0, 0, 0.045), Z, 0.04, 0.11),
        "wrist_caps": _cap((0, -0.012, 0), Y, 0.04),
        "wrist_3": union(
            [
                cylinder_along((0, 0.062, 0), Y, 0.04, 0.04),
                cylinder_along((0, 0.079, 0), Y, 0.032, 0.007),
            ]
        ),
    }
