"""Progress reporting: lines off a terminal, a bar on one; the sweep and regress hooks."""

from __future__ import annotations

import io
import os
import subprocess
import sys
from pathlib import Path

import pytest

from rotclone_sim.progress import Progress
from rotclone_sim.studies import regress as regression
from tests.conftest import HANG_S

ROOT = Path(__file__).resolve().parents[1]


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_lines_when_not_a_terminal():
    stream = io.StringIO()
    with Progress("compare", unit="run", stream=stream) as progress:
        progress.advance("rotation 0.0 deg: success", total=2)
        progress.advance("rotation 22.5 deg: failed")
    assert stream.getvalue().splitlines() == [
        "[1/2] rotation 0.0 deg: success",
        "[2/2] rotation 22.5 deg: failed",
    ]


def test_unknown_total_and_resumed_count():
    stream = io.StringIO()
    progress = Progress("sweep", unit="cell", initial=9, stream=stream)
    progress.advance("9 cells planned", 9)
    assert stream.getvalue() == "[18/?] 9 cells planned\n"


def test_bar_on_a_terminal():
    stream = _Terminal()
    with Progress("regress", total=3, unit="run", stream=stream) as progress:
        progress.advance("location 0 (firm): success")
    text = stream.getvalue()
    assert "regress" in text and "1/3" in text and "[1/3] location" not in text


def test_run_set_reports_each_row(monkeypatch, tmp_path, capsys):
    def fake_case(task):
        index, tomato = task
        return regression.RegressionRow(
            index=index,
            x=0.0,
            y=0.0,
            tomato=tomato.name,
            outcome="held",
            success=True,
            carried_fraction=1.0,
            slice_height_m=0.1,
            rotation_rad=0.0,
            cost=1.0,
            draw={},
        )

    monkeypatch.setattr(regression, "run_case", fake_case)
    slices = tuple(regression.resolve_slice(p) for p in regression.PRESETS)
    rows = regression.run_set(tmp_path / "set", [0, 1], slices, workers=1)
    n = 2 * len(regression.PRESETS)
    lines = capsys.readouterr().err.splitlines()
    assert len(rows) == n and len(lines) == n
    assert lines[0] == "[1/4] location 0 (firm): held" and lines[-1].startswith("[4/4] ")


def test_disabled_progress_counts_silently():
    stream = io.StringIO()
    with Progress("regress", total=2, stream=stream, enabled=False) as progress:
        progress.advance("location 0 (firm): held")
    assert progress.count == 1 and stream.getvalue() == ""


@pytest.mark.study
def test_sweep_prints_one_line_per_task_when_piped(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    argv = [sys.executable, "-m", "rotclone_sim.cli", "sweep", "--out", str(tmp_path / "s")]
    argv += ["--xmin", "-0.6", "--xmax", "0.6", "--ymin", "-0.6", "--ymax", "0.6"]
    argv += ["--step", "0.3", "--rotations", "2", "--backend", "inline"]
    done = subprocess.run(argv, env=env, capture_output=True, text=True, timeout=HANG_S)
    assert done.returncode == 0, done.stderr
    lines = [line for line in done.stderr.splitlines() if line.startswith("[")]
    assert lines[0].startswith("[9/25] sweep s: 9 cells planned"), done.stderr
    assert lines[-1].startswith("[25/25]") and "\r" not in done.stderr
