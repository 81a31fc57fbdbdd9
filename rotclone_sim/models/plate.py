"""The plate a pick-and-place sets the slice down on: a flat, rimless disc on the table.

Its top is level with the cutting board's (``BOARD_TOP_Z``), so that a take's place phase,
written in the slice frame, sits at the same heights over the plate as the pick over the
board. It takes contype bits 1 and 2 (the slice and the tines, like the board) and has the
board's friction. Add it with ``add_plate``; the geom is named ``PLATE_GEOM``.
"""

from __future__ import annotations

import numpy as np

from rotclone_sim.constants import BOARD_TOP_Z
from rotclone_sim.errors import SceneError

PLATE_GEOM = "plate"
"""Name of the plate's geom (and body)."""
PLATE_RADIUS = 0.10
"""Radius of the plate [m]: a 20 cm flat plate (dinner plates are 25-28 cm across with a rim;
the flat well they hold food on is about 20 cm)."""
PLATE_TOP_Z = BOARD_TOP_Z
"""Height of the plate's top above the table [m]: the board's (module docstring)."""
PLATE_FRICTION = (0.5, 0.005, 0.0001)
"""The board's friction (sliding, torsional, rolling)."""
PLATE_CONAFFINITY = 3
"""Accepts contype bits 1 (the slice) and 2 (the tines)."""


def add_plate(root, xy: tuple[float, float], z0: float = 0.0, radius: float = PLATE_RADIUS) -> None:
    """Add the plate, centred at ``xy`` (x, y) [m], standing on a surface at height ``z0``.

    Args:
        root: a dm_control ``mjcf.RootElement``; the plate goes under its worldbody.
        xy: the plate's centre on the table [m].
        z0: the height of the surface it stands on [m] (the table's top: 0).
        radius: its radius [m] (a platter for a row of slices is wider).
    """
    x, y = (float(v) for v in xy)
    if not np.isfinite([x, y, z0, radius]).all() or radius <= 0:
        raise SceneError(
            f"add_plate: xy {xy!r}, z0 {z0!r}, radius {radius!r}; give finite figures [m]"
        )
    if root.find("material", "plate") is None:
        root.asset.add("material", name="plate", rgba=(0.95, 0.95, 0.92, 1))
    body = root.worldbody.add("body", name=PLATE_GEOM, pos=(x, y, z0 + PLATE_TOP_Z / 2))
    body.add(
        "geom",
        name=PLATE_GEOM,
        type="cylinder",
        size=(radius, PLATE_TOP_Z / 2),
        material="plate",
        friction=PLATE_FRICTION,
        conaffinity=PLATE_CONAFFINITY,
    )


def add_placed_slice(root, name: str, xy: tuple[float, float], diameter: float, thickness: float):
    """A slice already placed on the plate, as a rigid disc lying flat at ``xy`` [m] (the
    next slice lands beside it, or on it): a cylinder geom of the slice's size on the plate's
    top, touching the slice (contype bit 1) like the board."""
    root.worldbody.add(
        "geom",
        name=name,
        type="cylinder",
        pos=(float(xy[0]), float(xy[1]), PLATE_TOP_Z + thickness / 2),
        size=(diameter / 2, thickness / 2),
        rgba=(0.86, 0.16, 0.12, 1.0),
        friction=PLATE_FRICTION,
        conaffinity=PLATE_CONAFFINITY,
    )
