"""The cutting board's collision geoms: tiles where the slice lies, so that MuJoCo keeps every
contact of the flex slice with the board.

MuJoCo keeps at most ``mjMAXCONPAIR`` (50) contacts of a flex with one geom: past that it
keeps 50 spread out by farthest-point selection and drops the rest (``filterFlexContacts``
in MuJoCo's ``engine_collision_driver.c``). The slice's bottom tetrahedra make about 290
contacts with the board (its 5 x 5 cells) and 580 on a flex refined once, so on one board
geom the slice rested on 50 of them and sank into the board by how light its nodes are:
0.24 mm (0.60 mm refined), and a pierce's drag pushed it 0.3 mm (0.7 mm refined) further,
shortening every channel by as much (measured, physics model 5). On tiles of ``TILE`` the
most contacts one tile meets is 17 (refined: 40) and the slice rests 0.04-0.08 mm in
(measured: ``tests/test_board.py``).

The board is one body, ``board``: a patch of ``PATCH_TILES`` x ``PATCH_TILES`` square tiles
centred under the slice (``board_tile_{i}_{j}``) and four rim boxes to the board's edges
(``board_rim_{side}``), the same top, friction and collision bits as one box. A scene
without the flex slice (the planner's) keeps the single geom ``board``.
"""

from __future__ import annotations

import numpy as np

from rotclone_sim.errors import SceneError

TILE = 0.015
"""Side of a tile [m]: 4.4 across the 66 mm slice."""
PATCH_TILES = 8
"""Tiles along each side of the patch: 120 mm, the largest slice of the population (75 mm)
with a 15 mm position error on every side, its centre on a tile corner."""
BOARD_FRICTION = (0.5, 0.005, 0.0001)
"""Sliding, torsional and rolling friction of the board: the one box's figures of earlier
models, unchanged (sliding 0.5, MuJoCo's torsional and rolling defaults)."""


def add_board_geoms(body, size, tiled: bool, **attributes) -> None:
    """Add the board's geoms to its body (centred on it).

    Args:
        body: the dm_control mjcf ``body`` of the board, at the board's centre.
        size: (3,) full extents of the board (x, y, z) [m]; the patch must fit inside it.
        tiled: tiles and rim (module docstring), or one box geom named ``board``.
        attributes: more geom attributes (material, conaffinity, ...), the same on each.
    """
    half = np.asarray(size, float) / 2
    common = {"type": "box", "friction": BOARD_FRICTION, **attributes}
    if not tiled:
        body.add("geom", name="board", size=half, **common)
        return
    patch = PATCH_TILES * TILE / 2
    if not np.all(half[:2] > patch):
        raise SceneError(
            f"add_board_geoms: a board {tuple(size)} m has no room for the {2 * patch} m patch"
        )
    edges = -patch + TILE * np.arange(PATCH_TILES)
    for i, x in enumerate(edges):
        for j, y in enumerate(edges):
            centre = (x + TILE / 2, y + TILE / 2, 0.0)
            body.add("geom", name=f"board_tile_{i}_{j}", size=(TILE / 2, TILE / 2, half[2]),
                     pos=centre, **common)  # fmt: skip
    rim_x, rim_y = (half[0] - patch) / 2, (half[1] - patch) / 2
    rims = {
        "east": ((patch + rim_x, 0, 0), (rim_x, half[1], half[2])),
        "west": ((-patch - rim_x, 0, 0), (rim_x, half[1], half[2])),
        "north": ((0, patch + rim_y, 0), (patch, rim_y, half[2])),
        "south": ((0, -patch - rim_y, 0), (patch, rim_y, half[2])),
    }
    for side, (centre, extent) in rims.items():
        body.add("geom", name=f"board_rim_{side}", size=extent, pos=centre, **common)
