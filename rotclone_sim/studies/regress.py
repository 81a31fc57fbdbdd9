"""The regression set of pickup success rates (``rotclone regress``), with Wilson
intervals and a baseline.

The fixed set: ``LOCATIONS`` (40 feasible slice locations on five circles about the base) x
the slices (both presets); at location ``i`` the slice is draw ``i`` of the slice
population (``rotclone_sim.physics.population``: its mass, size, toughness, flesh modulus
and position error), the firm and ripe slices of a location paired. A preset regresses
when the upper bound of its 95 % Wilson interval falls below the baseline rate: a real
drop, never noise. A slice file of one's own runs the same set (its population draws about
its own flesh modulus); it has no baseline.

The folder (with ``out``; ``runfolder.run_jobs``): ``rows.jsonl`` (a line per finished run:
a kill or Ctrl-C loses none, a rerun resumes), ``manifest.json``, ``lock``, then
``regress.json`` (every run, the rates and their verdicts) and ``study.json`` (``rotclone
regress --config DIR/study.json`` resumes or runs the same set again).
"""

from __future__ import annotations

import dataclasses
import functools
import json
import math
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rotclone_sim.constants import BASELINES_DIR, DEFAULT_DEMO
from rotclone_sim.errors import ConfigError
from rotclone_sim.jsonio import read_json
from rotclone_sim.models.slice_file import resolve_slice
from rotclone_sim.models.tomato import TomatoPreset
from rotclone_sim.rowfile import RunFormat
from rotclone_sim.runfolder import row_from_json, run_jobs
from rotclone_sim.studies.rates import wilson_interval
from rotclone_sim.studies.record import recorded
from rotclone_sim.writer import write_json, write_text

RADII = (0.30, 0.40, 0.50, 0.60, 0.70)
ANGLES_DEG = tuple(range(0, 360, 45))
LOCATIONS: tuple[tuple[float, float], ...] = tuple(
    (
        round(r * math.cos(math.radians(a + 9 * i)), 6),
        round(r * math.sin(math.radians(a + 9 * i)), 6),
    )
    for i, r in enumerate(RADII)
    for a in ANGLES_DEG
)
"""40 slice locations [m]: 8 angles on each circle, each circle turned by 9 deg more."""
PRESETS = ("firm", "ripe")
"""The presets of the set (and of its baseline)."""
BASELINE_PATH = BASELINES_DIR / "regress_baseline.json"


@dataclass(frozen=True)
class RegressionRow:
    """One run of the set: where, which preset, the outcome (``outcome.OUTCOMES``) with the
    carried fraction of the weight, the plan's rotation [rad] and cost [rad], and the
    population draw (``SliceDraw.to_json``: the slice's figures and position error)."""

    index: int
    x: float
    y: float
    tomato: str
    outcome: str
    success: bool
    carried_fraction: float
    slice_height_m: float
    rotation_rad: float | None
    cost: float | None
    draw: dict


@functools.cache
def _planner(slice_size: tuple[float, float]):
    """The set's planner (shipped demo, the grid's default rotations) for a slice of
    ``slice_size`` (diameter, thickness [m]), built once per process."""
    from rotclone_sim.planning.registry import PlannerChoice

    return PlannerChoice(demo=str(DEFAULT_DEMO)).build(slice_size)


def run_case(args: tuple[int, str | TomatoPreset]) -> RegressionRow:
    """Plan location ``index`` for the slice ``tomato`` (a preset, its name or a slice
    file) and run it on the slice's population draw ``index`` (a worker task)."""
    index, tomato = args
    from rotclone_sim.physics.pickup import run_pickup
    from rotclone_sim.physics.population import POPULATION, draw

    preset = resolve_slice(tomato)
    planner = _planner((preset.diameter, preset.thickness))
    x, y = LOCATIONS[index]
    plan = planner.plan((x, y))
    sample = draw(preset, index, POPULATION)
    name = preset.name
    if plan.best is None:
        return RegressionRow(
            index, x, y, name, "unplanned", False, 0.0, 0.0, None, None, sample.to_json()
        )
    dx, dy = sample.offset_m
    result = run_pickup(plan.path_q, plan.path_t, "ur5", (x + dx, y + dy), sample.preset)
    return RegressionRow(
        index=index,
        x=x,
        y=y,
        tomato=name,
        outcome=result.outcome,
        success=result.success,
        carried_fraction=result.carried_fraction,
        slice_height_m=result.slice_height_m,
        rotation_rad=plan.best.rotation_rad,
        cost=plan.best.cost,
        draw=sample.to_json(),
    )


def _run_job(slices: dict[str, TomatoPreset], job: tuple[int, str]) -> RegressionRow:
    """The run of job (location index, slice name) of the set (a worker task)."""
    index, name = job
    return run_case((index, slices[name]))


