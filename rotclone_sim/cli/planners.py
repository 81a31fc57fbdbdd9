"""``rotclone planners``: the planners benchmark, from the plans to the figures and tables.

The folder: ``plans/`` (the study's plans, ``sweep.planner_study``), ``pickups/`` (the
physics runs, ``physics.planner_pickups``), and ``table.csv``, ``pickups.csv``,
``curves.json``, ``planners.md`` (the tables as Markdown, for the README) and the figures
(``show.planner_plots``). Each part resumes after a kill.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import sys
import time
from pathlib import Path

from rotclone_sim.physics.planner_pickups import PlannerRate, planner_rates, run_planner_pickups
from rotclone_sim.sweep.planner_study import (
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

CURVE_CELLS = ((0.45, 0.10), (0.30, -0.40), (-0.50, 0.20))
"""The cells of the cost(theta) curves [m] (the README's example cell and two others)."""
DESCARTES_LIGHT = "descartes_light (published: 0.70 s build + 0.051 s search)"
"""The published ladder-graph timing the speed table is set beside (facts.md)."""


def cmd_planners(args) -> None:
    """Run (or resume) the benchmark into ``args.out`` and print its tables."""
    from rotclone_sim.show import planner_plots as pp

    out = Path(args.out)
    config = StudyConfig.quick() if args.quick else StudyConfig()
    t0 = time.perf_counter()
    try:
        rows = run_plans(config, out / "plans", workers=args.workers)
        t_plans = time.perf_counter() - t0
        curves = _curves(out / "curves.json", config, 10.0 if args.quick else 1.0)
        pickups = []
        if not args.no_physics:
            pickups = run_planner_pickups(
                config.map_specs,
                out / "pickups",
                workers=args.workers,
                locations=2 if args.quick else 20,
                demo=config.demo,
                rotations=config.rotations,
            )
    except KeyboardInterrupt:
        print(f"interrupted; finished work is in {out}, rerun to resume", file=sys.stderr)
        raise SystemExit(130) from None
    table = study_table(config, rows)
    rates = planner_rates(config.map_specs, pickups)
    _write_csv(out / "table.csv", table)
    _write_csv(out / "pickups.csv", rates)
    pp.plot_maps(out, config, rows)
    pp.plot_eps_series(out, table)
    pp.plot_cost_curves(out, curves, config.rotations)
    pp.plot_grid_gap(out, rows)
    pp.plot_cost_success(out, rates)
    doc = planners_markdown(config, rows, table, rates)
    (out / "planners.md").write_text(doc)
    print(doc)
    print(
        f"plans in {t_plans:.0f} s, everything in {time.perf_counter() - t0:.0f} s; "
        f"wrote the tables and figures to {out}"
    )


def _curves(path: Path, config: StudyConfig, step_deg: float) -> list[dict]:
    """The cost(theta) curves at ``CURVE_CELLS``, computed once and kept in ``path``."""
    key = {"config": config.identity(), "step_deg": step_deg, "format": 3}
    if path.exists():
        doc = json.loads(path.read_text())
        if doc.get("key") == key:
            return doc["curves"]
    curves = [cost_curve(config, xy, step_deg) for xy in CURVE_CELLS]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({"key": key, "curves": curves}))
    return curves


def _write_csv(path: Path, records: list) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as f:
        if not records:
            return
        names = [fl.name for fl in dataclasses.fields(records[0])]
        w = csv.writer(f)
        w.writerow(names)
        for r in records:
            w.writerow(
                [json.dumps(v) if isinstance(v, dict) else v for v in dataclasses.astuple(r)]
            )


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
            "| planner | feasible | area [m²] | mean cost | median cost | gain vs grid | "
            "time median [s] | time p95 [s] | graph nodes | graph edges |",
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
            "| planner | preset | held | rate | 95 % Wilson | unplanned | outcomes | mean cost |",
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
