"""Long plans run their rotations in blocks: same verdicts as one array job, progress per
block, and the ``plan`` command reports it."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import rotclone_sim.planning.planner as planner_module
from tests.conftest import HANG_S


def _rows(verdicts):
    return [(v.rotation_index, v.start_index, v.reason, v.feasible, v.cost) for v in verdicts]


def test_blocks_give_the_verdicts_of_one_array_job(planner16, monkeypatch):
    xy = (0.45, 0.10)
    thetas = 2 * np.pi * np.arange(16) / 16
    monkeypatch.setattr(planner_module, "ROTATION_BLOCK", 10**6)
    whole = planner16.evaluate_thetas(xy, thetas, exhaustive=True)
    monkeypatch.setattr(planner_module, "ROTATION_BLOCK", 5)
    seen = []
    planner16.rotation_progress = lambda done, total: seen.append((done, total))
    try:
        blocks = planner16.evaluate_thetas(xy, thetas, exhaustive=True)
    finally:
        planner16.rotation_progress = None
    assert _rows(blocks) == _rows(whole)
    assert all(np.array_equal(a.q, b.q, equal_nan=True) for a, b in zip(blocks, whole, strict=True))
    assert seen == [(5, 16), (10, 16), (15, 16), (16, 16)]


@pytest.mark.study
def test_plan_command_reports_blocks_of_a_long_plan(tmp_path):
    out = tmp_path / "plan.json"
    rotations = planner_module.ROTATION_BLOCK + 8
    argv = [sys.executable, "-m", "rotclone_sim.cli", "plan", "--x", "0.45", "--y", "0.10"]
    argv += ["--rotations", str(rotations), "--out", str(out)]
    env = {**os.environ, "MUJOCO_GL": "egl"}
    done = subprocess.run(argv, env=env, capture_output=True, text=True, timeout=HANG_S)
    assert done.returncode == 0, done.stderr
    block = planner_module.ROTATION_BLOCK
    lines = [line for line in done.stderr.splitlines() if "rotations checked" in line]
    assert lines == [
        f"[{block}/{rotations}] rotations checked: {block} of {rotations}",
        f"[{rotations}/{rotations}] rotations checked: {rotations} of {rotations}",
    ]
    assert len(json.loads(out.read_text())["candidates"]) == 8 * rotations