def _job_of(row: RegressionRow) -> tuple[int, str]:
    return (row.index, row.tomato)


REGRESS_FORMAT = RunFormat("regress", functools.partial(row_from_json, RegressionRow), _job_of)
"""The set's rows (``runfolder.run_jobs``): one per location and slice."""


def set_identity(slices: tuple[TomatoPreset, ...]) -> dict:
    """What the rows of a folder belong to: the set's locations, the slices' figures, the
    shipped demo, the physics model and the population (a subset reuses them)."""
    from rotclone_sim.physics.pickup import PHYSICS_MODEL_VERSION
    from rotclone_sim.physics.population import POPULATION
    from rotclone_sim.provenance import demo_identity

    demo, sha = demo_identity(DEFAULT_DEMO)
    return {
        "kind": STUDY,
        "locations": [list(xy) for xy in LOCATIONS],
        "slices": [dataclasses.asdict(s) for s in slices],
        "demo": demo,
        "demo_sha256": sha,
        "physics_model_version": PHYSICS_MODEL_VERSION,
        "population": POPULATION.identity(),
    }


def run_set(
    out_dir: Path,
    indices: list[int],
    slices: tuple[TomatoPreset, ...],
    workers: int = 2,
    progress: bool = True,
) -> list[RegressionRow]:
    """Run (or resume) every (location, slice) of ``indices`` and ``slices`` into the run
    folder ``out_dir`` (``runfolder.run_jobs``: a kill or Ctrl-C loses no finished run);
    the rows sorted by slice name and location."""

    def describe(row: RegressionRow) -> str:
        return f"location {row.index} ({row.tomato}): {row.outcome}"

    jobs = [(i, s.name) for i in indices for s in slices]
    run = run_jobs(
        out_dir,
        set_identity(slices),
        jobs,
        functools.partial(_run_job, {s.name: s for s in slices}),
        fmt=REGRESS_FORMAT,
        workers=workers,
        progress=STUDY if progress else None,
        describe=describe,
        unit="run",
    )
    return sorted(run.rows, key=lambda r: (r.tomato, r.index))


@dataclass(frozen=True)
class PresetRate:
    """Success rate of one preset with its interval and the verdict against the baseline."""

    tomato: str
    successes: int
    n: int
    low: float
    high: float
    baseline: float | None

    @property
    def rate(self) -> float:
        return self.successes / self.n if self.n else float("nan")

    @property
    def regressed(self) -> bool:
        return self.baseline is not None and self.high < self.baseline

    def line(self) -> str:
        base = "no baseline" if self.baseline is None else f"baseline {self.baseline:.3f}"
        verdict = "REGRESSED" if self.regressed else "ok"
        return (
            f"{self.tomato:5s}: {self.successes}/{self.n} = {self.rate:.3f}, 95 % Wilson "
            f"[{self.low:.3f}, {self.high:.3f}], {base}: {verdict}"
        )


def load_baseline(path: Path = BASELINE_PATH) -> dict[str, float]:
    """Baseline success rate per preset; a baseline of another physics model version
    (``PHYSICS_MODEL_VERSION``) or slice population (``POPULATION.identity()``) is refused,
    not compared; a malformed one names its field."""
    from rotclone_sim.physics.pickup import PHYSICS_MODEL_VERSION
    from rotclone_sim.physics.population import POPULATION

    fix = "regenerate it with `rotclone regress --update-baseline`"
    if not Path(path).is_file():
        raise ConfigError(f"{path}: no baseline; run `rotclone regress --update-baseline`")
    doc = read_json(path, str(path), fix)
    if not isinstance(doc, dict):
        raise ConfigError(f"{path}: not a JSON object; {fix}")
    version = doc.get("physics_model_version")
    if version != PHYSICS_MODEL_VERSION:
        raise ConfigError(
            f"{path}: field physics_model_version: {version!r}, but this is physics "
            f"model {PHYSICS_MODEL_VERSION}; {fix} (an old baseline is not comparable)"
        )
    base_set = doc.get("set")
    if not isinstance(base_set, dict) or base_set.get("population") != POPULATION.identity():
        raise ConfigError(
            f"{path}: field set.population differs from this slice population; {fix} (a "
            "baseline of other slices is not comparable)"
        )
    rates = doc.get("rates")
    out = {}
    for t in PRESETS:
        value = rates.get(t) if isinstance(rates, dict) else None
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ConfigError(
                f"{path}: field rates.{t}: {value!r} is not a rate; write "
                '{"rates": {"firm": r, "ripe": r}}'
            )
        out[t] = float(value)
    return out


