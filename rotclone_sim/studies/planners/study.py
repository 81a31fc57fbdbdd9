"""The planners benchmark (``rotclone planners``, ``make planners``): every planner on the
same cells, from the plans to the figures and tables.

The folder: ``plans/`` (the study's plans, ``planners.plans``), ``pickups/`` (the physics
runs, ``planners.pickups``), and ``table.csv``, ``pickups.csv``, ``curves.json``,
``planners.md`` (the tables as Markdown, for docs/planners.md), the figures
(``planners.figures``) and ``study.json`` (``rotclone planners --config DIR/study.json``
resumes it). Each part resumes after a kill. Every cost is the joint path length [rad].
"""

from __future__ import annotations

import csv
import dataclasses
import io
import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

from rotclone_sim.errors import ConfigError
from rotclone_sim.jsonio import read_json
from rotclone_sim.studies.outputs import write_text
from rotclone_sim.studies.planners.pickups import (
    LOCATIONS,
    PlannerRate,
    planner_rates,
    run_planner_pickups,
)
from rotclone_sim.studies.planners.plans import (
    TUBE_DELTA_DEG,
    TUBE_EPS_M,
    PlanRow,
    StudyConfig,
    StudyLine,
    cost_curve,
    nesting,
    run_plans,
    study_table,
)
from rotclone_sim.studies.record import recorded

STUDY = "planners"
CURVE_CELLS = ((0.45, 0.10), (0.30, -0.40), (-0.50, 0.20))
"""The cells of the cost(theta) curves [m] (the README's example cell and two others)."""
DESCARTES_LIGHT = "descartes_light (published: 0.70 s build + 0.051 s search)"
"""The published ladder-graph timing the speed table is set beside (facts.md)."""


@dataclass(frozen=True)
class PlannersConfig:
    """The benchmark: its plans, its physics and its curves."""

    plans: StudyConfig = field(default_factory=StudyConfig)
    """the maps and the series"""
    locations: int = len(LOCATIONS)
    """physics locations (the first of every second one of the regression set)"""
    physics: bool = True
    """run each planner's plans in physics (off: plans and maps only)"""
    curve_step_deg: float = 1.0
    """spacing of the cost-against-rotation curves [deg]"""

    def __post_init__(self) -> None:
        n = self.locations
        if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= len(LOCATIONS):
            raise ConfigError(f"locations: {n!r}; give 1..{len(LOCATIONS)}")
        if not (math.isfinite(self.curve_step_deg) and 0 < self.curve_step_deg <= 360):
            raise ConfigError(f"curve_step_deg: {self.curve_step_deg!r}; give (0, 360] deg")

    @classmethod
    def quick(cls) -> PlannersConfig:
        """CI size: maps at 0.5 m (25 cells), 6 series cells, 2 physics locations, curves
        every 10 deg."""
        return cls(StudyConfig.quick(), locations=2, curve_step_deg=10.0)


@dataclass(frozen=True)
class PlannersResult:
    """The plans' rows and table, the pickup rates, the text (the tables and the times)
    and the files written."""

    rows: list[PlanRow]
    table: list[StudyLine]
    rates: list[PlannerRate]
    text: str
    written: tuple[Path, ...]


def run_planners(
    config: PlannersConfig, out: Path, workers: int = 2, progress: bool = True
) -> PlannersResult:
    """Run (or resume) the benchmark into ``out`` (module docstring). Ctrl-C or SIGTERM
    raises ``StudyInterrupted`` (``record.recorded``) with the finished work kept."""
    from rotclone_sim.studies.planners import figures

    out = Path(out)
    plans = config.plans
    t0 = time.perf_counter()
    with recorded(STUDY, out, config) as record:
        rows = run_plans(plans, out / "plans", workers=workers, progress=progress)
        t_plans = time.perf_counter() - t0
        curves = _curves(out / "curves.json", plans, config.curve_step_deg)
        pickups = []
        if config.physics:
            pickups = run_planner_pickups(
                plans.map_specs,
                out / "pickups",
                workers=workers,
                progress=progress,
                locations=config.locations,
                demo=plans.demo,
                rotations=plans.rotations,
            )
        table = study_table(plans, rows)
        rates = planner_rates(plans.map_specs, pickups)
        written = [_write_csv(out / "table.csv", table), _write_csv(out / "pickups.csv", rates)]
        written += figures.plot_maps(out, plans, rows)
        written += figures.plot_eps_series(out, table)
        written += figures.plot_cost_curves(out, curves, plans.rotations)
        written += figures.plot_grid_gap(out, rows)
        written += figures.plot_cost_success(out, rates)
        doc = planners_markdown(plans, rows, table, rates)
        written += [write_text(out / "planners.md", doc), record]
    text = f"{doc}\nplans in {t_plans:.0f} s, everything in {time.perf_counter() - t0:.0f} s"
    return PlannersResult(rows, table, rates, text, tuple(written))


