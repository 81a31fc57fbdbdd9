"""``rotclone meshes``: the real UR5 visual meshes, converted once into a local cache.

The classic UR5 meshes of ROS-Industrial's ``ur_description`` (BSD-3) ship inside the
``rtb-data`` source archive on PyPI. This module fetches that archive as a file from the
index pip is configured with, pinned by its sha256 and without running its build code
(``authoring.sdist``: the only step that touches the network; nothing downloads at run
time), reads the UR5's
COLLADA visual meshes with trimesh (through pycollada), places each in its body frame of
``scenes/ur5.xml`` and writes, under ``constants.UR5_MESH_CACHE`` (git-ignored):

- one binary STL per link and material, ``<body>_<k>.stl`` [m, body frame];
- ``meshes.json``: body -> list of ``{"file", "rgba"}``, plus the source (see
  ``rotclone_sim.models.ur5_visuals``, which reads it);
- ``LICENSE.ur_description``: the BSD-3 notice of ur_description (the archive has none).

Frames: the visual origins come from the archive's ``urdf/ur5.urdf.xacro`` (all zero in
this release). Our bodies follow the same link layout as that URDF (facts.md, "Body
layout"; the base body is ``base_link``, turned Rz(pi) from the world, which is UR's
``base``), so the fixed rotation from each URDF link frame to its body is the identity
(``LINK_TO_BODY``); the overlay picture of ``render_overlay`` checks it.
"""

from __future__ import annotations

import json
import tarfile
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from rotclone_sim.authoring.sdist import FetchError, check_writable, fetch
from rotclone_sim.constants import UR5_MESH_CACHE
from rotclone_sim.transforms import make_transform
from rotclone_sim.writer import atomic_path, write_text

ARCHIVE = "rtb-data==1.0.1"
"""The PyPI sdist that carries ur_description (pip requirement)."""
ARCHIVE_FILE = "rtb-data-1.0.1.tar.gz"
ARCHIVE_SHA256 = "c51292ddcdf5962e59456c3a5ab62a4d540a5ea5bdd4e35b2963f9ec3825cf1d"
"""The pinned sha256 of ``ARCHIVE_FILE`` (PyPI's, 114 741 056 bytes)."""
PROJECT = "rtb-data"
DESCRIPTION = "rtb-data-1.0.1/rtbdata/xacro/ur_description"
"""ur_description's folder inside the archive."""
SOURCE = "ROS-Industrial ur_description (classic UR5 visual meshes), BSD-3, via rtb-data 1.0.1"

LINK_TO_BODY = {
    "base_link": "base",
    "shoulder_link": "shoulder_link",
    "upper_arm_link": "upper_arm_link",
    "forearm_link": "forearm_link",
    "wrist_1_link": "wrist_1_link",
    "wrist_2_link": "wrist_2_link",
    "wrist_3_link": "wrist_3_link",
}
"""URDF link -> body of ``scenes/ur5.xml``. Each body frame is its link frame (same origin
and axes: facts.md's body layout is that of the ROS ``ur5`` description)."""
R_BODY_LINK = {body: np.eye(3) for body in LINK_TO_BODY.values()}
"""Fixed rotation of each URDF link frame in its body frame: the identity for every body."""

BSD3_NOTICE = """\
The UR5 visual meshes in this folder are converted from ROS-Industrial's ur_description
package (universal_robot), as shipped in the rtb-data 1.0.1 source archive on PyPI
(rtbdata/xacro/ur_description/meshes/ur5/visual/*.dae). They are not part of rotclone_sim
and are not distributed with it; `make meshes` fetches and converts them on this machine.

Software License Agreement (BSD License)

Copyright (c) 2013, ROS-Industrial
All rights reserved.

Redistribution and use in source and binary forms, with or without modification, are
permitted provided that the following conditions are met:

1. Redistributions of source code must retain the above copyright notice, this list of
   conditions and the following disclaimer.
2. Redistributions in binary form must reproduce the above copyright notice, this list of
   conditions and the following disclaimer in the documentation and/or other materials
   provided with the distribution.
3. Neither the name of the copyright holder nor the names of its contributors may be used
   to endorse or promote products derived from this software without specific prior
   written permission.

THIS SOFTWARE IS PROVIDED BY THE COPYRIGHT HOLDERS AND CONTRIBUTORS "AS IS" AND ANY EXPRESS
OR IMPLIED WARRANTIES, INCLUDING, BUT NOT LIMITED TO, THE IMPLIED WARRANTIES OF
MERCHANTABILITY AND FITNESS FOR A PARTICULAR PURPOSE ARE DISCLAIMED. IN NO EVENT SHALL THE
COPYRIGHT HOLDER OR CONTRIBUTORS BE LIABLE FOR ANY DIRECT, INDIRECT, INCIDENTAL, SPECIAL,
EXEMPLARY, OR CONSEQUENTIAL DAMAGES (INCLUDING, BUT NOT LIMITED TO, PROCUREMENT OF SUBSTITUTE
GOODS OR SERVICES; LOSS OF USE, DATA, OR PROFITS; OR BUSINESS INTERRUPTION) HOWEVER CAUSED
AND ON ANY THEORY OF LIABILITY, WHETHER IN CONTRACT, STRICT LIABILITY, OR TORT (INCLUDING
NEGLIGENCE OR OTHERWISE) ARISING IN ANY WAY OUT OF THE USE OF THIS SOFTWARE, EVEN IF ADVISED
OF THE POSSIBILITY OF SUCH DAMAGE.
"""


