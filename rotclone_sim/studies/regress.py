"""The regression set of pickup success rates (``rotclone regress``), with Wilson
intervals and a baseline.

The fixed set: ``LOCATIONS`` (40 feasible slice locations on five circles about the base) x
the slices (both presets); at location ``i`` the slice is draw ``i`` of the slice
population (``rotclone_sim.physics.population``: its mass, size, toughness, flesh modulus
and position error), the firm and ripe slices of a location paired. A preset regresses
when the upper bound of its 95 % Wilson interval falls below the baseline rate: a real
drop, never noise. A slice file of one's own runs the same set (its population draws about
its own flesh modulus); it has no baseline.

The folder (with ``out``): ``regress.json`` (every run, the rates and their verdicts) and
``study.json`` (``rotclone regress --config DIR/study.json`` runs the same set again).
"""

from __future__ import annotations

import functools
import json
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rotclone_sim.constants import BASELINES_DIR, DEFAULT_DEMO
from rotclone_sim.errors import ConfigError
from rotclone_sim.models.slice_file import resolve_slice
from rotclone_sim.models.tomato import TomatoPreset
from rotclone_sim.studies.rates import wilson_interval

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


def run_set(
    indices: list[int],
    workers: int = 2,
    on_row: Callable[[RegressionRow, int], None] | None = None,
    slices: tuple[str | TomatoPreset, ...] = PRESETS,
) -> list[RegressionRow]:
    """Every (location, slice) of ``indices`` and ``slices``, on a process pool; sorted by
    slice name and location.

    ``on_row`` is called with each row, in task order, as soon as it and the ones before it
    are done, and the number of tasks (for progress).
    """
    from rotclone_sim.pool import ordered_map

    tasks = [(i, t) for i in indices for t in slices]
    rows = []
    for row in ordered_map(run_case, tasks, workers):
        rows.append(row)
        if on_row is not None:
            on_row(row, len(tasks))
    return sorted(rows, key=lambda r: (r.tomato, r.index))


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
    not compared."""
    from rotclone_sim.physics.pickup import PHYSICS_MODEL_VERSION
    from rotclone_sim.physics.population import POPULATION

    try:
        doc = json.loads(Path(path).read_text())
        version = doc.get("physics_model_version")
        if version != PHYSICS_MODEL_VERSION:
            raise ConfigError(
                f"{path}: field physics_model_version: {version!r}, but this is physics "
                f"model {PHYSICS_MODEL_VERSION}; regenerate it with `rotclone regress "
                "--update-baseline` (an old baseline is not comparable)"
            )
        if doc.get("set", {}).get("population") != POPULATION.identity():
            raise ConfigError(
                f"{path}: field set.population differs from this slice population; "
                "regenerate it with `rotclone regress --update-baseline` (a baseline of "
                "other slices is not comparable)"
            )
        return {t: float(doc["rates"][t]) for t in PRESETS}
    except FileNotFoundError:
        raise ConfigError(
            f"{path}: no baseline; run `rotclone regress --update-baseline`"
        ) from None
    except (KeyError, TypeError, ValueError, json.JSONDecodeError) as exc:
        raise ConfigError(
            f"{path}: field rates.<preset> unreadable ({exc}); write "
            '{"rates": {"firm": r, "ripe": r}}'
        ) from None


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
    Path(path).write_text(json.dumps(doc, indent=1) + "\n")
    return Path(path)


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
    """Run the set (``workers`` processes), rate it against the baseline; with
    ``update_baseline`` write its rates as the new baseline first (the shipped presets
    only), with ``out`` write ``regress.json`` and ``study.json`` there."""
    from rotclone_sim.progress import Progress
    from rotclone_sim.studies.outputs import write_json
    from rotclone_sim.studies.record import write_study

    slices = tuple(resolve_slice(p) for p in config.presets)
    if update_baseline and tuple(s.name for s in slices) != PRESETS:
        raise ConfigError(
            f"--update-baseline: the baseline is of the presets {list(PRESETS)}; run it "
            "without --presets/--slice"
        )
    with Progress("regress", unit="run", enabled=progress) as bar:

        def report(row: RegressionRow, total: int) -> None:
            bar.advance(f"location {row.index} ({row.tomato}): {row.outcome}", total=total)

        rows = run_set(config.indices(), workers=workers, on_row=report, slices=slices)
    written = [write_baseline(rows)] if update_baseline else []
    table = rates(rows, load_baseline())
    if out is not None:
        doc = {
            "rows": [r.__dict__ for r in rows],
            "rates": [dict(p.__dict__, rate=p.rate, regressed=p.regressed) for p in table],
        }
        written += [write_json(Path(out) / "regress.json", doc), write_study(out, STUDY, config)]
    regressed = any(r.regressed for r in table)
    return RegressResult(rows, table, regressed, "\n".join(r.line() for r in table), tuple(written))
