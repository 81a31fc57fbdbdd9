"""Robustness of the tilt pickup (``rotclone robustness``): success rate against one factor
at a time, the others nominal (the shipped demo, the slice's own flex, a 3 mm position
error), on each slice; a level of a slice is ``per_level`` runs (``robustness_runs``). A run
is identified by its settings: the nominal run, a level of every factor, is run once and
counted for each. The factors set a slice's diameter, thickness, toughness and steel
friction (at their nominal levels 66 mm, 8 mm, 130 N/m, 0.18, also for a slice file of
other figures) and scale its mass; a slice file sets the rest (its flex, friction, flesh
modulus).

The folder: ``rows.jsonl`` (one line per finished run, tagged with the config hash),
``manifest.json`` (the config and one entry per session with its environment), and once
done ``rates.csv``, ``rates.json``, a figure ``<factor>.png`` per factor and ``study.json``
(``rotclone robustness --config DIR/study.json`` resumes it). A rerun resumes: finished
runs are skipped, a torn last line (a kill) is dropped. A rate counts the planned runs: a
run with no feasible plan (e.g. a pierce so deep the tines would touch the board) says
nothing of the grip and is counted apart (``unplanned``).
"""

from __future__ import annotations

import csv
import dataclasses
import functools
import io
import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rotclone_sim.errors import ConfigError
from rotclone_sim.models.slice_file import resolve_slice
from rotclone_sim.models.tomato import PRESETS, TomatoPreset
from rotclone_sim.models.ur5_visuals import visual_source
from rotclone_sim.rowfile import RunFormat
from rotclone_sim.runfolder import run_jobs
from rotclone_sim.studies.outputs import save_figure, write_text
from rotclone_sim.studies.rates import held_tally
from rotclone_sim.studies.record import recorded
from rotclone_sim.studies.robustness_runs import (
    FACTORS,
    LOCATION_STRIDE,
    RobustRow,
    RunSpec,
    lift_phase,
    run_one,
)

STUDY = "robustness"


@dataclass(frozen=True)
class RobustnessConfig:
    """What to sweep."""

    factors: tuple[str, ...] = tuple(FACTORS)
    """the factors (names of FACTORS)"""
    presets: tuple[str, ...] = ("firm", "ripe")
    """the slices: presets (firm, ripe) or .json slice files"""
    per_level: int = 4
    """runs per level and slice"""
    quick: bool = False
    """two levels per factor (the extremes)"""
    hold_s: float = 1.0
    """hold at the end of each pickup [s]"""

    def __post_init__(self) -> None:
        unknown = [f for f in self.factors if f not in FACTORS]
        if unknown or not self.factors:
            raise ConfigError(f"robustness factors: {unknown or '[]'}; use {sorted(FACTORS)}")
        names = [s.name for s in self.slices()]
        if len(set(names)) < len(names) or not names:
            raise ConfigError(f"presets: slice names {names}; give slices of distinct names")
        if isinstance(self.per_level, bool) or not isinstance(self.per_level, int):
            raise ConfigError(f"per_level: {self.per_level!r}; give an integer >= 1")
        if self.per_level < 1:
            raise ConfigError(f"per_level: {self.per_level!r}; give an integer >= 1")
        if not (math.isfinite(self.hold_s) and self.hold_s >= 0.5):
            raise ConfigError(f"hold_s: {self.hold_s!r}; give at least 0.5 s (the average)")

    def slices(self) -> list[TomatoPreset]:
        """The slices of ``presets`` (``resolve_slice``)."""
        return [resolve_slice(p) for p in self.presets]

    def levels(self, factor: str) -> tuple[float, ...]:
        f = FACTORS[factor]
        return f.quick if self.quick else f.levels

    def cells(self) -> list[tuple[str, float, str, list[RunSpec]]]:
        """(factor, level, slice name, its runs) of every point of the sweep."""
        names = [s.name for s in self.slices()]
        return [
            (f, level, p, [RunSpec.nominal(p, i, **{f: level}) for i in range(self.per_level)])
            for f in self.factors
            for level in self.levels(f)
            for p in names
        ]

    def runs(self) -> list[RunSpec]:
        """Every distinct run, each once, ordered by planner variant and location."""
        unique = {s for *_, specs in self.cells() for s in specs}
        return sorted(unique, key=lambda s: (s.depth_mm, s.index, dataclasses.astuple(s)))

    def identity(self) -> dict:
        """The config as JSON: what a resumed sweep must match (with the physics version;
        the figures of any slice that is not a shipped preset)."""
        from rotclone_sim.physics.pickup import PHYSICS_MODEL_VERSION

        doc = {
            "kind": "robustness",
            "physics_model_version": PHYSICS_MODEL_VERSION,
            "levels": {f: list(self.levels(f)) for f in self.factors},
            "presets": [s.name for s in self.slices()],
            "per_level": self.per_level,
            "hold_s": self.hold_s,
            "location_stride": LOCATION_STRIDE,
        }
        own = {s.name: dataclasses.asdict(s) for s in self.slices() if PRESETS.get(s.name) != s}
        if own:
            doc["slices"] = own
        return doc


@dataclass(frozen=True)
class LevelRate:
    """Success rate at one level of one factor for one slice: held runs of the ``n``
    planned ones with the 95 % Wilson interval, the count of each outcome ('unplanned'
    included) and the mean measured peak acceleration of the fork tip over the lift of the
    planned runs [m/s^2]."""

    factor: str
    level: float
    preset: str
    successes: int
    n: int
    low: float
    high: float
    outcomes: dict[str, int]
    tip_peak_accel_mps2: float

    @property
    def rate(self) -> float:
        return self.successes / self.n if self.n else float("nan")


