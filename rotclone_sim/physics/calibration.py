"""What modulus the flex slice stands for: the slice pressed on the board.

The slice settles on the board; then downward forces (``xfrc_applied``) on the nodes of its
top layer, each in proportion to the node's mass (its share of the slice: a uniform
pressure; the grid's corner nodes lie outside the cylinder and carry none), press it with a
total of ``LOADS_N``, each held ``HOLD_S``. The slice's compression is the mass-weighted
mean height of its top node layer over its bottom layer (so the give of the board contacts
is left out); the slope of load against compression between the two
loads is its compression stiffness k [N/m], and the modulus it stands for is ``k t / A`` (an
elastic slab of area A, thickness t). Elasticity bounds it: a slab free to bulge gives
exactly E A / t, a fully confined one E A / t (1 - nu) / ((1 + nu) (1 - 2 nu)); the board's
friction confines the bottom face only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from rotclone_sim.models.tomato import PHYSICS_OPTIONS, TomatoPreset, add_slice, node_grid_shape
from rotclone_sim.physics.rig import BOARD_TOP, board_root

SETTLE_S = 0.5
"""Settling of the slice on the board before the load [s]."""
LOADS_N = (1.0, 2.0)
"""Total loads on the top face [N]: about 4 and 8 times a 25 g slice's weight."""
HOLD_S = 0.5
"""Each load is held this long; the compression is averaged over its last tenth [s]."""


@dataclass(frozen=True)
class Compression:
    """A plate compression of one slice.

    Attributes:
        stiffness_n_per_m: slope of the plate force against the slice's compression [N/m].
        modulus_pa: the modulus it stands for, ``stiffness * t / A`` [Pa].
        young_pa: the flex's numerical ``young`` [Pa].
        confined_factor: (1 - nu) / ((1 + nu) (1 - 2 nu)), the fully confined slab's factor.
        compression_m: the slice's compression under the larger load [m]
            (``LOADS_N[1]``).
    """

    stiffness_n_per_m: float
    modulus_pa: float
    young_pa: float
    confined_factor: float
    compression_m: float


def compress(preset: TomatoPreset) -> Compression:
    """Press the flex slice of ``preset`` on the board with ``LOADS_N`` (module docstring)."""
    root = board_root("calibration", float(PHYSICS_OPTIONS["timestep"]))  # type: ignore[arg-type]
    add_slice(root, (0, 0, BOARD_TOP + preset.thickness / 2), preset)
    model = mujoco.MjModel.from_xml_string(root.to_xml_string(), root.get_assets())
    data = mujoco.MjData(model)
    nx, ny, _ = node_grid_shape()
    top, bottom = (
        [model.body(f"slice_{i}_{j}_{k}").id for i in range(nx) for j in range(ny)] for k in (1, 0)
    )
    dt = model.opt.timestep
    for _ in range(round(SETTLE_S / dt)):
        mujoco.mj_step(model, data)
    share = model.body_mass[top] / model.body_mass[top].sum()  # (nodes,)

    def thickness() -> float:
        return float(share @ (data.xpos[top, 2] - data.xpos[bottom, 2]))

    t0 = thickness()
    squeeze = []
    steps = round(HOLD_S / dt)
    for load in LOADS_N:
        data.xfrc_applied[top, 2] = -load * share
        heights = []
        for i in range(steps):
            mujoco.mj_step(model, data)
            if i >= steps - steps // 10:
                heights.append(thickness())
        squeeze.append(t0 - float(np.mean(heights)))
    k = (LOADS_N[1] - LOADS_N[0]) / (squeeze[1] - squeeze[0])
    area = math.pi * (preset.diameter / 2) ** 2
    nu = preset.poisson
    return Compression(
        stiffness_n_per_m=k,
        modulus_pa=k * preset.thickness / area,
        young_pa=preset.young,
        confined_factor=(1 - nu) / ((1 + nu) * (1 - 2 * nu)),
        compression_m=squeeze[1],
    )
