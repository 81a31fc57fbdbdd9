"""Plating (``rotclone plate``, ``make plate``): N slices set down in a row on a platter, one
after the other, each a fresh slice picked from the board and placed by the pick-and-place
take (``studies.place``) at its own target; the video of all of them and a table.

The targets lie ``spacing_m`` apart on a line through the platter's centre at ``row_deg``
(from the table's x axis), centred on it. Each run is its own physics run (the skewer holds
one slice): a fresh slice lies on the board, and the slices placed before lie on the platter
where they landed, as rigid discs of their size (the next one lands beside them, or on them
and then not on the platter: ``off_plate``). Each target is planned on its own (its rotation
may differ); a target out of reach is one error line before any run.

The folder: ``plate.json`` (every placement), ``plate.md`` (the table), ``plate.mp4`` (each
placement, the board and platter view beside the platter close up, captioned) and
``study.json``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from rotclone_sim.errors import ConfigError
from rotclone_sim.physics.place import PlaceResult
from rotclone_sim.planning.registry import PlannerChoice
from rotclone_sim.studies.pickup import FilmConfig

STUDY = "plate"
PLATTER_RADIUS = 0.13
"""The platter's radius [m]: 26 cm across, so that a row of three 66 mm slices 7 cm apart
(20.6 cm end to end) lies on it with 2.7 cm to spare at each end (a dinner plate is 25-28 cm
across)."""


@dataclass(frozen=True)
class PlatingConfig:
    """N slices in a row on a platter, and the video's size."""

    x: float = 0.45
    """slice centre x on the board [m] (each fresh slice lies there)"""
    y: float = 0.10
    """slice centre y on the board [m]"""
    place: str = "0.45,-0.22"
    """the platter's centre X,Y [m]"""
    slices: int = 3
    """slices to place"""
    spacing_m: float = 0.07
    """distance between neighbouring targets [m]"""
    row_deg: float = 0.0
    """direction of the row from the table's x axis [deg]"""
    tomato: str = "firm"
    """the slice: a preset (firm, ripe) or a .json slice file"""
    planner: PlannerChoice = field(default_factory=PlannerChoice)
    """the planner"""
    film: FilmConfig = field(default_factory=lambda: FilmConfig(480, 360))
    """the video's size (each of its two views)"""

    def __post_init__(self) -> None:
        from rotclone_sim.studies.place import parse_place
        from rotclone_sim.studies.plan import PLACE_ROBOTS, check_physics_robot

        check_physics_robot(self.planner, PLACE_ROBOTS)

        if parse_place(self.place) is None:
            raise ConfigError("place: empty; give the platter's centre X,Y [m]")
        if isinstance(self.slices, bool) or not isinstance(self.slices, int) or self.slices < 1:
            raise ConfigError(f"slices: {self.slices!r}; give an integer >= 1")
        if not (math.isfinite(self.spacing_m) and self.spacing_m > 0):
            raise ConfigError(f"spacing_m: {self.spacing_m!r}; give a distance > 0 [m]")
        reach = (self.slices - 1) * self.spacing_m / 2
        if reach > PLATTER_RADIUS:
            raise ConfigError(
                f"slices x spacing_m: the row ends {reach:g} m from the platter's centre, off "
                f"its {PLATTER_RADIUS:g} m radius; place fewer slices or closer"
            )

    def targets(self) -> list[tuple[float, float]]:
        """The targets (x, y) [m] in the order they are placed."""
        from rotclone_sim.studies.place import parse_place

        centre = np.array(parse_place(self.place))
        step = self.spacing_m * np.array([math.cos(math.radians(self.row_deg)),
                                          math.sin(math.radians(self.row_deg))])  # fmt: skip
        offsets = np.arange(self.slices) - (self.slices - 1) / 2
        return [(float(p[0]), float(p[1])) for p in (centre + k * step for k in offsets)]


@dataclass(frozen=True)
class PlatingResult:
    """Each placement's result, the table (text) and the files written."""

    results: list[PlaceResult]
    text: str
    written: tuple[Path, ...]


