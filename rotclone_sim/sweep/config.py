"""What a sweep computes: the grid of slice locations and the planner settings."""

from __future__ import annotations

import hashlib
import math
from dataclasses import asdict, dataclass
from pathlib import Path

from rotclone_sim.constants import DATA_DIR, DEFAULT_DEMO
from rotclone_sim.errors import ConfigError
from rotclone_sim.planning.planner import PlannerConfig
from rotclone_sim.planning.registry import PLANNERS
from rotclone_sim.planning.tube import TubeSettings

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
        if self.planner not in PLANNERS:
            raise ConfigError(f"planner: unknown {self.planner!r}; use one of {sorted(PLANNERS)}")
        tube = {"eps_m": self.eps_m, "delta_deg": self.delta_deg}
        if self.planner != "tube":
            for (name, value), flag in zip(tube.items(), ("--eps", "--delta"), strict=True):
                if value is not None:
                    raise ConfigError(
                        f"{name}: {value!r} is a setting of planner 'tube', not "
                        f"{self.planner!r}; leave it out ({flag}) or use planner tube"
                    )
            return
        default = TubeSettings()
        settings = TubeSettings(
            eps_m=default.eps_m if self.eps_m is None else self.eps_m,
            delta_deg=default.delta_deg if self.delta_deg is None else self.delta_deg,
        )
        for name in tube:  # the identity names the tube it ran, defaults included
            object.__setattr__(self, name, float(getattr(settings, name)))

    @property
    def rows_per_cell(self) -> int:
        """Rows a cell stores: one per rotation for ``grid``, else one (the plan's best)."""
        return rows_per_cell({"planner": self.planner, "rotations": self.rotations})

    def planner_settings(self) -> dict:
        """The planner's own settings objects by keyword, for ``build_planner``."""
        if self.planner == "tube":
            assert self.eps_m is not None and self.delta_deg is not None  # __post_init__
            return {"tube": TubeSettings(eps_m=self.eps_m, delta_deg=self.delta_deg)}
        return {}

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
        demo = Path(self.demo).resolve()
        doc["demo"] = str(
            demo.relative_to(DATA_DIR.resolve())
            if demo.is_relative_to(DATA_DIR.resolve())
            else demo
        )
        doc["demo_sha256"] = _demo_hash(Path(self.demo))
        return doc


def identity_value(identity: dict, name: str) -> object:
    """A field of a stored config identity, a planner field left out read as its value
    there (``PLANNER_FIELDS``)."""
    return identity.get(name, PLANNER_FIELDS.get(name))


def rows_per_cell(identity: dict) -> int:
    """Rows a cell of this config (``SweepConfig`` fields or a stored identity) stores."""
    return identity["rotations"] if identity_value(identity, "planner") == "grid" else 1


def _demo_hash(path: Path) -> str:
    h = hashlib.sha256(path.read_bytes())
    sidecar = path.with_suffix(".json")
    if sidecar.exists():
        h.update(sidecar.read_bytes())
    return h.hexdigest()
