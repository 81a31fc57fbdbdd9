"""What a sweep computes: the grid of slice locations and the planner settings."""

from __future__ import annotations

import hashlib
import math
from dataclasses import asdict, dataclass
from pathlib import Path

from rotclone_sim.errors import ConfigError
from rotclone_sim.planning.registry import PlannerChoice
from rotclone_sim.provenance import demo_identity

MAX_CELLS = 1_000_000
"""The most cells a sweep plans (a 1 mm grid over 1 m x 1 m); more is refused before any
work (``--step`` too fine for the bounds)."""

PLANNER_FIELDS: dict[str, object] = {
    "planner": "grid",
    "eps_m": None,
    "delta_deg": None,
    "robot": "ur5",
}
"""The planner fields of a config and the value at which ``identity`` leaves each out: a
grid sweep's identity (and so its rows' config hash) is the one it had before sweeps took
other planners and arms, and a stored config without them is a grid sweep of the UR5."""
IDENTITY_DEFAULTS: dict[str, object] = {**PLANNER_FIELDS, "every_rotation": True}
"""Every field ``identity`` may leave out, and the value a stored config without it has: the
planner fields, and ``every_rotation`` (a sweep stored every rotation's row before it stored
a cell's best; ``identity`` names it only where it changes the rows: a grid sweep of more
than one rotation that stores the best alone)."""


@dataclass(frozen=True)
class SweepConfig(PlannerChoice):
    """Everything that changes a sweep's numbers (its identity guards resuming): the
    planner (``PlannerChoice``; a cell stores one row, its best, or with ``grid`` and
    ``every_rotation`` one per rotation) and the grid of slice centres below."""

    xmin: float = -1.0
    """grid xmin [m]"""
    xmax: float = 1.0
    """grid xmax [m]"""
    ymin: float = -1.0
    """grid ymin [m]"""
    ymax: float = 1.0
    """grid ymax [m]"""
    step: float = 0.025
    """grid spacing [m]; at most 1000000 cells a sweep"""
    every_rotation: bool = False
    """grid: store every rotation's best, not only the cell's (slower: each rotation's
    candidates are contact-checked up to its own first feasible one)"""

    def __post_init__(self) -> None:
        for name in ("xmin", "xmax", "ymin", "ymax", "step"):
            if not math.isfinite(getattr(self, name)):
                raise ConfigError(f"{name}: {getattr(self, name)!r}; give a finite number [m]")
        if not self.step > 0:
            raise ConfigError(f"step: {self.step}; give a positive grid spacing [m]")
        if self.xmax < self.xmin or self.ymax < self.ymin:
            raise ConfigError("xmax/ymax: below xmin/ymin; give min <= max")
        nx, ny = (
            self._count(lo, hi) for lo, hi in ((self.xmin, self.xmax), (self.ymin, self.ymax))
        )
        if nx * ny > MAX_CELLS:
            raise ConfigError(
                f"step: {self.step!r} m gives {nx} x {ny} = {nx * ny:.3g} cells, more than "
                f"{MAX_CELLS}; give a coarser --step or smaller bounds"
            )
        super().__post_init__()
        if self.every_rotation and self.planner != "grid":
            raise ConfigError(
                f"every_rotation: planner {self.planner!r} stores one row a cell, its plan's; "
                "leave out --every-rotation or use planner grid"
            )

    def _count(self, lo: float, hi: float) -> int:
        """Grid points from lo to hi inclusive (``axis``), counted without listing them."""
        return int(math.floor((hi - lo) / self.step + 1e-9)) + 1

    def cell_count(self) -> int:
        """The number of cells (``cells``), without listing them."""
        return self._count(self.xmin, self.xmax) * self._count(self.ymin, self.ymax)

    @property
    def rows_per_cell(self) -> int:
        """Rows a cell stores: one per rotation for ``grid`` with ``every_rotation``, else
        one (the cell's best)."""
        return rows_per_cell(asdict(self))

    def axis(self, lo: float, hi: float) -> list[float]:
        """Grid coordinates from lo to hi inclusive [m]."""
        return [round(lo + i * self.step, 10) for i in range(self._count(lo, hi))]

    def cells(self) -> list[tuple[int, int, float, float]]:
        """(ix, iy, x, y) of every cell, row by row."""
        xs, ys = self.axis(self.xmin, self.xmax), self.axis(self.ymin, self.ymax)
        return [(ix, iy, x, y) for iy, y in enumerate(ys) for ix, x in enumerate(xs)]

    def identity(self) -> dict:
        """The config as stored in the manifest: the demo named relative to the package data
        when shipped (else absolute), with the content hash of the file and its sidecar; an
        MJCF arm (``robot`` a path) with the content hash of its file."""
        doc = asdict(self)
        if self.planner != "grid" or self.rotations == 1:
            doc["every_rotation"] = True  # one row a cell either way: the old identity
        for name, omitted in IDENTITY_DEFAULTS.items():
            if doc[name] == omitted:
                del doc[name]
        doc["demo"], doc["demo_sha256"] = demo_identity(Path(self.demo))
        if self.robot.endswith(".xml"):  # an MJCF arm: its file's content guards resuming
            doc["robot_sha256"] = hashlib.sha256(Path(self.robot).read_bytes()).hexdigest()
        return doc


def identity_value(identity: dict, name: str) -> object:
    """A field of a stored config identity, a planner field left out read as its value
    there (``IDENTITY_DEFAULTS``)."""
    return identity.get(name, IDENTITY_DEFAULTS.get(name))


def rows_per_cell(identity: dict) -> int:
    """Rows a cell of this config (``SweepConfig`` fields or a stored identity) stores."""
    every = identity_value(identity, "planner") == "grid" and identity_value(
        identity, "every_rotation"
    )
    return identity["rotations"] if every else 1