def rates(rows: list[RegressionRow], baseline: dict[str, float] | None) -> list[PresetRate]:
    """The rate of each slice of ``rows`` (the presets first), with its baseline rate when
    ``baseline`` has one."""
    names = sorted({r.tomato for r in rows}, key=lambda t: (t not in PRESETS, t))
    out = []
    for tomato in names:
        group = [r for r in rows if r.tomato == tomato]
        k = sum(r.success for r in group)
        low, high = wilson_interval(k, len(group))
        base = None if baseline is None else baseline.get(tomato)
        out.append(PresetRate(tomato, k, len(group), low, high, base))
    return out


def write_baseline(rows: list[RegressionRow], path: Path = BASELINE_PATH) -> Path:
    """Write the rates of ``rows`` as the baseline, with the physics model version and the
    population settings."""
    from rotclone_sim.physics.pickup import PHYSICS_MODEL_VERSION
    from rotclone_sim.physics.population import POPULATION

    doc = {
        "physics_model_version": PHYSICS_MODEL_VERSION,
        "set": {
            "locations": len({r.index for r in rows}),
            "presets": list(PRESETS),
            "population": POPULATION.identity(),
        },
        "rates": {p.tomato: p.rate for p in rates(rows, None)},
    }
    return write_text(path, json.dumps(doc, indent=1) + "\n")


def subset_indices(count: int) -> list[int]:
    """``count`` locations spread over the set (for CI)."""
    if not 1 <= count <= len(LOCATIONS):
        raise ConfigError(f"subset: {count}; give 1..{len(LOCATIONS)} locations")
    return sorted({int(i) for i in np.linspace(0, len(LOCATIONS) - 1, count).round()})


STUDY = "regress"


@dataclass(frozen=True)
class RegressConfig:
    """Which part of the set runs, on which slices."""

    subset: int | None = None
    """run only this many locations (1 up to the set's size), spread over the set"""
    presets: tuple[str, ...] = PRESETS
    """the slices: presets (firm, ripe) or .json slice files"""

    def __post_init__(self) -> None:
        self.indices()
        names = [resolve_slice(p).name for p in self.presets]
        if len(set(names)) < len(names) or not names:
            raise ConfigError(f"presets: slice names {names}; give slices of distinct names")

    def indices(self) -> list[int]:
        """The locations run (indices into ``LOCATIONS``)."""
        return list(range(len(LOCATIONS))) if self.subset is None else subset_indices(self.subset)


@dataclass(frozen=True)
class RegressResult:
    """Every run, the rates with their verdicts, whether one regressed, the text (a line
    per rate) and the files written."""

    rows: list[RegressionRow]
    rates: list[PresetRate]
    regressed: bool
    text: str
    written: tuple[Path, ...]


def run_regress(
    config: RegressConfig,
    out: Path | None = None,
    workers: int = 2,
    progress: bool = True,
    update_baseline: bool = False,
) -> RegressResult:
    """Run (or resume) the set into ``out`` (``workers`` processes; without ``out`` in a
    temporary folder, not resumable), rate it against the baseline; with
    ``update_baseline`` write its rates as the new baseline first (the shipped presets
    only); write ``regress.json`` and ``study.json`` into ``out``. Ctrl-C or SIGTERM raises
    ``StudyInterrupted`` (``record.recorded``) with every finished run kept."""
    slices = tuple(resolve_slice(p) for p in config.presets)
    if update_baseline and tuple(s.name for s in slices) != PRESETS:
        raise ConfigError(
            f"--update-baseline: the baseline is of the presets {list(PRESETS)}; run it "
            "without --presets/--slice"
        )
    if out is None:
        with tempfile.TemporaryDirectory(prefix="rotclone-regress-") as tmp:
            rows = run_set(Path(tmp), config.indices(), slices, workers, progress)
        return _rated(rows, update_baseline, [])
    with recorded(STUDY, Path(out), config) as record:
        rows = run_set(Path(out), config.indices(), slices, workers, progress)
        result = _rated(rows, update_baseline, [record])
        doc = {
            "rows": [r.__dict__ for r in rows],
            "rates": [dict(p.__dict__, rate=p.rate, regressed=p.regressed) for p in result.rates],
        }
        write_json(Path(out) / "regress.json", doc)
    return dataclasses.replace(result, written=(Path(out) / "regress.json", *result.written))


def _rated(rows: list[RegressionRow], update_baseline: bool, written: list[Path]) -> RegressResult:
    """The result of the set's ``rows``: the baseline written first with
    ``update_baseline``, then the rates against it."""
    if update_baseline:
        written.insert(0, write_baseline(rows))
    table = rates(rows, load_baseline())
    regressed = any(r.regressed for r in table)
    text = "\n".join(r.line() for r in table)
    return RegressResult(rows, table, regressed, text, tuple(written))
