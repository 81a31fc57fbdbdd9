"""A real wheel: built, installed without -e into a fresh venv, run from another folder."""

from __future__ import annotations

import json
import os
import site
import subprocess
import sys
import venv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """bin/ of a fresh venv holding the built wheel (dependencies borrowed from this venv
    through a .pth file, so the test needs no network; the package itself only from the
    wheel: this venv's editable install is not visible there)."""
    tmp = tmp_path_factory.mktemp("wheel")
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--quiet",
            "--no-deps",
            "-w",
            str(tmp / "dist"),
            str(ROOT),
        ],
        check=True,
        capture_output=True,
    )
    wheel = next((tmp / "dist").glob("rotclone_sim-*.whl"))
    venv.create(tmp / "venv", with_pip=True)
    py = tmp / "venv" / "bin" / "python"
    target = subprocess.run(
        [str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()
    Path(target, "borrowed_deps.pth").write_text("\n".join(site.getsitepackages()) + "\n")
    subprocess.run(
        [str(py), "-m", "pip", "install", "--quiet", "--no-deps", "--no-index", str(wheel)],
        check=True,
        capture_output=True,
    )
    return tmp / "venv" / "bin"


def _run(bin_dir: Path, cwd: Path, *args: str) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    return subprocess.run(
        [str(bin_dir / "rotclone"), *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )


def test_wheel_package_comes_from_site_packages(installed, tmp_path):
    out = subprocess.run(
        [str(installed / "python"), "-c", "import rotclone_sim.constants as c; print(c.DATA_DIR)"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    assert "site-packages" in out and not out.startswith(str(ROOT))
    assert (Path(out) / "scenes" / "ur5_tomato.xml").is_file()


def test_wheel_plans_sweeps_and_regresses_from_another_folder(installed, tmp_path):
    done = _run(installed, tmp_path, "plan", "--x", "0.45", "--y", "0.10", "--out", "plan.json")
    assert done.returncode == 0, done.stderr
    assert json.loads((tmp_path / "plan.json").read_text())["best"] is not None
    done = _run(
        installed,
        tmp_path,
        "sweep",
        "--xmin",
        "0.3",
        "--xmax",
        "0.5",
        "--ymin",
        "0",
        "--ymax",
        "0.1",
        "--step",
        "0.1",
        "--rotations",
        "2",
        "--workers",
        "1",
        "--no-progress",
        "--out",
        "sweep",
    )
    assert done.returncode == 0, done.stderr
    assert len((tmp_path / "sweep" / "cells.csv").read_text().splitlines()) == 1 + 3 * 2
    manifest = json.loads((tmp_path / "sweep" / "manifest.json").read_text())
    assert manifest["config"]["demo"] == "demos/niryo_tomato_pickup.csv"
    done = _run(installed, tmp_path, "regress", "--subset", "1", "--workers", "1")
    assert done.returncode == 0, done.stderr + done.stdout
    assert "baseline" in done.stdout