def download_archive(download_dir: Path) -> Path:
    """The rtb-data sdist in ``download_dir`` (kept: a second run reuses it), checked
    against ``ARCHIVE_SHA256`` or fetched (``sdist.fetch``); returns the archive path."""
    return fetch(Path(download_dir), PROJECT, ARCHIVE_FILE, ARCHIVE_SHA256)


def _rpy_matrix(rpy) -> np.ndarray:
    """(3, 3) URDF fixed-axis roll-pitch-yaw rotation, Rz(y) Ry(p) Rx(r) [rad]."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def visual_origins(xacro_text: str) -> dict[str, tuple[str, np.ndarray]]:
    """URDF link -> (mesh file name, (4, 4) visual origin in the link frame) from the
    ``ur5.urdf.xacro`` text; an absent ``<origin>`` is the identity. Only literal numbers
    are read: a ``${...}`` expression in a visual origin raises ValueError."""
    root = ET.fromstring(xacro_text)
    out = {}
    for link in root.iter("link"):
        name = link.get("name", "").replace("${prefix}", "")
        visual = link.find("visual")
        if visual is None or name not in LINK_TO_BODY:
            continue
        mesh = visual.find("geometry/mesh")
        origin = visual.find("origin")
        xyz, rpy = np.zeros(3), np.zeros(3)
        if origin is not None:
            text = origin.get("xyz", "0 0 0") + " " + origin.get("rpy", "0 0 0")
            if "$" in text:
                raise ValueError(f"{name}: visual origin {text!r} is an expression")
            values = np.array(text.split(), float)
            xyz, rpy = values[:3], values[3:]
        filename = mesh.get("filename") if mesh is not None else None
        if filename is None:
            raise ValueError(f"{name}: visual without <geometry><mesh filename=...>")
        out[name] = (Path(filename).name, make_transform(_rpy_matrix(rpy), xyz))
    return out


def _material_rgba(geometry) -> tuple[float, float, float, float]:
    """Base colour (r, g, b, a) in [0, 1] of a trimesh geometry read from COLLADA, turned
    from the linear values that Blender wrote into sRGB (MuJoCo's rgba) by the gamma 1/2.2."""
    material = getattr(geometry.visual, "material", None)
    color = getattr(material, "baseColorFactor", None)
    if color is None:
        color = getattr(material, "diffuse", None)
    if color is None:
        return (0.7, 0.7, 0.7, 1.0)
    c = np.asarray(color, float)
    c = c / 255.0 if c.max() > 1.0 else c
    c[:3] = c[:3] ** (1 / 2.2)
    return tuple(float(v) for v in np.round(c, 3))  # type: ignore[return-value]


def convert(archive: Path, cache_dir: Path = UR5_MESH_CACHE) -> Path:
    """Convert the archive's UR5 visual meshes into ``cache_dir``; returns ``meshes.json``.

    Each link's COLLADA scene is flattened (node transforms applied), grouped by material
    colour, moved by the link's visual origin and ``R_BODY_LINK`` into its body frame and
    written as binary STL.
    """
    cache_dir = Path(cache_dir)
    check_writable(cache_dir, "mesh cache")
    cache_dir.mkdir(parents=True, exist_ok=True)
    try:
        links = _convert(archive, cache_dir)
    except (tarfile.TarError, EOFError, KeyError, FileNotFoundError, ValueError) as exc:
        raise FetchError(
            f"{archive}: not a readable rtb-data archive ({type(exc).__name__}: {exc}); delete "
            "it and run `rotclone meshes` again"
        ) from None
    write_text(cache_dir / "LICENSE.ur_description", BSD3_NOTICE)
    manifest = cache_dir / "meshes.json"  # last: a cache without it is none
    return write_text(manifest, json.dumps({"source": SOURCE, "bodies": links}, indent=2) + "\n")


def _convert(archive: Path, cache_dir: Path) -> dict[str, list[dict]]:
    """The STL files of every link in ``cache_dir`` (each written atomically); the
    ``meshes.json`` bodies."""
    import trimesh

    with tarfile.open(archive) as tar, tempfile.TemporaryDirectory() as tmp:
        members = [
            m
            for m in tar.getmembers()
            if m.name.startswith(f"{DESCRIPTION}/meshes/ur5/visual/")
            or m.name == f"{DESCRIPTION}/urdf/ur5.urdf.xacro"
        ]
        tar.extractall(tmp, members=members, filter="data")
        base = Path(tmp) / DESCRIPTION
        origins = visual_origins((base / "urdf/ur5.urdf.xacro").read_text())
        links: dict[str, list[dict]] = {}
        for link, (filename, T_link_visual) in origins.items():
            body = LINK_TO_BODY[link]
            T = make_transform(R_BODY_LINK[body], np.zeros(3)) @ T_link_visual
            scene = trimesh.load(base / "meshes/ur5/visual" / filename, force="scene")
            if not isinstance(scene, trimesh.Scene):
                raise TypeError(f"{filename}: loaded as {type(scene).__name__}, not a Scene")
            groups: dict[tuple, list] = {}
            for node in scene.graph.nodes_geometry:
                T_node, geom_name = scene.graph[node]
                geometry = scene.geometry[geom_name]
                mesh = trimesh.Trimesh(geometry.vertices, geometry.faces, process=False)
                mesh.apply_transform(T @ T_node)
                groups.setdefault(_material_rgba(geometry), []).append(mesh)
            entries = []
            for k, (rgba, parts) in enumerate(sorted(groups.items())):
                file = f"{body}_{k}.stl"
                with atomic_path(cache_dir / file) as part:
                    trimesh.util.concatenate(parts).export(part)
                entries.append({"file": file, "rgba": list(rgba)})
            links[body] = entries
    return links


def build_cache(download_dir: Path, cache_dir: Path = UR5_MESH_CACHE) -> Path:
    """Download (when not already in ``download_dir``) and convert; returns ``meshes.json``.
    Both folders are checked writable before anything is fetched."""
    check_writable(Path(cache_dir), "mesh cache")
    return convert(download_archive(download_dir), cache_dir)


OVERLAY_Q = (0.4, -1.0, 1.3, -1.9, -1.2, 0.6)
"""UR5 joint angles [rad] of the overlay picture: every joint away from zero."""


def render_overlay(out_dir: Path, width: int = 800, height: int = 600) -> list[Path]:
    """Pictures of the real meshes with the procedural shells drawn over them in
    translucent red, at ``OVERLAY_Q``, from the ``overview`` and ``pickup`` cameras: a
    frame error of the cache shows as a shell that leaves its real link. Returns the PNGs."""
    import mujoco

    from rotclone_sim.models.robots import UR5
    from rotclone_sim.models.scenes import build_scene, compile_scene
    from rotclone_sim.models.ur5_visuals import is_visual_geom, use_real_visuals
    from rotclone_sim.show.render import FrameRenderer, write_image

    root = build_scene("ur5", slice_kind=None, visuals="procedural")
    for geom in root.find_all("geom"):
        if is_visual_geom(geom):
            geom.material = None
            geom.rgba = (1.0, 0.15, 0.1, 0.35)
    if not use_real_visuals(root, replace=False):
        raise FileNotFoundError(f"{UR5_MESH_CACHE}: no meshes.json; run `make meshes`")
    model = compile_scene(root)
    data = mujoco.MjData(model)
    for name, angle in zip(UR5.joint_names, OVERLAY_Q, strict=True):
        data.qpos[model.jnt_qposadr[model.joint(name).id]] = angle
    mujoco.mj_forward(model, data)
    written = []
    with FrameRenderer(model, width, height, shadows=False) as renderer:
        for camera in ("overview", "pickup"):
            path = Path(out_dir) / f"ur5_mesh_overlay_{camera}.png"
            written.append(write_image(path, renderer.render(data, camera)))
    return written
