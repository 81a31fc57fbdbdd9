"""Which visual meshes the UR5 wears: the real ones of the local cache, or the procedural shells.

``make meshes`` converts the classic UR5 visual meshes of ROS-Industrial's ur_description
(BSD-3) into ``constants.UR5_MESH_CACHE`` (git-ignored, never shipped). When its
``meshes.json`` is there, ``use_real_visuals`` swaps the UR5's procedural visual geoms
(class ``visual``: group 2, no contacts, no mass) for those meshes; otherwise the model
keeps its procedural shells. Collision geoms are never touched, so planning and physics
give the same results on every machine; only pictures differ, and every caption and sweep
manifest names the source (``visual_source``).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Literal

from rotclone_sim.constants import UR5_MESH_CACHE

Visuals = Literal["auto", "real", "procedural"]
"""``auto``: the real meshes when the cache is there; ``real``: those or an error;
``procedural``: the shells always (the exported scene files)."""

PROCEDURAL = "procedural shells"
REAL = "ur_description meshes (BSD-3)"


def cache_manifest(cache_dir: Path = UR5_MESH_CACHE) -> dict | None:
    """The cache's ``meshes.json`` (body -> meshes and colours), or None when absent."""
    path = Path(cache_dir) / "meshes.json"
    return json.loads(path.read_text()) if path.is_file() else None


def visual_source(robot: str = "ur5", cache_dir: Path = UR5_MESH_CACHE) -> str:
    """What the arm's visual geoms are made of under ``visuals="auto"``: ``REAL`` or
    ``PROCEDURAL`` (the Niryo One always wears its procedural shells: its meshes are GPL-3)."""
    return REAL if robot == "ur5" and cache_manifest(cache_dir) is not None else PROCEDURAL


def is_visual_geom(geom) -> bool:
    """Whether an mjcf geom element is of class ``visual`` (named or referenced)."""
    dclass = geom.dclass
    return (dclass if isinstance(dclass, str) else getattr(dclass, "dclass", None)) == "visual"


def use_real_visuals(root, cache_dir: Path = UR5_MESH_CACHE, replace: bool = True) -> bool:
    """Replace the visual geoms of a UR5 ``mjcf.RootElement`` by the cached real meshes.

    Returns False (and changes nothing) when the cache is absent. Geoms of class
    ``visual`` are removed from every body the cache covers (kept when ``replace`` is
    False: the overlay picture), and one mesh geom per cached material is added in their
    place, in the body frame (the cache is written in it).
    """
    manifest = cache_manifest(cache_dir)
    if manifest is None:
        return False
    for body_name, entries in manifest["bodies"].items():
        body = root.find("body", body_name)
        for geom in list(body.geom) if replace else []:
            if is_visual_geom(geom):
                geom.remove()
        for k, entry in enumerate(entries):
            stem = Path(entry["file"]).stem
            material = root.asset.add("material", name=f"real_{stem}", rgba=entry["rgba"])
            mesh = root.asset.add(
                "mesh", name=f"real_{stem}", file=str(Path(cache_dir) / entry["file"])
            )
            body.add(
                "geom",
                name=f"{body_name}_visual_{k}",
                dclass="visual",
                mesh=mesh,
                material=material,
            )
    return True
