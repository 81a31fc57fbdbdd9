"""How accurately the pick and place sets the slice down (``rotclone place-accuracy``,
``make place-accuracy``): ``runs`` seeded runs per preset on the UR5, slice ``k`` the
population's draw ``k`` (``physics.population``: its position error about the planned target
and, with ``population``, its size, mass, flesh and toughness, as the regression set draws
them), the plan made once per preset for the nominal slice.

Per preset: the outcomes (``physics.place.PLACE_OUTCOMES``), and over the placed runs the
landing error's mean, standard deviation and worst. A draw that the static model keeps on
the take's tines (its grip beats its weight beyond the take's turn,
``place.release_turn_deg``: a thick, stiff slice pierced deep) is run as well and named on
one line: it cannot be released by this take. A plate the take cannot reach is one error
line before any run (``studies.place``).

The folder: ``rows.jsonl`` (one run a line, resumable), ``manifest.json``,
``place_accuracy.json`` (rows and summary), ``place_accuracy.md`` and ``study.json``.
"""

from __future__ import annotations

import dataclasses
import functools
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from rotclone_sim.errors import ConfigError
from rotclone_sim.planning.registry import PlannerChoice

STUDY = "place-accuracy"


@dataclass(frozen=True)
class PlaceAccuracyConfig:
    """Seeded pick-and-place runs: where the slice and the plate are, which slices."""

    x: float = 0.45
    """slice centre x [m]"""
    y: float = 0.10
    """slice centre y [m]"""
    place: str = "0.45,-0.20"
    """the plate's centre X,Y [m]"""
    presets: tuple[str, ...] = ("firm", "ripe")
    """the presets"""
    runs: int = 30
    """seeded runs per preset (draws 0..runs-1 of the population)"""
    population: bool = True
    """draw the slice's figures from the population too (off: the preset, only its position
    error)"""
    planner: PlannerChoice = field(default_factory=PlannerChoice)
    """the planner"""

    def __post_init__(self) -> None:
        from rotclone_sim.models.tomato import PRESETS
        from rotclone_sim.studies.place import parse_place
        from rotclone_sim.studies.plan import PLACE_ROBOTS, check_physics_robot

        check_physics_robot(self.planner, PLACE_ROBOTS)

        if parse_place(self.place) is None:
            raise ConfigError("place: empty; give the plate's centre X,Y [m]")
        if isinstance(self.runs, bool) or not isinstance(self.runs, int) or self.runs < 1:
            raise ConfigError(f"runs: {self.runs!r}; give an integer >= 1")
        unknown = [p for p in self.presets if p not in PRESETS]
        if unknown or not self.presets:
            raise ConfigError(f"presets: {self.presets!r}; use names of {sorted(PRESETS)}")

    def identity(self) -> dict:
        """What a folder's rows belong to (``runfolder.run_jobs``)."""
        from rotclone_sim.studies.record import config_to_json

        return {"kind": STUDY, **config_to_json(self)}


@dataclass(frozen=True)
class Job:
    """One run: a preset and its population draw."""

    preset: str
    seed: int


@dataclass(frozen=True)
class Row:
    """One run's figures (``PlaceResult``'s, flattened) and the draw it ran on."""

    preset: str
    seed: int
    pickup: str
    outcome: str
    landing_error_m: float
    landing_offset_m: list[float]
    tilt_deg: float
    face_down: bool
    folded: bool
    release_s: float | None
    release_turn_deg: float | None
    static_release_deg: float
    channel_m: float
    draw: dict


@functools.cache
def _plan(config: PlaceAccuracyConfig, preset: str):
    """The pick-and-place plan of ``preset`` (its nominal slice), made once per process."""
    from rotclone_sim.studies.place import parse_place, place_planner, plan_place

    plate = parse_place(config.place)
    slice_xy = (config.x, config.y)
    planner, nominal, times = place_planner(config.planner, preset, slice_xy, plate)
    return plan_place(planner, slice_xy, plate), nominal, times, plate


def run_job(args: tuple[PlaceAccuracyConfig, Job]) -> Row:
    """Run one draw (a worker task)."""
    from rotclone_sim.physics.pick_place import run_pick_place
    from rotclone_sim.physics.place import release_turn_deg
    from rotclone_sim.physics.population import POPULATION, draw
    from rotclone_sim.studies.place import pierce_depth

    config, job = args
    plan, nominal, times, plate = _plan(config, job.preset)
    sample = draw(job.preset, job.seed, POPULATION)
    preset = sample.preset if config.population else nominal
    slice_xy = (config.x + sample.offset_m[0], config.y + sample.offset_m[1])
    r = run_pick_place(plan.path_q, plan.path_t, times, slice_xy, plate, preset)
    channel = pierce_depth(preset.thickness, nominal.thickness)
    return Row(
        preset=job.preset,
        seed=job.seed,
        pickup=r.pickup.outcome,
        outcome=r.outcome,
        landing_error_m=r.landing_error_m,
        landing_offset_m=list(r.landing_offset_m),
        tilt_deg=r.tilt_deg,
        face_down=r.face_down,
        folded=r.folded,
        release_s=r.release_s,
        release_turn_deg=r.release_turn_deg,
        static_release_deg=release_turn_deg(preset, channel),
        channel_m=channel,
        draw={**sample.to_json(), "population": config.population},
    )


