"""One self-contained HTML page of any results folder: a sweep, regression, compare, demo,
planners, robustness, strategies or predictions folder (``rotclone report``).

``build_report(folder)`` returns the page as a string: the figures inlined as base64 data
URIs, inline CSS, no external resources, so the file can be mailed or attached to a CI run
as is. The page carries a small script that, once loaded, checks that every image decoded
and records the result and any script error on ``#report-check`` (``data-images-ok``,
``data-images-broken``, ``data-errors``), which a headless browser can read back.

The page trusts nothing in the folder (``report_html``): only regular files in it are read
(no links, FIFOs or devices; those are listed as not read), every value goes through
``esc``, and a malformed record is one ConfigError naming the file and the field.
``anonymous`` leaves out the host, CPU and git sha, for pages that are mailed.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from rotclone_sim.errors import ConfigError
from rotclone_sim.show import report_kinds as kinds
from rotclone_sim.show.report_html import Folder, esc, figures, preformatted, section

NOT_RESULTS = ("lock",)
"""Files of a results folder that are no result (the writer's lock), never listed."""

MARKERS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("sweep", ("manifest.json", "cells.csv")),
    ("regress", ("regress.json",)),
    ("demo", ("compare.json", "plan.json")),
    ("compare", ("compare.json",)),
    ("planners", ("table.csv", "plans/manifest.json")),
    ("robustness", ("rates.json",)),
    ("strategies", ("comparison.md",)),
    ("predictions", ("predictions.json",)),
)
"""The kinds of folder, in the order they are recognised, and the files that make each."""
KINDS = tuple(kind for kind, _ in MARKERS)
SECTIONS: dict[str, Callable[[Folder], list[str]]] = {
    "sweep": kinds.sweep_sections,
    "regress": kinds.regress_sections,
    "demo": kinds.compare_sections,
    "compare": kinds.compare_sections,
    "planners": kinds.planners_sections,
    "robustness": kinds.robustness_sections,
    "strategies": kinds.strategies_sections,
    "predictions": kinds.predictions_sections,
}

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


def folder_kind(folder: Path | Folder) -> str:
    """Which of ``KINDS`` the folder holds (by regular files only); ConfigError when none."""
    f = folder if isinstance(folder, Folder) else Folder(Path(folder))
    for kind, names in MARKERS:
        if all(f.has(name) for name in names):
            return kind
    raise ConfigError(
        f"{f.path}: no results folder here (none of: sweep manifest.json + cells.csv, "
        "regress.json, compare.json, planners table.csv + plans/manifest.json, rates.json, "
        "comparison.md, predictions.json, as regular files); give a rotclone output folder"
    )


def build_report(folder: Path, anonymous: bool = False) -> str:
    """The HTML page of an output folder (see ``folder_kind``); ``anonymous`` leaves out
    the host, CPU and git sha."""
    f = Folder(Path(folder))
    if not f.path.is_dir():
        raise ConfigError(f"{f.path}: not a folder; give a results folder")
    kind = folder_kind(f)
    sections = SECTIONS[kind](f)
    if f.has("manifest.json"):
        sections += kinds.manifest_sections(f, anonymous)
    if f.has("summary.txt"):
        sections.append(section("Summary", preformatted(f.text("summary.txt"))))
    sections.append(figures(f))
    sections.append(_listing(f))
    title = f"rotclone {kind} report: {f.path.resolve().name}"
    return (
        "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
        f"<title>{esc(title)}</title><style>{_CSS}</style>"
        f"<script>{_CHECK_SCRIPT}</script></head><body>"
        f"<h1>{esc(title)}</h1><div id='report-check'></div>"
        + "".join(sections)
        + "</body></html>\n"
    )


def _listing(f: Folder) -> str:
    """The other regular files (not embedded) and what was not read, with why."""
    shown = (".png", ".html")
    others = [
        n
        for n in f.listing()
        if f.has(n) and n not in NOT_RESULTS and not n.lower().endswith(shown)
    ]
    body = "<ul>" + "".join(f"<li>{esc(n)}</li>" for n in others) + "</ul>"
    if f.skipped:
        body += (
            "<p>not read:</p><ul>"
            + "".join(f"<li>{esc(n)}: {esc(why)}</li>" for n, why in sorted(f.skipped.items()))
            + "</ul>"
        )
    return section("Other files in the folder (not embedded)", body)
