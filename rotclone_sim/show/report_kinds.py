"""The sections of the report page of each kind of results folder (``show.report``): each
reads its records field by field (``report_html.Record``) and prints through ``esc``."""

from __future__ import annotations

import csv
import io
import math
from collections import Counter

import numpy as np

from rotclone_sim.show.report_html import (
    ANONYMOUS,
    Folder,
    Record,
    esc,
    key_values,
    preformatted,
    section,
    table,
)


def sweep_sections(folder: Folder) -> list[str]:
    from rotclone_sim.sweep.store import parse_cells_csv

    config = folder.record("manifest.json").obj("config")
    cells = parse_cells_csv(folder.text("cells.csv"), str(folder.path / "cells.csv"))
    feasible = [c for c in cells if c.feasible]
    costs = np.array([c.best_cost for c in feasible if c.best_cost is not None], float)
    costs = costs[np.isfinite(costs)]
    step = config.get("step", "number", None)
    rows: list[list] = [
        ["cells", len(cells)],
        ["feasible cells", len(feasible)],
        ["feasible area [m^2]", len(feasible) * step**2 if step else None],
        ["cost mean [rad]", float(costs.mean()) if costs.size else None],
        ["cost median [rad]", float(np.median(costs)) if costs.size else None],
    ]
    reasons = Counter(c.reason for c in cells if not c.feasible)
    rows += [[f"infeasible: {reason}", n] for reason, n in sorted(reasons.items())]
    return [section("Sweep", table(["quantity", "value"], rows))]


SESSION_FIELDS = ("started", "finished", "interrupted", "backend", "workers")


def manifest_sections(folder: Folder, anonymous: bool) -> list[str]:
    """A run folder's config, sessions and the last session's environment (without
    ``ANONYMOUS`` fields when ``anonymous``)."""
    manifest = folder.record("manifest.json")
    sessions = [s.check(dict, "an object") for s in manifest.items("sessions")]
    rows = []
    for s in sessions:
        computed = s.get("computed", None, s.get("computed_cells", None, None))  # old sweeps
        rate = s.get("per_s", None, s.get("cells_per_s", None, None))
        rows.append(
            [s.get(k, None, None) for k in SESSION_FIELDS]
            + [computed, s.get("wall_s", None, None), rate]
        )
    unit = manifest.get("unit", "str", "cell")
    environment = sessions[-1].obj("environment").value if sessions else {}
    if anonymous:
        environment = {k: v for k, v in environment.items() if k not in ANONYMOUS}
    total, finished = (manifest.get(k, None, None) for k in ("wall_s", "finished"))
    return [
        section("Config", key_values(manifest.obj("config").value)),
        section(
            "Sessions",
            table([*SESSION_FIELDS, f"{unit}s computed", "wall [s]", f"{unit}s/s"], rows)
            + f"<p>total wall time [s]: {esc(total)}; finished: {esc(finished)}</p>",
        ),
        section("Environment (last session)", key_values(environment)),
    ]


def regress_sections(folder: Folder) -> list[str]:
    doc = folder.record("regress.json")
    rates = [
        [r.get("tomato"), r.get("successes", "int"), r.get("n", "int"), r.get("rate", "number")]
        + [r.get("low", "number"), r.get("high", "number"), r.get("baseline", "number")]
        + ["REGRESSED" if r.get("regressed", "bool") else "ok"]
        for r in doc.items("rates")
    ]
    keys = ("index", "x", "y", "tomato", "success", "slice_height_m", "cost")
    runs = [[r.get(k) for k in keys] for r in doc.items("rows")]
    header = ["tomato", "successes", "runs", "rate", "95 % low", "95 % high", "baseline"]
    return [
        section("Success rates", table([*header, "verdict"], rates)),
        section(
            "Runs",
            table(["location", "x [m]", "y [m]", "tomato", "success", "height [m]", "cost"], runs),
        ),
    ]


