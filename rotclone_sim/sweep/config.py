"""What a sweep computes: the grid of slice locations and the planner settings."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path

from rotclone_sim.constants import DEFAULT_DEMO
from rotclone_sim.errors import ConfigError
from rotclone_sim.planning.planner import PlannerConfig
from rotclone_sim.runfolder import demo_identity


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
        doc["demo"], doc["demo_sha256"] = demo_identity(Path(self.demo))
        return doc
