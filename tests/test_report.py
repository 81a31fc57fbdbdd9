"""``rotclone report``: one self-contained HTML page per output folder, checked in a real
headless browser (Debian's chromium) when one is installed."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from rotclone_sim.cli.main import main
from rotclone_sim.show.report import build_report, folder_kind
from tests.conftest import HANG_S

ROOT = Path(__file__).resolve().parents[1]
ARTEFACTS = ROOT / "results" / "test-artefacts"
GRID = ["--xmin", "-0.6", "--xmax", "0.6", "--ymin", "-0.6", "--ymax", "0.6", "--step", "0.3"]


@pytest.fixture(scope="module")
def sweep_dir(tmp_path_factory) -> Path:
    """A small rotated sweep with its unrotated baseline (summary.txt, four figures)."""
    root = tmp_path_factory.mktemp("report")
    common = [*GRID, "--backend", "inline", "--no-progress"]
    assert main(["sweep", *common, "--rotations", "1", "--out", str(root / "base")]) == 0
    argv = ["sweep", *common, "--rotations", "4", "--out", str(root / "rot")]
    assert main([*argv, "--baseline", str(root / "base")]) == 0
    return root / "rot"


def _regress_dir(folder: Path) -> Path:
    folder.mkdir()
    row = dict(index=3, x=0.4, y=0.1, tomato="firm", success=True, slice_height_m=0.05)
    rate = dict(tomato="firm", successes=1, n=1, low=0.2, high=1.0, baseline=0.9, rate=1.0)
    doc = {"rows": [dict(row, rotation_rad=0.0, cost=2.5)], "rates": [dict(rate, regressed=False)]}
    (folder / "regress.json").write_text(json.dumps(doc))
    return folder


def _compare_dir(folder: Path) -> Path:
    folder.mkdir()
    run = dict(rotation_rad=0.3927, rotation_index=1, start_index=0, cost=2.75, success=True)
    run.update(slice_height_m=0.051, slice_to_tip_m=0.004, slips=0, tears=0, warnings=[])
    doc = {"target_xy": [0.45, 0.1], "tomato": "firm", "rotations": [run]}
    (folder / "compare.json").write_text(json.dumps(doc))
    return folder


def test_sweep_page_is_self_contained_with_tables(sweep_dir):
    page = build_report(sweep_dir)
    assert folder_kind(sweep_dir) == "sweep"
    assert (sweep_dir / "lock").is_file() and "<li>lock</li>" not in page  # no result
    assert "<li>study.json</li>" in page and "<li>cells.csv</li>" in page
    assert "http://" not in page and "https://" not in page
    sources = re.findall(r"src='([^']*)'", page)
    assert len(sources) == 4 and all(s.startswith("data:image/png;base64,") for s in sources)
    for needle in (
        "cells</td><td class='num'>25",
        "feasible area [m^2]",
        "cost median",
        "cells feasible in both",
        "git_sha",
        "cells/s",
        "closed-form",
    ):
        assert needle in page, needle


def test_regress_and_compare_pages(tmp_path):
    regress = build_report(_regress_dir(tmp_path / "regress"))
    assert "Success rates" in regress and "<td>ok</td>" in regress
    compare = build_report(_compare_dir(tmp_path / "compare"))
    assert "1/1 feasible rotations picked the slice up" in compare
    assert "<td class='num'>22.5</td>" in compare


def test_compare_page_counts_a_planners_own_path_apart(tmp_path):
    folder = _compare_dir(tmp_path / "compare")
    doc = json.loads((folder / "compare.json").read_text())
    own = dict(doc["rotations"][0], rotation_rad=2.26, cost=2.72, outcome="held")
    doc["rotations"].append(dict(own, planner="refined"))
    (folder / "compare.json").write_text(json.dumps(doc))
    page = build_report(folder)
    assert "1/1 feasible rotations picked the slice up; the refined plan's path: held" in page
    assert "<th>planner</th>" in page


def test_cli_writes_the_page_and_refuses_other_folders(sweep_dir, tmp_path, capsys):
    out = tmp_path / "page.html"
    assert main(["report", str(sweep_dir), "--out", str(out)]) == 0
    assert out.read_text().startswith("<!DOCTYPE html>")
    assert main(["report", str(tmp_path / "missing")]) == 2
    (tmp_path / "empty").mkdir()
    assert main(["report", str(tmp_path / "empty")]) == 2
    assert "error" in capsys.readouterr().err


def _chromium(*args: str) -> subprocess.CompletedProcess:
    argv = ["chromium", "--headless", "--disable-gpu", "--no-sandbox", "--enable-logging=stderr"]
    argv += ["--v=0", "--virtual-time-budget=5000", *args]
    return subprocess.run(argv, capture_output=True, text=True, timeout=HANG_S, check=True)


@pytest.mark.render
@pytest.mark.skipif(
    shutil.which("chromium") is None,
    reason="chromium is not installed (apt-get install -y chromium; .ci/run installs it)",
)
def test_page_renders_in_headless_chromium(sweep_dir):
    ARTEFACTS.mkdir(parents=True, exist_ok=True)
    page = ARTEFACTS / "sweep_report.html"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    subprocess.run(
        [sys.executable, "-m", "rotclone_sim.cli", "report", str(sweep_dir), "--out", str(page)],
        env=env,
        check=True,
        timeout=HANG_S,
    )
    dom = _chromium("--dump-dom", page.as_uri())
    marker = re.search(r'<div id="report-check"([^>]*)>', dom.stdout)
    assert marker, dom.stdout[:500]
    assert 'data-images-ok="4"' in marker.group(1) and 'data-images-broken="0"' in marker.group(1)
    assert 'data-errors=""' in marker.group(1)
    console = [line for line in dom.stderr.splitlines() if ":CONSOLE" in line]
    assert not console, console
    shot = ARTEFACTS / "sweep_report.png"
    _chromium(f"--screenshot={shot}", "--window-size=1200,2600", page.as_uri())
    assert shot.stat().st_size > 10_000
    print(f"report screenshot: {shot}")


def test_planners_page_has_both_tables(tmp_path):
    folder = tmp_path / "planners"
    (folder / "plans").mkdir(parents=True)
    (folder / "plans" / "manifest.json").write_text("{}")
    (folder / "table.csv").write_text("part,spec,feasible,median_cost\nmap,grid,216,2.596\n")
    (folder / "pickups.csv").write_text("spec,tomato,successes,n\ngrid,firm,19,20\n")
    assert folder_kind(folder) == "planners"
    page = build_report(folder)
    assert "Planners: maps and series" in page and "<td class='num'>2.596</td>" in page
    assert "Pickup success per planner" in page and "<td class='num'>19</td>" in page