def compare_sections(folder: Folder) -> list[str]:
    doc = folder.record("compare.json")
    rotations = doc.items("rotations")
    rows = [
        [
            math.degrees(r.get("rotation_rad", "number")),
            r.get("start_index"),
            r.get("cost"),
            r.get("success"),
            100 * r.get("slice_height_m", "number"),
            100 * r.get("slice_to_tip_m", "number"),
            r.get("slips"),
            r.get("tears"),
            r.get("planner", None, "grid"),
        ]
        for r in rotations
    ]
    grid = [r for r in rotations if r.get("planner", None, "grid") == "grid"]
    ok = sum(bool(r.get("success")) for r in grid)
    own = "".join(
        f"; the {esc(r.get('planner'))} plan's path: {esc(r.get('outcome', None, None))}"
        for r in rotations
        if r.get("planner", None, "grid") != "grid"
    )
    target = doc.field("target_xy", [None, None]).check(list, "a list [x, y]")
    x, y = (target.get(i, None, None) for i in (0, 1))
    header = ["rotation [deg]", "start", "cost [rad]", "success", "height [cm]", "to tip [cm]"]
    sections = [
        section(
            "Rotations run in physics",
            f"<p>slice at ({esc(x)}, {esc(y)}) m, tomato {esc(doc.get('tomato', None, None))}: "
            f"{ok}/{len(grid)} feasible rotations picked the slice up{own}</p>"
            + table([*header, "slips", "tears", "planner"], rows),
        )
    ]
    if folder.has("plan.json"):
        sections.append(section("Plan (best candidate)", _plan(folder.record("plan.json"))))
    return sections


def _plan(plan: Record) -> str:
    best = plan.field("best", None)
    if best.value is None:
        return "<p>no feasible rotation</p>"
    best.check(dict, "an object")
    return key_values(
        {
            "planner": plan.get("planner", None, "grid"),
            "rotation [deg]": math.degrees(best.get("rotation_rad", "number")),
            "start branch": best.get("start_index"),
            "cost [rad]": best.get("cost"),
            "waypoints": len(best.get("t", "list")),
            "candidates checked": len(plan.get("candidates", "list", [])),
        }
    )


def _csv_table(folder: Folder, name: str) -> str:
    """A CSV file as a table (numbers right-aligned), or a note when it is empty."""
    try:
        rows = list(csv.reader(io.StringIO(folder.text(name), newline="")))
    except csv.Error as exc:
        from rotclone_sim.errors import ConfigError

        raise ConfigError(f"{folder.path / name}: not a CSV file ({exc})") from None
    if not rows:
        return "<p>none</p>"

    def value(text: str):
        try:
            return float(text) if "." in text or "e" in text else int(text)
        except ValueError:
            return text

    return table(rows[0], [[value(v) for v in row] for row in rows[1:]])


def planners_sections(folder: Folder) -> list[str]:
    """The planners benchmark: its table per part and planner, and the pickup rates."""
    sections = [section("Planners: maps and series", _csv_table(folder, "table.csv"))]
    if folder.has("pickups.csv"):
        sections.append(section("Pickup success per planner", _csv_table(folder, "pickups.csv")))
    return sections


def robustness_sections(folder: Folder) -> list[str]:
    """The robustness sweep: the rate of every factor, level and slice."""
    keys = ("factor", "level", "preset", "successes", "n", "rate", "low", "high")
    rows = []
    for r in folder.record("rates.json").items("rates"):
        for k in ("successes", "n"):
            r.get(k, "int")
        outcomes = r.obj("outcomes").value
        rows.append(
            [r.get(k) for k in keys] + [", ".join(f"{k}: {v}" for k, v in outcomes.items())]
        )
    header = ["factor", "level", "slice", "held", "runs", "rate", "95 % low", "95 % high"]
    return [section("Success rate per factor and level", table([*header, "outcomes"], rows))]


def strategies_sections(folder: Folder) -> list[str]:
    return [section("Strategies against Feng et al.", preformatted(folder.text("comparison.md")))]


def predictions_sections(folder: Folder) -> list[str]:
    keys = ["variant", "preset", "take", "predicted_mm", "shallowest_held_mm"]
    keys.append("deepest_not_held_mm")
    rows = [[t.get(k) for k in keys] for t in folder.record("predictions.json").items("thresholds")]
    header = ["series", "preset", "take", "predicted [mm]", "shallowest held [mm]"]
    sections = [section("Thresholds", table([*header, "deepest not held [mm]"], rows))]
    if folder.has("predictions.md"):
        sections.append(section("Tables", preformatted(folder.text("predictions.md"))))
    return sections