@dataclass(frozen=True)
class RobustnessResult:
    """Where the sweep wrote, its rates, timing (``computed`` runs in ``wall_s`` s), its
    text (a line per rate) and the files written."""

    out_dir: Path
    rates: list[LevelRate]
    wall_s: float
    computed: int
    text: str
    written: tuple[Path, ...]


def _key_of(row: RobustRow) -> RunSpec:
    return row.key


ROBUST_FORMAT = RunFormat(STUDY, RobustRow.from_json, _key_of)
"""The sweep's rows (``runfolder.run_jobs``): one per distinct run."""


def run_robustness(
    config: RobustnessConfig, out_dir: Path, workers: int = 2, progress: bool = True
) -> RobustnessResult:
    """Run (or resume) the sweep into ``out_dir`` (``runfolder.run_jobs``: its lock,
    manifest and resuming; a folder of another config raises ConfigError); then write the
    rates and figures (module docstring). Ctrl-C or SIGTERM raises ``StudyInterrupted``
    (``record.recorded``) with every finished run kept."""

    def describe(row: RobustRow) -> str:
        s = row.key
        return f"{s.preset} run {s.index} {_diff(s)}: {row.outcome}"

    out_dir = Path(out_dir)
    slices = {s.name: s for s in config.slices()}
    with recorded(STUDY, out_dir, config) as record:
        run = run_jobs(
            out_dir,
            config.identity(),
            config.runs(),
            functools.partial(run_one, slices=slices, hold_s=config.hold_s),
            fmt=ROBUST_FORMAT,
            workers=workers,
            progress="robustness" if progress else None,
            describe=describe,
            session_extra={"ur5_visuals": visual_source("ur5")},
            unit="run",
        )
        table = rates(config, run.rows)
        written = [*write_rates(out_dir, table), *draw_rates(out_dir, config, table), record]
    lines = [_line(r) for r in table]
    lines.append(f"computed {run.computed} runs in {run.wall_s:.0f} s")
    text = "\n".join(lines)
    return RobustnessResult(out_dir, table, run.wall_s, run.computed, text, tuple(written))


def _line(r: LevelRate) -> str:
    others = {k: v for k, v in r.outcomes.items() if k in ("unstable", "unplanned")}
    notes = "".join(f", {v} {k}" for k, v in sorted(others.items()))
    return (
        f"{r.factor:14s} {r.level:7g} {r.preset:4s}: {r.successes}/{r.n} held, 95 % Wilson "
        f"[{r.low:.2f}, {r.high:.2f}]{notes}"
    )


def _diff(spec: RunSpec) -> str:
    """The factors of ``spec`` off nominal, e.g. 'mass_factor=0.5' ('nominal' if none)."""
    off = [
        f"{f.name}={getattr(spec, f.name):g}"
        for f in FACTORS.values()
        if getattr(spec, f.name) != f.nominal
    ]
    return ", ".join(off) or "nominal"


def rates(config: RobustnessConfig, rows: list[RobustRow]) -> list[LevelRate]:
    """The rate of every (factor, level, slice) of ``config`` from the runs ``rows``."""
    by_key = {r.key: r for r in rows}
    out = []
    for factor, level, preset, specs in config.cells():
        group = [by_key[s] for s in specs if s in by_key]
        t = held_tally([r.outcome for r in group])
        accel = [r.tip_peak_accel_mps2 for r in group if r.outcome != "unplanned"]
        mean = float(np.mean(accel)) if accel else 0.0
        out.append(
            LevelRate(factor, level, preset, t.successes, t.n, t.low, t.high, t.outcomes, mean)
        )
    return out


OUTCOME_COLUMNS = ("held", "dropped", "missed", "unstable", "unplanned")


def write_rates(out_dir: Path, table: list[LevelRate]) -> tuple[Path, Path]:
    """``rates.csv`` (one line per factor, level and slice, a column per outcome) and
    ``rates.json``."""
    text = io.StringIO(newline="")
    w = csv.writer(text)
    w.writerow(
        ["factor", "level", "preset", "successes", "n", "rate", "low", "high", *OUTCOME_COLUMNS]
        + ["tip_peak_accel_mps2"]
    )
    for r in table:
        w.writerow(
            [r.factor, r.level, r.preset, r.successes, r.n]
            + [f"{r.rate:.4f}", f"{r.low:.4f}", f"{r.high:.4f}"]
            + [r.outcomes.get(o, 0) for o in OUTCOME_COLUMNS]
            + [f"{r.tip_peak_accel_mps2:.3f}"]
        )
    docs = [dict(dataclasses.asdict(r), rate=r.rate) for r in table]
    lift_start, lift_accel = lift_phase()
    doc = {"rates": docs, "demo_lift": {"start_s": lift_start, "peak_accel_mps2": lift_accel}}
    return (
        write_text(Path(out_dir) / "rates.csv", text.getvalue()),
        write_text(Path(out_dir) / "rates.json", json.dumps(doc, indent=1)),
    )


def draw_rates(out_dir: Path, config: RobustnessConfig, table: list[LevelRate]) -> list[Path]:
    """``<factor>.png`` of every factor: each slice's rate against the level."""
    from rotclone_sim.show.plots import plot_level_rates

    written = []
    for factor in config.factors:
        group = {
            p: [r for r in table if r.factor == factor and r.preset == p]
            for p in dict.fromkeys(r.preset for r in table)
        }
        fig = plot_level_rates(
            FACTORS[factor].label, list(config.levels(factor)), group, config.per_level
        )
        written.append(save_figure(fig, Path(out_dir) / f"{factor}.png"))
    return written
