"""The examples run as scripts with small settings; every script entry point imports
rotclone_sim (which picks the GL backend) before MuJoCo."""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import HANG_S

ROOT = Path(__file__).resolve().parents[1]
SCRIPTS = sorted([*ROOT.glob("examples/*.py"), *ROOT.glob("benchmarks/*.py")])


def _run(script: str, *args: str) -> str:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    done = subprocess.run(
        [sys.executable, str(ROOT / "examples" / script), *args],
        env=env,
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=HANG_S,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert "glfw" not in done.stderr.lower(), done.stderr
    return done.stdout


@pytest.mark.study
def test_plan_one_slice():
    out = _run("plan_one_slice.py", "--rotations", "4")
    assert out.count("\n") == 6 and "plan: rotation" in out


@pytest.mark.physics
@pytest.mark.render
def test_pickup_video(tmp_path):
    video = tmp_path / "pickup.mp4"
    out = _run("pickup_video.py", str(video), "--width", "96", "--height", "72")
    assert "pickup: held" in out and video.stat().st_size > 1000


@pytest.mark.study
def test_small_sweep(tmp_path):
    out = _run("small_sweep.py", "--step", "0.4", "--rotations", "2", "--out", str(tmp_path))
    assert "36 cells" in out and (tmp_path / "cost_map.png").stat().st_size > 1000
    assert (tmp_path / "study.json").is_file()


def _first_import(tree: ast.Module, package: str) -> int | None:
    """Line of the first import of ``package`` anywhere in the file."""
    lines = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module:
            names = [node.module]
        else:
            continue
        if any(n == package or n.startswith(package + ".") for n in names):
            lines.append(node.lineno)
    return min(lines, default=None)


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_gl_backend_is_chosen_before_mujoco(script):
    tree = ast.parse(script.read_text())
    mujoco_line = _first_import(tree, "mujoco")
    ours = _first_import(tree, "rotclone_sim")
    assert mujoco_line is None or (ours is not None and ours < mujoco_line)
