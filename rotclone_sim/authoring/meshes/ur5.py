"""Procedural visual shells of the UR5, each in its body frame of ``scenes/ur5.xml``.

The fallback look when the real ur_description meshes are not cached (``make meshes``):
each link's collision primitives of ``scenes/ur5.xml`` (fitted to the real meshes),
inset by ``INSET``, in grey, with blue caps on the ends of the joint housings. So the
shells always lie inside the collision geoms.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import trimesh

from rotclone_sim.authoring.meshes.shapes import union
from rotclone_sim.constants import SCENES_DIR
from rotclone_sim.transforms import make_transform

INSET = 0.002
"""How far each shell lies inside its collision primitive [m]."""
CAP_PROUD = 0.0015
"""How far a cap stands out of its housing's shell [m] (still inside the primitive)."""
STEMS = {
    "base": "base",
    "shoulder_link": "shoulder",
    "upper_arm_link": "upper_arm",
    "forearm_link": "forearm",
    "wrist_1_link": "wrist_1",
    "wrist_2_link": "wrist_2",
    "wrist_3_link": "wrist_3",
}
"""Body -> mesh file stem; the caps of a body are ``<stem>_caps``."""


def _required(element: ET.Element, attribute: str) -> str:
    """The ``attribute`` of an MJCF ``element``; raises ValueError when it is missing."""
    value = element.get(attribute)
    if value is None:
        raise ValueError(
            f"{SCENES_DIR / 'ur5.xml'}: <{element.tag}> without the '{attribute}' attribute"
        )
    return value


def _pose(geom: ET.Element) -> np.ndarray:
    """(4, 4) pose of an MJCF geom in its body frame (pos, quat w x y z)."""
    pos = np.array(geom.get("pos", "0 0 0").split(), float)
    w, x, y, z = np.array(geom.get("quat", "1 0 0 0").split(), float)
    R = trimesh.transformations.quaternion_matrix([w, x, y, z])[:3, :3]
    return make_transform(R, pos)


def _primitive(kind: str, size: np.ndarray, inset: float) -> trimesh.Trimesh:
    """A capsule, cylinder (axis z) or box of MJCF ``size`` shrunk by ``inset`` [m]."""
    if kind == "box":
        return trimesh.creation.box(extents=2 * (size - inset))
    r, h = size[0] - inset, size[1]
    if kind == "cylinder":
        return trimesh.creation.cylinder(radius=r, height=2 * (h - inset), sections=48)
    return trimesh.creation.capsule(height=2 * h, radius=r, count=[32, 32])


def _is_housing(kind: str, size: np.ndarray) -> bool:
    """A joint housing: a short, wide cylinder (the ones that get blue caps)."""
    return kind == "cylinder" and size[0] >= 0.04 and size[1] < 0.08


def ur5_meshes() -> dict[str, trimesh.Trimesh]:
    """File stem -> mesh [m] in the frame of the body that uses it."""
    root = ET.parse(SCENES_DIR / "ur5.xml").getroot()
    out = {}
    for body in root.iter("body"):
        name = _required(body, "name")
        stem = STEMS[name]
        shells, caps = [], []
        for geom in body.findall("geom"):
            if geom.get("class") != "collision":
                continue
            kind = geom.get("type", "capsule")
            size = np.array(_required(geom, "size").split(), float)
            T = _pose(geom)
            shells.append(_primitive(kind, size, INSET).apply_transform(T))
            if _is_housing(kind, size) and name not in ("base", "wrist_3_link"):
                r, h = size[0], size[1]
                for sign in (-1.0, 1.0):
                    z = sign * (h - INSET + CAP_PROUD - 0.0015)
                    cap = trimesh.creation.cylinder(radius=0.88 * r, height=0.003, sections=48)
                    caps.append(cap.apply_translation((0, 0, z)).apply_transform(T))
        out[stem] = union(shells)
        if caps:
            out[f"{stem}_caps"] = union(caps)
    return out
