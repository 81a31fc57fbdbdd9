"""Regression benchmark of pickup success rates, with Wilson intervals and a baseline.

The fixed set: ``LOCATIONS`` (40 feasible slice locations on five circles about the base) x
both presets; at location ``i`` the slice is draw ``i`` of the slice population
(``rotclone_sim.physics.population``: its mass, size, toughness, flesh modulus and position
error), the firm and ripe slices of a location paired. A preset regresses when the upper
bound of its 95 % Wilson interval falls below the baseline rate: a real drop, never noise.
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
BASELINE_PATH = BASELINES_DIR / "regress_baseline.json"
Z_95 = 1.959963984540054


def wilson_interval(successes: int, n: int, z: float = Z_95) -> tuple[float, float]:
    """95 % Wilson score interval of a binomial rate."""
    if n == 0:
        return (0.0, 1.0)
    p = successes / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return (max(0.0, centre - half), min(1.0, centre + half))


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
def _planner():
    """The set's planner (shipped demo, 16 rotations), built once per process."""
    from rotclone_sim.planning import PlannerConfig, build_planner

    return build_planner(DEFAULT_DEMO, PlannerConfig(rotations=16))


def run_case(args: tuple[int, str]) -> RegressionRow:
    """Plan location ``index`` and run it on ``tomato`` (a worker task)."""
    index, tomato = args
    from rotclone_sim.physics.pickup import run_pickup
    from rotclone_sim.physics.population import POPULATION, draw

    planner = _planner()
    x, y = LOCATIONS[index]
    plan = planner.plan((x, y))
    sample = draw(tomato, index, POPULATION)
    if plan.best is None:
        return RegressionRow(
            index, x, y, tomato, "unplanned", False, 0.0, 0.0, None, None, sample.to_json()
        )
    dx, dy = sample.offset_m
    result = run_pickup(plan.path_q, plan.path_t, "ur5", (x + dx, y + dy), sample.preset)
    return RegressionRow(
        index=index,
        x=x,
        y=y,
        tomato=tomato,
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
) -> list[RegressionRow]:
    """Every (location, preset) of ``indices``, on a process pool; sorted.

    ``on_row`` is called with each row, in task order, as soon as it and the ones before it
    are done, and the number of tasks (for progress).
    """
    from rotclone_sim.pool import ordered_map

    tasks = [(i, t) for i in indices for t in PRESETS]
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
    out = []
    for tomato in PRESETS:
        group = [r for r in rows if r.tomato == tomato]
        k = sum(r.success for r in group)
        low, high = wilson_interval(k, len(group))
        out.append(
            PresetRate(
                tomato, k, len(group), low, high, None if baseline is None else baseline[tomato]
            )
        )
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