def summary(rows: list[Row], turn_deg: float = 90.0) -> dict:
    """Per preset: the outcomes, the placed runs' landing error (mean, std, worst [m]), the
    release (mean time after the turn began [s]) and the draws the take cannot release."""
    out = {}
    for preset in dict.fromkeys(r.preset for r in rows):
        mine = [r for r in rows if r.preset == preset]
        placed = np.array([r.landing_error_m for r in mine if r.outcome == "placed"])
        released = [r.release_s for r in mine if r.release_s is not None]
        stuck = [r.seed for r in mine if r.static_release_deg > turn_deg - 1e-9]
        out[preset] = {
            "runs": len(mine),
            "outcomes": dict(Counter(r.outcome for r in mine)),
            "placed": int(len(placed)),
            "error_mean_m": float(placed.mean()) if len(placed) else None,
            "error_std_m": float(placed.std(ddof=1)) if len(placed) > 1 else None,
            "error_worst_m": float(placed.max()) if len(placed) else None,
            "release_mean_s": float(np.mean(released)) if released else None,
            "face_down": sum(r.face_down for r in mine if r.outcome == "placed"),
            "folded": sum(r.folded for r in mine if r.outcome == "placed"),
            "cannot_release": stuck,
            "cannot_release_outcomes": dict(Counter(r.outcome for r in mine if r.seed in stuck)),
        }
    return out


def _mm(value: float | None) -> str:
    return "-" if value is None else f"{1000 * value:.1f}"


def markdown(doc: dict, config: PlaceAccuracyConfig) -> str:
    """The summary table and one line per preset whose draws the take cannot release."""
    lines = [
        f"Pick and place: slice at ({config.x:g}, {config.y:g}), plate at {config.place}; "
        f"{config.runs} seeded runs per preset"
        + (" (population draws)" if config.population else " (position error only)"),
        "",
        "| preset | placed | outcomes | error mean [mm] | std [mm] | worst [mm] | release [s] |",
        "|---|---|---|---|---|---|---|",
    ]
    for preset, s in doc.items():
        outcomes = ", ".join(f"{k} {v}" for k, v in sorted(s["outcomes"].items()))
        release = "-" if s["release_mean_s"] is None else f"{s['release_mean_s']:.2f}"
        lines.append(
            f"| {preset} | {s['placed']}/{s['runs']} | {outcomes} | {_mm(s['error_mean_m'])} | "
            f"{_mm(s['error_std_m'])} | {_mm(s['error_worst_m'])} | {release} |"
        )
    for preset, s in doc.items():
        if s["cannot_release"]:
            got = ", ".join(f"{k} {v}" for k, v in sorted(s["cannot_release_outcomes"].items()))
            lines.append(
                f"\n{preset}: the take cannot release draws {s['cannot_release']} (the static "
                f"model holds them on vertical tines); physics: {got}"
            )
    return "\n".join(lines) + "\n"


@dataclass(frozen=True)
class PlaceAccuracyResult:
    """The rows, the summary per preset, the text and the files written."""

    rows: list[Row]
    doc: dict
    text: str
    written: tuple[Path, ...]


def run_place_accuracy(
    config: PlaceAccuracyConfig, out_dir: Path, workers: int = 2, progress: bool = True
) -> PlaceAccuracyResult:
    """Run (or resume) the study into ``out_dir`` (module docstring)."""
    from rotclone_sim.runfolder import row_from_json, run_jobs
    from rotclone_sim.studies.outputs import write_json, write_text
    from rotclone_sim.studies.record import recorded

    for preset in config.presets:  # an unreachable plate is one line, before any run
        _plan(config, preset)
    jobs = [(config, Job(p, k)) for p in config.presets for k in range(config.runs)]
    out_dir = Path(out_dir)
    with recorded(STUDY, out_dir, config) as record:
        run = run_jobs(
            out_dir,
            config.identity(),
            jobs,
            run_job,
            lambda doc: row_from_json(Row, doc),
            lambda row: (config, Job(row.preset, row.seed)),
            workers=workers,
            progress=STUDY if progress else None,
            describe=lambda r: f"{r.preset} {r.seed}: {r.outcome} {_mm(r.landing_error_m)} mm",
        )
        doc = summary(run.rows)
        text = markdown(doc, config)
        rows = [dataclasses.asdict(r) for r in run.rows]
        written = (
            write_json(out_dir / "place_accuracy.json", {"summary": doc, "rows": rows}),
            write_text(out_dir / "place_accuracy.md", text),
            record,
        )
    return PlaceAccuracyResult(run.rows, doc, text, written)
