"""The tomato slice: material presets and the MuJoCo 4 flexcomp that models it.

The slice is a 3D flex (``flexcomp type="cylinder" dim="3"``) whose vertices are driven by a
trilinear grid of node bodies (``dof="trilinear"``, ``SLICE_CELLS`` cells): the cheapest 3D
soft body that runs without warnings under MuJoCo 4's ``discrete`` integrator. The node
bodies are named ``{name}_{i}_{j}_{k}`` (grid indices along x, y, z); they are what the skewer
(``rotclone_sim.physics.skewer``) captures.

Figures from reference/facts.md: a medium tomato is about 66 mm across; a slice weighs about
20-25 g at 6.4 mm and 27-35 g at 12 mm; tissue Young's modulus 0.2-0.6 MPa (mesocarp cells
0.6 +- 0.3 MPa instantaneous, 0.22 +- 0.08 MPa equilibrium), Poisson 0.3-0.45, knife friction
about 0.18, density 1000-1050 kg/m^3.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotclone_sim.constants import SLICE_DIAMETER, SLICE_THICKNESS
from rotclone_sim.errors import ConfigError

SLICE_CELLS = (5, 5, 1)
"""Trilinear grid cells along x, y, z: 6 x 6 x 2 = 72 node bodies. Five cells put node rows at
+-6.5 mm, where the tines of a centred fork pass (4 x 4 leaves the outer tines 7 mm from any
row; 6 x 6 runs at two thirds of the speed). One cell through the thickness: two node layers
(top and bottom faces); more layers make the flex stiffness ill-conditioned (mjWARN_INERTIA)."""
SLICE_VERTEX_COUNT = (8, 8, 3)
"""Flex vertices of the cylinder grid along x, y, z (157 vertices, 308 tetrahedra)."""
FLEX_RADIUS = 0.0005
"""Collision radius of each flex vertex [m]."""
CONTACT_SOLREF = (0.005, 1.0)
"""Slice contacts: time constant 2.5 timesteps, critically damped. The default 0.02 s lets
the slice sink 0.5 mm into the board and ring at 15-40 Hz (measured)."""

PHYSICS_OPTIONS: dict[str, object] = {
    "timestep": 0.002,
    "integrator": "discrete",
    "cone": "elliptic",
    "solver": "CG",
}
"""``<option>`` attributes the composed scene must use. MuJoCo 4 raises at step time for flex
elasticity under the implicit integrators, so ``discrete``. At 2 ms the slice on the board,
the skewer scene and the UR5 scene with the skewer run without warnings (measured); PGS is
not supported with flex under ``discrete``. CG: the UR5 pickup runs at 1.9x real time
against 1.6x with Newton, with the same outcomes (measured); fewer Newton iterations
instead make the flex stiffness solve under-converge (mjWARN_INERTIA)."""


@dataclass(frozen=True)
class TomatoPreset:
    """Material and skewer figures of one kind of slice.

    Attributes:
        name: registry key.
        young: flex Young's modulus [Pa], a numerical stand-in. The measured tissue modulus
            is 0.2-0.6 MPa, but above about 1e5 Pa (with the damping below) the discrete
            integrator reports an ill-conditioned flex (measured here), so both presets are
            scaled down by the same factor: the firm/ripe ratio 8/3 follows the
            instantaneous/equilibrium ratio 0.6/0.22. Pressed on the board, the flex
            compresses as an elastic slab of 0.99-1.00 x ``young`` (``physics.calibration``):
            it bends like flesh about 5-6x softer than the published figure.
        poisson: Poisson's ratio (tissue 0.3-0.45); 0.45 made the ripe slice's stiffness
            ill-conditioned (mjWARN_INERTIA) once captured, so both use 0.4.
        damping: flex Rayleigh damping [s]. Young x damping of 400 Pa s warned in a skewer
            run and 500 on the board (measured), so both stay at or below 240 Pa s.
        mass: slice mass [kg]: 25 g, between the 20-25 g (6.4 mm) and 27-35 g (12 mm)
            figures for an 8 mm slice.
        diameter: slice diameter [m] (medium tomato about 66 mm).
        thickness: slice thickness [m].
        friction: sliding friction of the slice on the board and the fork body.
        tissue_modulus: Young's modulus of the flesh [Pa], the published figure (not the
            flex's numerical ``young``): it sets the grip of the flesh on the tines
            (``rotclone_sim.physics.tissue``). Firm 0.5 MPa (0.4-0.6 MPa), ripe 0.15 MPa
            (0.1-0.2 MPa): facts.md, after J. Hort. Sci. 39:284 (1964).
        toughness: fracture toughness of the flesh [N/m] (Mu, Xue & Jia 2019: 130 N/m); no
            published figure separates ripe from firm, so both use it.
        steel_friction: friction coefficient of the flesh on steel (Mu, Xue & Jia 2019:
            knife-tomato 0.18).
    """

    name: str
    young: float
    poisson: float
    damping: float
    mass: float
    diameter: float
    thickness: float
    friction: float
    tissue_modulus: float
    toughness: float
    steel_friction: float

    @property
    def weight(self) -> float:
        """Weight of the slice [N] under standard gravity."""
        return self.mass * 9.81

    @property
    def density(self) -> float:
        """The slice's mass over its disc's volume [kg/m^3] (firm and ripe: 913)."""
        return self.mass / (np.pi * (self.diameter / 2) ** 2 * self.thickness)


PRESETS: dict[str, TomatoPreset] = {
    "firm": TomatoPreset(
        name="firm",
        young=8.0e4,
        poisson=0.40,
        damping=0.003,
        mass=0.025,
        diameter=SLICE_DIAMETER,
        thickness=SLICE_THICKNESS,
        friction=0.5,
        tissue_modulus=0.5e6,
        toughness=130.0,
        steel_friction=0.18,
    ),
    "ripe": TomatoPreset(
        name="ripe",
        young=3.0e4,
        poisson=0.40,
        damping=0.008,
        mass=0.025,
        diameter=SLICE_DIAMETER,
        thickness=SLICE_THICKNESS,
        friction=0.5,
        tissue_modulus=0.15e6,
        toughness=130.0,
        steel_friction=0.18,
    ),
}
"""The two slices of the benchmark."""


def get_preset(name: str) -> TomatoPreset:
    """The preset called ``name``; raises ConfigError naming the valid ones."""
    try:
        return PRESETS[name]
    except KeyError:
        raise ConfigError(
            f"tomato preset: unknown name {name!r}; use one of {sorted(PRESETS)}"
        ) from None


def resolve_preset(tomato: str | TomatoPreset) -> TomatoPreset:
    """A preset given by name (``PRESETS``) or as itself (e.g. a drawn variant)."""
    return tomato if isinstance(tomato, TomatoPreset) else get_preset(tomato)


def add_slice(
    root,
    center_xyz,
    preset: TomatoPreset,
    name: str = "slice",
    yaw: float = 0.0,
    cells: tuple[int, int, int] = SLICE_CELLS,
) -> None:
    """Add the slice flexcomp to a dm_control ``mjcf.RootElement``, under its worldbody.

    The flexcomp sits in a jointless body ``{name}_wrapper`` at the world origin (a
    flexcomp whose parent body has joints no longer compiles in MuJoCo 4, and the node
    bodies carry their own slide joints), so that a contact sensor with ``subtree2`` the
    wrapper sees every contact of the slice.

    Args:
        root: the model to extend (its ``<option>`` must follow ``PHYSICS_OPTIONS``).
        center_xyz: (3,) world position of the slice centre [m] (on a board whose top is at
            z = 0.012 this is z = 0.012 + thickness / 2).
        preset: the material.
        name: flexcomp name; the node bodies are ``{name}_{i}_{j}_{k}``.
        yaw: turn of the slice's node grid about the vertical through its centre [rad]
            (the wrapper is turned; the grid stays centred on ``center_xyz``).
        cells: trilinear cells along x, y, z (``SLICE_CELLS``; a refined grid checks that
            the physics converges).
    """
    center = np.asarray(center_xyz, dtype=float)
    if center.shape != (3,) or not np.all(np.isfinite(center)):
        raise ConfigError(f"add_slice: center_xyz must be 3 finite numbers [m], got {center_xyz!r}")
    nx, ny, nz = vertex_count(cells)
    spacing = (preset.diameter / (nx - 1), preset.diameter / (ny - 1), preset.thickness / (nz - 1))
    c, s = np.cos(yaw), np.sin(yaw)
    local = np.array([c * center[0] + s * center[1], -s * center[0] + c * center[1], center[2]])
    wrapper = root.worldbody.add("body", name=f"{name}_wrapper", euler=(0.0, 0.0, yaw))
    flex = wrapper.add(
        "flexcomp",
        name=name,
        type="cylinder",
        dim=3,
        dof="trilinear",
        count=vertex_count(cells),
        spacing=spacing,
        cellcount=cells,
        pos=local,
        mass=preset.mass,
        radius=FLEX_RADIUS,
        rgba=(0.86, 0.16, 0.12, 1.0),
    )
    flex.elasticity.set_attributes(
        young=preset.young, poisson=preset.poisson, damping=preset.damping
    )
    flex.contact.set_attributes(
        selfcollide="none", friction=(preset.friction, 0.005, 0.0001), solref=CONTACT_SOLREF
    )
    flex.edge.set_attributes(equality="false")


def vertex_count(cells: tuple[int, int, int]) -> tuple[int, int, int]:
    """Flex vertices of the cylinder grid for trilinear ``cells``: ``SLICE_VERTEX_COUNT``
    for the model's cells, as many more across as a refined grid has more cells (so that
    every cell holds vertices and every node moves)."""
    extra = (cells[0] - SLICE_CELLS[0], cells[1] - SLICE_CELLS[1], 0)
    x, y, z = (int(n + e) for n, e in zip(SLICE_VERTEX_COUNT, extra, strict=True))
    return x, y, z


def node_grid_shape() -> tuple[int, int, int]:
    """Number of trilinear node bodies along x, y, z: ``SLICE_CELLS + 1``."""
    nx, ny, nz = (c + 1 for c in SLICE_CELLS)
    return nx, ny, nz
