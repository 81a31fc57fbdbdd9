"""What a sweep computes: the grid of slice locations and the planner settings."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path

from rotclone_sim.constants import DEFAULT_DEMO
from rotclone_sim.errors import ConfigError
from rotclone_sim.planning.planner import PlannerConfig
from rotclone_sim.planning.registry import PLANNERS, PlannerSpec
from rotclone_sim.runfolder import demo_identity

PLANNER_FIELDS: dict[str, object] = {"planner": "grid", "eps_m": None, "delta_deg": None}
"""The planner fields of a config and the value at which ``identity`` leaves each out: a
grid sweep's identity (and so its rows' config hash) is the one it had before sweeps took
other planners, and a stored config without them is a grid sweep."""


@dataclass(frozen=True)
class SweepConfig:
    """Everything that changes a sweep's numbers (its identity guards resuming).

    Attributes:
        xmin, xmax, ymin, ymax: grid bounds of slice centres [m] (inclusive).
        step: grid spacing [m].
        rotations: N rotations per cell (1: the unrotated Figure 3; 16: Figure 4).
        tracker: a name of ``rotclone_sim.kinematics.TRACKERS``.
        cost: a name of ``rotclone_sim.planning.COSTS``.
        demo: recording (CSV + JSON sidecar) or pose file.
        max_step_m, max_step_deg: the planner's waypoint spacing (``PlannerConfig``).
        planner: a name of ``rotclone_sim.planning.PLANNERS``. ``grid`` stores one row per
            cell and rotation; the others one row per cell, their plan's best.
        eps_m, delta_deg: the ``tube`` planner's position offset [m] and fork-axis tilt
            [deg] (``TubeSettings``; None: its default, filled in); other planners refuse
            them.
    """

    xmin: float = -1.0
    xmax: float = 1.0
    ymin: float = -1.0
    ymax: float = 1.0
    step: float = 0.025
    rotations: int = 16
    tracker: str = "closed-form"
    cost: str = "path_length"
    demo: str = str(DEFAULT_DEMO)
    max_step_m: float = PlannerConfig.max_step_m
    max_step_deg: float = PlannerConfig.max_step_deg
    planner: str = "grid"
    eps_m: float | None = None
    delta_deg: float | None = None

    def __post_init__(self) -> None:
        for name in ("xmin", "xmax", "ymin", "ymax", "step"):
            if not math.isfinite(getattr(self, name)):
                raise ConfigError(f"{name}: {getattr(self, name)!r}; give a finite number [m]")
        if not self.step > 0:
            raise ConfigError(f"step: {self.step}; give a positive grid spacing [m]")
        if self.xmax < self.xmin or self.ymax < self.ymin:
            raise ConfigError("xmax/ymax: below xmin/ymin; give min <= max")
        if not Path(self.demo).is_file():
            raise ConfigError(f"demo: {self.demo} does not exist; give a recording CSV")
        self.planner_config()
        if self.planner in PLANNERS and self.planner != "tube":
            for name, flag in (("eps_m", "--eps"), ("delta_deg", "--delta")):
                value = getattr(self, name)
                if value is not None:
                    raise ConfigError(
                        f"{name}: {value!r} is a setting of planner 'tube', not "
                        f"{self.planner!r}; leave it out ({flag}) or use planner tube"
                    )
        spec = self.planner_spec()  # an unknown planner, a bad tube
        if spec.name == "tube":  # the identity names the tube it runs, defaults included
            tube = spec.tube_settings()
            object.__setattr__(self, "eps_m", float(tube.eps_m))
            object.__setattr__(self, "delta_deg", float(tube.delta_deg))

    @property
    def rows_per_cell(self) -> int:
        """Rows a cell stores: one per rotation for ``grid``, else one (the plan's best)."""
        return rows_per_cell({"planner": self.planner, "rotations": self.rotations})

    def planner_spec(self) -> PlannerSpec:
        """The planner of this sweep with its own settings (``PlannerSpec``)."""
        return PlannerSpec(self.planner, self.eps_m, self.delta_deg)

    def planner_config(self) -> PlannerConfig:
        """The planner settings of this sweep."""
        return PlannerConfig(
            rotations=self.rotations,
            tracker=self.tracker,
            cost=self.cost,
            max_step_m=self.max_step_m,
            max_step_deg=self.max_step_deg,
        )

    def axis(self, lo: float, hi: float) -> list[float]:
        """Grid coordinates from lo to hi inclusive [m]."""
        n = int(math.floor((hi - lo) / self.step + 1e-9)) + 1
        return [round(lo + i * self.step, 10) for i in range(n)]

    def cells(self) -> list[tuple[int, int, float, float]]:
        """(ix, iy, x, y) of every cell, row by row."""
        xs, ys = self.axis(self.xmin, self.xmax), self.axis(self.ymin, self.ymax)
        return [(ix, iy, x, y) for iy, y in enumerate(ys) for ix, x in enumerate(xs)]

    def identity(self) -> dict:
        """The config as stored in the manifest: the demo named relative to the package data
        when shipped (else absolute), with the content hash of the file and its sidecar."""
        doc = asdict(self)
        for name, omitted in PLANNER_FIELDS.items():
            if doc[name] == omitted:
                del doc[name]
        doc["demo"], doc["demo_sha256"] = demo_identity(Path(self.demo))
        return doc


def identity_value(identity: dict, name: str) -> object:
    """A field of a stored config identity, a planner field left out read as its value
    there (``PLANNER_FIELDS``)."""
    return identity.get(name, PLANNER_FIELDS.get(name))


def rows_per_cell(identity: dict) -> int:
    """Rows a cell of this config (``SweepConfig`` fields or a stored identity) stores."""
    return identity["rotations"] if identity_value(identity, "planner") == "grid" else 1