def _curves(path: Path, config: StudyConfig, step_deg: float) -> list[dict]:
    """The cost(theta) curves at ``CURVE_CELLS``, computed once and kept in ``path``
    (recomputed when the refined planner's search changed: ``format``)."""
    key = {"config": config.identity(), "step_deg": step_deg, "format": 4}
    if path.exists():
        doc = read_json(path, str(path), "delete it (the curves are computed again)")
        if isinstance(doc, dict) and doc.get("key") == key and isinstance(doc.get("curves"), list):
            return doc["curves"]
    curves = [cost_curve(config, xy, step_deg) for xy in CURVE_CELLS]
    write_text(path, json.dumps({"key": key, "curves": curves}))
    return curves


def _write_csv(path: Path, records: list) -> Path:
    """A CSV of dataclass records (a dict field as JSON), one line per record."""
    text = io.StringIO(newline="")
    if records:
        w = csv.writer(text)
        w.writerow([fl.name for fl in dataclasses.fields(records[0])])
        for r in records:
            w.writerow(
                [json.dumps(v) if isinstance(v, dict) else v for v in dataclasses.astuple(r)]
            )
    return write_text(path, text.getvalue())


def _f(x: float | None, fmt: str = ".3f") -> str:
    return "–" if x is None else format(x, fmt)


def planners_markdown(
    config: StudyConfig, rows: list[PlanRow], table: list[StudyLine], rates: list[PlannerRate]
) -> str:
    """The tables of the benchmark as Markdown."""
    out = []
    for part, title in (
        ("map", f"Maps ({config.map_step * 100:g} cm)"),
        ("series", f"Series ({config.series_cells} cells)"),
    ):
        lines = [x for x in table if x.part == part]
        if not lines:
            continue
        out += [f"**{title}**", ""]
        out += [
            "| planner | feasible | area [m²] | mean cost [rad] | median cost [rad] | "
            "gain vs grid [rad] | time median [s] | time p95 [s] | graph nodes | graph edges |",
            "|---|---|---|---|---|---|---|---|---|---|",
        ]
        for x in lines:
            out.append(
                f"| {x.label} | {x.feasible}/{x.cells} | {_f(x.area_m2, '.2f')} | "
                f"{_f(x.mean_cost)} | {_f(x.median_cost)} | {_f(x.gain_vs_grid)} | "
                f"{x.cpu_median_s:.2f} | {x.cpu_p95_s:.2f} | {_f(x.nodes, 'd')} | "
                f"{_f(x.edges, 'd')} |"
            )
        common = lines[0].common
        out += [
            "",
            f"Costs [rad] on the {common} cells feasible for every planner of the part; "
            "time: CPU seconds of `plan` per cell on one core; graph: median DP size over the "
            "feasible cells.",
            "",
        ]
    pairs, worse, excess, lost = nesting(config.series_specs, config.series_xy(), rows)
    eps = ", ".join(f"{1000 * e:g}" for e in TUBE_EPS_M)
    deltas = ", ".join(f"{d:g}" for d in TUBE_DELTA_DEG)
    out += [
        f"Nesting (series, eps in {{{eps}}} mm x delta in {{{deltas}}} deg): of {pairs} "
        f"(narrower, wider) pairs on feasible cells, the wider tube lost {lost} cells and "
        f"cost more in {worse} (at most {excess:.4f} rad, after the local polish).",
        "",
    ]
    if rates:
        out += [
            f"**Pickup success of each planner's plan** ({rates[0].n + rates[0].unplanned} "
            "locations, the slice population)",
            "",
            "| planner | preset | held | rate | 95 % Wilson | unplanned | outcomes | "
            "mean cost [rad] |",
            "|---|---|---|---|---|---|---|---|",
        ]
        for r in rates:
            rate = r.successes / r.n if r.n else float("nan")
            others = ", ".join(f"{v} {k}" for k, v in sorted(r.outcomes.items()))
            out.append(
                f"| {_label(config, r.spec)} | {r.tomato} | {r.successes}/{r.n} | {rate:.2f} | "
                f"[{r.low:.2f}, {r.high:.2f}] | {r.unplanned} | {others} | {_f(r.mean_cost)} |"
            )
        out.append("")
    speed = [x for x in table if x.part == "series" and x.spec in ("tube-e10-d10", "freeyaw")]
    if speed:
        out += [
            "**Speed beside the published ladder graph**",
            "",
            "| planner | layers x samples | nodes | edges | time median [s] |",
            "|---|---|---|---|---|",
        ]
        for x in speed:
            graph = [r.graph for r in rows if r.part == "series" and r.spec == x.spec and r.graph]
            shape = f"{graph[0]['layers']} x {graph[0]['samples']}" if graph else "–"
            out.append(
                f"| {x.label} | {shape} | {_f(x.nodes, 'd')} | {_f(x.edges, 'd')} | "
                f"{x.cpu_median_s:.2f} |"
            )
        out += [f"| {DESCARTES_LIGHT} | 50 x 100 | – | – | 0.75 |", ""]
    return "\n".join(out)


def _label(config: StudyConfig, key: str) -> str:
    try:
        return config.spec(key).label
    except KeyError:
        return key
