"""One self-contained HTML page of a sweep, regression, compare, demo or planners folder.

``build_report(folder)`` returns the page as a string: the figures inlined as base64 data
URIs, inline CSS, no external resources, so the file can be mailed or attached to a CI run
as is. The page carries a small script that, once loaded, checks that every image decoded
and records the result and any script error on ``#report-check`` (``data-images-ok``,
``data-images-broken``, ``data-errors``), which a headless browser can read back.
"""

from __future__ import annotations

import base64
import json
import math
from collections import Counter
from html import escape
from pathlib import Path

import numpy as np

from rotclone_sim.errors import ConfigError

KINDS = ("sweep", "regress", "demo", "compare", "planners")
"""What a folder can hold, in the order they are recognised."""
NOT_RESULTS = ("lock",)
"""Files of a results folder that are no result (the writer's lock), never listed."""

_CSS = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1100px;
       color: #222; padding: 0 1em; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.5em 0 1em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; }
th { background: #f3f3f3; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
pre { background: #f7f7f7; padding: 0.6em; overflow-x: auto; }
.figures { display: flex; flex-wrap: wrap; gap: 1em; }
figure { margin: 0; flex: 1 1 480px; } figure img { max-width: 100%; height: auto; }
figcaption { font-size: 0.9em; color: #555; }
"""

_CHECK_SCRIPT = """
(function () {
  var errors = [];
  window.addEventListener("error", function (e) { errors.push(String(e.message)); });
  window.addEventListener("load", function () {
    var imgs = Array.prototype.slice.call(document.images);
    var ok = imgs.filter(function (i) { return i.complete && i.naturalWidth > 0; });
    var marker = document.getElementById("report-check");
    marker.setAttribute("data-images-ok", String(ok.length));
    marker.setAttribute("data-images-broken", String(imgs.length - ok.length));
    marker.setAttribute("data-errors", errors.join(" | "));
  });
})();
"""


def folder_kind(folder: Path) -> str:
    """Which of ``KINDS`` the folder holds; ConfigError when none."""
    folder = Path(folder)
    if (folder / "manifest.json").exists() and (folder / "cells.csv").exists():
        return "sweep"
    if (folder / "regress.json").exists():
        return "regress"
    if (folder / "compare.json").exists():
        return "demo" if (folder / "plan.json").exists() else "compare"
    if (folder / "table.csv").exists() and (folder / "plans" / "manifest.json").exists():
        return "planners"
    raise ConfigError(
        f"{folder}: no sweep (manifest.json + cells.csv), regress.json, compare.json or "
        "planners benchmark (table.csv + plans/) here"
    )


def build_report(folder: Path) -> str:
    """The HTML page of an output folder (see ``folder_kind``)."""
    folder = Path(folder)
    kind = folder_kind(folder)
    sections = {
        "sweep": _sweep_sections,
        "regress": _regress_sections,
        "planners": _planners_sections,
    }.get(kind, _compare_sections)(folder)
    summary_txt = folder / "summary.txt"
    if summary_txt.exists():
        sections.append(_section("Summary", f"<pre>{escape(summary_txt.read_text())}</pre>"))
    sections.append(_figures(folder))
    others = sorted(
        p.name
        for p in folder.iterdir()
        if p.is_file() and p.suffix not in (".png", ".html") and p.name not in NOT_RESULTS
    )
    items = "".join(f"<li>{escape(name)}</li>" for name in others)
    sections.append(_section("Other files in the folder (not embedded)", f"<ul>{items}</ul>"))
    title = f"rotclone {kind} report: {folder.resolve().name}"
    return (
        "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
        f"<title>{escape(title)}</title><style>{_CSS}</style>"
        f"<script>{_CHECK_SCRIPT}</script></head><body>"
        f"<h1>{escape(title)}</h1><div id='report-check'></div>"
        + "".join(sections)
        + "</body></html>\n"
    )


def _section(heading: str, body: str) -> str:
    return f"<section><h2>{escape(heading)}</h2>{body}</section>"


def _text(value) -> str:
    """A value as escaped text: floats to 4 significant digits."""
    if isinstance(value, float) and not math.isnan(value):
        return f"{value:.4g}"
    return escape(str(value))


def _cell(value) -> str:
    number = isinstance(value, int | float) and not isinstance(value, bool)
    return f"<td class='num'>{_text(value)}</td>" if number else f"<td>{_text(value)}</td>"


def _table(header: list[str], rows: list[list]) -> str:
    head = "".join(f"<th>{escape(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(_cell(v) for v in row) + "</tr>" for row in rows)
    return f"<table><tr>{head}</tr>{body}</table>"


def _key_values(doc: dict) -> str:
    return _table(["key", "value"], [[k, v] for k, v in doc.items()])


def _figures(folder: Path) -> str:
    figures = []
    for path in sorted(folder.glob("*.png")):
        data = base64.b64encode(path.read_bytes()).decode("ascii")
        figures.append(
            f"<figure><img src='data:image/png;base64,{data}' alt='{escape(path.name)}'>"
            f"<figcaption>{escape(path.name)}</figcaption></figure>"
        )
    body = f"<div class='figures'>{''.join(figures)}</div>" if figures else "<p>none</p>"
    return _section("Figures", body)


def _sweep_sections(folder: Path) -> list[str]:
    from rotclone_sim.sweep.store import read_cells_csv

    manifest = json.loads((folder / "manifest.json").read_text())
    cells = read_cells_csv(folder / "cells.csv")
    config = manifest.get("config", {})
    feasible = [c for c in cells if c.feasible]
    costs = np.array([c.best_cost for c in feasible if c.best_cost is not None], float)
    costs = costs[np.isfinite(costs)]
    step = config.get("step")
    rows: list[list] = [
        ["cells", len(cells)],
        ["feasible cells", len(feasible)],
        ["feasible area [m^2]", len(feasible) * step**2 if step else None],
        ["cost mean [rad]", float(costs.mean()) if costs.size else None],
        ["cost median [rad]", float(np.median(costs)) if costs.size else None],
    ]
    reasons = Counter(c.reason for c in cells if not c.feasible)
    rows += [[f"infeasible: {reason}", n] for reason, n in sorted(reasons.items())]
    sessions = manifest.get("sessions", [])
    session_rows = [
        [
            s.get("started"),
            s.get("finished"),
            s.get("backend"),
            s.get("workers"),
            s.get("computed_cells"),
            s.get("wall_s"),
            s.get("cells_per_s"),
        ]
        for s in sessions
    ]
    environment = sessions[-1].get("environment", {}) if sessions else {}
    return [
        _section("Sweep", _table(["quantity", "value"], rows)),
        _section("Config", _key_values(config)),
        _section(
            "Sessions",
            _table(
                ["started", "finished", "backend", "workers", "cells", "wall [s]", "cells/s"],
                session_rows,
            )
            + f"<p>total wall time: {_text(manifest.get('wall_s'))} s; "
            + f"finished: {_text(manifest.get('finished'))}</p>",
        ),
        _section("Environment (last session)", _key_values(environment)),
    ]


def _regress_sections(folder: Path) -> list[str]:
    doc = json.loads((folder / "regress.json").read_text())
    rates = [
        [
            r["tomato"],
            r["successes"],
            r["n"],
            r["rate"],
            r["low"],
            r["high"],
            r["baseline"],
            "REGRESSED" if r["regressed"] else "ok",
        ]
        for r in doc.get("rates", [])
    ]
    runs = [
        [r["index"], r["x"], r["y"], r["tomato"], r["success"], r["slice_height_m"], r["cost"]]
        for r in doc.get("rows", [])
    ]
    header = ["tomato", "successes", "runs", "rate", "95 % low", "95 % high", "baseline"]
    return [
        _section("Success rates", _table([*header, "verdict"], rates)),
        _section(
            "Runs",
            _table(["location", "x [m]", "y [m]", "tomato", "success", "height [m]", "cost"], runs),
        ),
    ]


def _compare_sections(folder: Path) -> list[str]:
    doc = json.loads((folder / "compare.json").read_text())
    rotations = doc.get("rotations", [])
    rows = [
        [
            float(np.degrees(r["rotation_rad"])),
            r["start_index"],
            r["cost"],
            r["success"],
            100 * r["slice_height_m"],
            100 * r["slice_to_tip_m"],
            r["slips"],
            r["tears"],
            r.get("planner", "grid"),
        ]
        for r in rotations
    ]
    grid = [r for r in rotations if r.get("planner", "grid") == "grid"]
    ok = sum(r["success"] for r in grid)
    own = "".join(
        f"; the {escape(str(r['planner']))} plan's path: {escape(str(r.get('outcome')))}"
        for r in rotations
        if r not in grid
    )
    x, y = doc.get("target_xy", [None, None])
    header = ["rotation [deg]", "start", "cost [rad]", "success", "height [cm]", "to tip [cm]"]
    sections = [
        _section(
            "Rotations run in physics",
            f"<p>slice at ({x}, {y}) m, tomato {escape(str(doc.get('tomato')))}: "
            f"{ok}/{len(grid)} feasible rotations picked the slice up{own}</p>"
            + _table([*header, "slips", "tears", "planner"], rows),
        )
    ]
    plan_path = folder / "plan.json"
    if plan_path.exists():
        plan = json.loads(plan_path.read_text())
        best = plan.get("best")
        body = "<p>no feasible rotation</p>"
        if best:
            body = _key_values(
                {
                    "planner": plan.get("planner", "grid"),
                    "rotation [deg]": float(np.degrees(best["rotation_rad"])),
                    "start branch": best["start_index"],
                    "cost [rad]": best["cost"],
                    "waypoints": len(best["t"]),
                    "candidates checked": len(plan.get("candidates", [])),
                }
            )
        sections.append(_section("Plan (best candidate)", body))
    return sections


def _csv_table(path: Path) -> str:
    """A CSV file as an HTML table (numbers right-aligned), or a note when it is empty."""
    import csv

    with path.open(newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return "<p>none</p>"

    def value(text: str):
        try:
            return float(text) if "." in text or "e" in text else int(text)
        except ValueError:
            return text

    return _table(rows[0], [[value(v) for v in row] for row in rows[1:]])


def _planners_sections(folder: Path) -> list[str]:
    """The planners benchmark: its table per part and planner, and the pickup rates."""
    sections = [_section("Planners: maps and series", _csv_table(folder / "table.csv"))]
    if (folder / "pickups.csv").exists():
        sections.append(_section("Pickup success per planner", _csv_table(folder / "pickups.csv")))
    return sections
