"""Every physics study stops alike under SIGTERM and Ctrl-C: exit 143 / 130, one line that
names the folder and the command that resumes it, no worker left alive, and the finished
runs kept (the resumed folder's dry run counts them)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from test_pool import descendants, none_alive
from test_sweep_safety import _wait_for_a_row

from tests.conftest import HANG_S

pytestmark = [
    pytest.mark.study,
    pytest.mark.slow,
]  # each waits for a physics run to finish (tens of seconds)

STUDIES = {
    "robustness": ["--quick", "--factors", "mass_factor", "--per-level", "2"],
    "strategies": ["--trials", "2"],
    "regress": ["--subset", "4"],
    "predictions": ["--quick"],
}
ROWS = {"strategies": "trials.jsonl"}
"""A study's file of finished runs, where it is not ``rows.jsonl``."""


def _study(name: str, out: Path, *flags: str) -> subprocess.Popen:
    cmd = [sys.executable, "-m", "rotclone_sim.cli", name, *STUDIES[name], "--out", str(out)]
    env = {**os.environ, "MUJOCO_GL": "egl"}
    return subprocess.Popen(
        [*cmd, "--workers", "2", "--no-progress", *flags],
        env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip


CASES = [(name, signal.SIGTERM, 143) for name in sorted(STUDIES)]
CASES.append(("robustness", signal.SIGINT, 130))  # Ctrl-C takes the same path (interrupts.py)


@pytest.mark.parametrize("name, sig, code", CASES, ids=[f"{n}-{s.name}" for n, s, _ in CASES])
def test_a_study_stops_keeps_its_runs_and_leaves_no_worker(tmp_path, name, sig, code):
    out = tmp_path / name
    proc = _study(name, out)
    rows = out / ROWS.get(name, "rows.jsonl")
    _wait_for_a_row(proc, rows)
    workers = descendants(proc.pid)
    proc.send_signal(sig)
    returncode = proc.wait(timeout=HANG_S)  # a hang guard only
    err = proc.stderr.read()
    assert returncode == code, err
    last = err.splitlines()[-1]  # MuJoCo may warn above it about an unstable run
    assert last.startswith("interrupted: ") and "stored in " + str(out) in last, err
    assert f"resume with: rotclone {name} --config {out / 'study.json'}" in last, err
    assert none_alive(workers, within_s=60), "a worker outlived the study"
    stored = len(rows.read_text().splitlines())
    assert stored >= 1
    dry = subprocess.run(
        [sys.executable, "-m", "rotclone_sim.cli", name, "--config", str(out / "study.json"),
         "--dry-run"],
        capture_output=True, text=True, timeout=HANG_S,
    )  # fmt: skip
    assert dry.returncode == 0, dry.stderr
    assert f"{stored} stored" in dry.stdout + dry.stderr
    assert json.loads((out / "study.json").read_text())  # the config it resumes from