def _planned(config: PlatingConfig):
    """Every target's plan (ConfigError for one out of reach), the slice and the times."""
    from rotclone_sim.studies.place import parse_place, place_planner, plan_place

    centre = parse_place(config.place)
    assert centre is not None  # the config checked it
    slice_xy = (config.x, config.y)
    plans = []
    for target in config.targets():
        planner, preset, times = place_planner(
            config.planner, config.tomato, slice_xy, target, (centre, PLATTER_RADIUS)
        )
        plans.append(plan_place(planner, slice_xy, target))
    return plans, preset, times, centre


def table(config: PlatingConfig, results: list[PlaceResult], plans) -> str:
    """One line per slice: target, outcome, landing error, tilt, face, release, rotation."""
    lines = [
        f"Plating: {config.slices} slices ({config.tomato}) {100 * config.spacing_m:g} cm apart "
        f"on a {200 * PLATTER_RADIUS:g} cm platter at {config.place}",
        "",
        "| slice | target (x, y) [m] | outcome | error [mm] | tilt [deg] | face | release [s] "
        "| to the previous [mm] | rotation [deg] |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    landed: list[np.ndarray] = []
    for i, (r, plan) in enumerate(zip(results, plans, strict=True)):
        xy = np.array(r.target_xy) + r.landing_offset_m
        gap = "-" if not landed else f"{1000 * float(np.linalg.norm(xy - landed[-1])):.1f}"
        landed.append(xy)
        release = "-" if r.release_s is None else f"{r.release_s:.2f}"
        face = ("down" if r.face_down else "up") + (", folded" if r.folded else "")
        lines.append(
            f"| {i + 1} | ({r.target_xy[0]:.3f}, {r.target_xy[1]:.3f}) | {r.outcome} | "
            f"{1000 * r.landing_error_m:.1f} | {r.tilt_deg:.1f} | {face} | {release} | {gap} | "
            f"{math.degrees(plan.best.rotation_rad):.1f} |"
        )
    placed = sum(r.placed for r in results)
    lines.append(f"\n{placed}/{len(results)} slices placed")
    return "\n".join(lines) + "\n"


def run_plating(config: PlatingConfig, out_dir: Path) -> PlatingResult:
    """Plan every target, then place the slices one after the other (module docstring)."""
    from rotclone_sim.physics.pick_place import Plate, run_pick_place
    from rotclone_sim.show.render import PickupFilm, with_caption, write_video
    from rotclone_sim.studies.outputs import atomic_path, write_json, write_text
    from rotclone_sim.studies.record import write_study

    out_dir = Path(out_dir)
    plans, preset, times, centre = _planned(config)
    out_dir.mkdir(parents=True, exist_ok=True)
    results: list[PlaceResult] = []
    frames: list[np.ndarray] = []
    for i, plan in enumerate(plans):
        target = config.targets()[i]
        placed = tuple(
            (r.target_xy[0] + r.landing_offset_m[0], r.target_xy[1] + r.landing_offset_m[1])
            for r in results
            if r.pickup.outcome == "held" and r.outcome in ("placed", "moving")
        )
        film = PickupFilm(("pick_place", "plate"), config.film.width, config.film.height)
        try:
            r = run_pick_place(
                plan.path_q, plan.path_t, times, (config.x, config.y), target, preset,
                on_frame=film, plate=Plate(centre, PLATTER_RADIUS, placed),
            )  # fmt: skip
        finally:
            film.close()
        results.append(r)
        line = (
            f"slice {i + 1}/{config.slices} ({preset.name}) | place: {r.outcome}, "
            f"{1000 * r.landing_error_m:.1f} mm off the target"
        )
        frames += with_caption(film.frames, line)
    text = table(config, results, plans)
    written = [
        write_json(
            out_dir / "plate.json",
            {"targets": config.targets(), "results": [r.to_json() for r in results]},
        ),
        write_text(out_dir / "plate.md", text),
    ]
    with atomic_path(out_dir / "plate.mp4") as tmp:
        write_video(tmp, frames, fps=30)
    written += [out_dir / "plate.mp4", write_study(out_dir, STUDY, config)]
    return PlatingResult(results, text, tuple(written))
