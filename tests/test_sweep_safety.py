"""Sweeps: the folder lock, per-row config hashes, Ctrl-C, corrupt files and the caps."""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from rotclone_sim.cli.main import main
from rotclone_sim.constants import DEFAULT_DEMO
from rotclone_sim.errors import ConfigError, DemoError
from rotclone_sim.runlock import folder_lock
from rotclone_sim.sweep import SweepConfig, load_rows, run_sweep
from tests.conftest import HANG_S

ROOT = Path(__file__).resolve().parents[1]
SMALL = dict(xmin=-0.6, xmax=0.6, ymin=-0.6, ymax=0.6, step=0.3, rotations=4, every_rotation=True)
BIG = dict(xmin=-0.8, xmax=0.8, ymin=-0.8, ymax=0.8, step=0.1)  # 17 x 17 cells, N = 16
BIG_FLAGS = [f"--{k}={v}" for k, v in BIG.items()]


def _run(out, **kw):
    return run_sweep(
        SweepConfig(**{**SMALL, **kw}), out, workers=1, backend="inline", progress=False
    )


def _cli(out: Path, *flags: str, **kw) -> subprocess.Popen:
    """The real ``rotclone sweep`` command in a subprocess, stderr piped."""
    cmd = [sys.executable, "-m", "rotclone_sim.cli", "sweep", *BIG_FLAGS, "--out", str(out)]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.Popen(
        [*cmd, "--no-progress", *flags], env=env, stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE, text=True, **kw
    )  # fmt: skip


def _wait_for_a_row(proc: subprocess.Popen, rows: Path) -> None:
    """Until the sweep has stored a row; a sweep that dies first fails the test, one that
    hangs is killed after ``HANG_S`` (a hang guard, not a check of its speed)."""
    deadline = time.monotonic() + HANG_S
    while not (rows.exists() and rows.stat().st_size):
        assert proc.poll() is None, proc.stderr.read()
        if time.monotonic() > deadline:
            proc.kill()
            raise AssertionError(f"no row stored in {HANG_S} s")
        time.sleep(0.02)


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    return _run(tmp_path_factory.mktemp("small") / "ref")


@pytest.fixture(scope="module")
def clean_big(tmp_path_factory):
    """cells.csv of an uninterrupted sweep of BIG."""
    out = tmp_path_factory.mktemp("big") / "clean"
    run_sweep(SweepConfig(**BIG), out, workers=2, progress=False)
    return (out / "cells.csv").read_bytes()


def _copy(small, tmp_path) -> Path:
    out = tmp_path / "copy"
    shutil.copytree(small.out_dir, out)
    return out


@contextlib.contextmanager
def _held_elsewhere(out: Path):
    """``folder_lock(out)`` held by another process (its pid) while the block runs."""
    code = "import sys; from rotclone_sim.runlock import folder_lock\n"
    code += "with folder_lock(sys.argv[1]):\n    print('held', flush=True); sys.stdin.read()"
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen(
        [sys.executable, "-c", code, str(out)], env=env, stdin=subprocess.PIPE,
        stdout=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        assert proc.stdout.readline() == "held\n"
        yield proc.pid
    finally:
        proc.communicate("", timeout=HANG_S)


def test_second_writer_is_refused_and_the_lock_released(small, tmp_path):
    out = _copy(small, tmp_path)
    with _held_elsewhere(out) as pid:
        with pytest.raises(ConfigError, match=f"another run \\(pid {pid}\\)"):
            _run(out)
    assert _run(out).computed_cells == 0  # released
    with folder_lock(out), folder_lock(out):  # the writer itself may lock it again
        assert _run(out).computed_cells == 0


@pytest.mark.study
def test_two_sweeps_at_once(clean_big, tmp_path):
    out = tmp_path / "both"
    procs = [_cli(out, "--workers=1") for _ in range(2)]
    results = sorted((p.wait(timeout=HANG_S), p.stderr.read()) for p in procs)
    (ok, _), (refused, err) = results
    assert (ok, refused) == (0, 2)
    assert err.count("\n") == 1 and "another run (pid " in err and "use another --out" in err
    assert (out / "cells.csv").read_bytes() == clean_big


@pytest.mark.study
def test_ctrl_c_stops_keeps_rows_and_resumes(clean_big, tmp_path):
    out = tmp_path / "interrupted"
    proc = _cli(out, "--workers=1")
    rows = out / "rows.jsonl"
    _wait_for_a_row(proc, rows)
    proc.send_signal(signal.SIGINT)
    assert proc.wait(timeout=HANG_S) == 130
    stored = rows.read_text()
    err = proc.stderr.read()
    n = len(stored.splitlines())  # a row a cell: its best
    assert err == (
        f"interrupted: {n} of 289 cells stored in {out}; resume with: rotclone sweep "
        f"--config {out / 'study.json'}\n"
    )
    assert 0 < n < 289
    time.sleep(1)
    assert rows.read_text() == stored  # no task ran on after the exit
    # the command it printed resumes the sweep (its config from study.json, into its folder)
    assert main(["sweep", "--config", str(out / "study.json"), "--no-progress"]) == 0
    assert (out / "cells.csv").read_bytes() == clean_big
    sessions = json.loads((out / "manifest.json").read_text())["sessions"]
    assert sessions[0]["interrupted"] and sessions[0]["computed"] == n
    assert sessions[1]["computed"] == 289 - n


def test_rows_of_another_config_are_refused(small, tmp_path):
    out = _copy(small, tmp_path)
    (out / "manifest.json").unlink()  # the rows alone still tell their config
    with pytest.raises(ConfigError, match=r"rows.jsonl:1: field config: a row of another config"):
        _run(out, rotations=2)
    line = json.loads((out / "rows.jsonl").read_text().splitlines()[0])
    del line["config"]
    with (out / "rows.jsonl").open("a") as f:
        f.write(json.dumps(line) + "\n")
    with pytest.raises(ConfigError, match=r"rows.jsonl:101: field config: .* \(no config hash"):
        _run(out)


@pytest.mark.parametrize(
    "change",
    [
        lambda d: d.pop("ix"),
        lambda d: d.update(feasible="yes"),
        lambda d: d.update(extra=1),
    ],
)
def test_wrong_shaped_row_is_refused(small, tmp_path, change):
    out = _copy(small, tmp_path)
    lines = (out / "rows.jsonl").read_text().splitlines()
    doc = json.loads(lines[5])
    change(doc)
    lines[5] = json.dumps(doc)
    (out / "rows.jsonl").write_text("\n".join(lines) + "\n")
    with pytest.raises(ConfigError, match=r"rows.jsonl:6: not a sweep row .*delete this line"):
        load_rows(out, 4, json.loads(lines[0])["config"])


@pytest.mark.parametrize(
    "text", ["", '{"config": {"rota', "[]", '{"config": {"rotations": "4"}, "sessions": []}']
)
def test_bad_manifest_is_refused(small, tmp_path, text):
    out = _copy(small, tmp_path)
    (out / "manifest.json").write_text(text)
    with pytest.raises(ConfigError, match=r"manifest.json: .*; delete it"):
        _run(out)


def test_bad_demo_leaves_no_manifest_and_an_empty_folder_is_taken_over(small, tmp_path):
    demo = tmp_path / "demo.csv"
    shutil.copy(DEFAULT_DEMO.with_suffix(".json"), demo.with_suffix(".json"))
    demo.write_text("t,x\n")
    with pytest.raises(DemoError):
        _run(tmp_path / "bad", demo=str(demo))
    assert not (tmp_path / "bad").exists()
    shutil.copy(DEFAULT_DEMO, demo)
    assert _run(tmp_path / "bad", demo=str(demo)).cells == small.cells
    # A folder whose manifest names another config but that stores no cell is taken over.
    out = tmp_path / "empty"
    out.mkdir()
    shutil.copy(small.out_dir / "manifest.json", out)
    (out / "rows.jsonl").write_text(
        "".join((small.out_dir / "rows.jsonl").read_text().splitlines(True)[:3])
    )
    assert _run(out, rotations=2).computed_cells == 25
    assert json.loads((out / "manifest.json").read_text())["config"]["rotations"] == 2


@pytest.mark.parametrize("workers", [0, -1, (os.cpu_count() or 1) + 1])
def test_workers_out_of_range_are_refused(small, tmp_path, workers):
    with pytest.raises(ConfigError, match=r"workers: .*give 1\.\."):
        run_sweep(SweepConfig(**SMALL), tmp_path / "w", workers=workers, progress=False)
    assert not (tmp_path / "w").exists()


def test_rotations_are_capped():
    with pytest.raises(ConfigError, match="from 1 to 3600"):
        SweepConfig(**{**SMALL, "rotations": 3601})


@pytest.mark.parametrize(
    "argv",
    [
        ["sweep", "--rotations", "100000", "--out", "unused"],
        ["sweep", "--workers", "0", "--out", "unused"],
        ["regress", "--subset", "0"],
    ],
)
def test_cli_refuses_out_of_range_in_one_line(argv, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "error:" in err
    assert not Path("unused").exists()


def test_caps_are_in_the_help(capsys):
    assert main(["sweep", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "at most 3600" in text and "1 up to this machine's cores" in text
    assert "at most 1000000 cells a sweep" in text
    assert "Ctrl-C" in text and "locked" in text


@pytest.mark.study
def test_sigterm_stops_the_workers_and_resumes(clean_big, tmp_path):
    from test_pool import descendants, none_alive

    out = tmp_path / "terminated"
    proc = _cli(out, "--workers=2")
    rows = out / "rows.jsonl"
    _wait_for_a_row(proc, rows)
    workers = descendants(proc.pid)
    assert workers  # the pool's processes
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=HANG_S) == 143
    assert not (out / "cells.csv").exists()  # stopped, not run to the end
    assert none_alive(workers), "a worker outlived the sweep"
    err = proc.stderr.read()
    assert err.count("\n") == 1 and err.startswith("interrupted: ") and "resume with: " in err
    stored = rows.read_bytes()
    time.sleep(1)
    assert rows.read_bytes() == stored
    assert main(["sweep", "--config", str(out / "study.json"), "--no-progress"]) == 0
    assert (out / "cells.csv").read_bytes() == clean_big


def test_ctrl_c_while_the_figures_draw_prints_the_resume_line(small, tmp_path, monkeypatch, capsys):
    from rotclone_sim.show import plots

    out = _copy(small, tmp_path)
    drawn = plots.plot_reason_map

    def pressed(*args, **kwargs):
        os.kill(os.getpid(), signal.SIGINT)  # Ctrl-C, as the terminal sends it
        return drawn(*args, **kwargs)

    monkeypatch.setattr(plots, "plot_reason_map", pressed)
    flags = [f"--{k}={v}" for k, v in SMALL.items() if k != "every_rotation"]
    argv = ["sweep", *flags, "--every-rotation", "--backend=inline", "--no-progress"]
    argv += ["--out", str(out)]
    assert main(argv) == 130
    err = capsys.readouterr().err
    assert err == (
        f"interrupted: finished work is kept in {out}; resume with: rotclone sweep --config "
        f"{out / 'study.json'}\n"
    )
    monkeypatch.setattr(plots, "plot_reason_map", drawn)
    assert main(["sweep", "--config", str(out / "study.json"), "--no-progress"]) == 0
    assert (out / "reasons.png").is_file()


@pytest.mark.study
def test_ctrl_c_while_the_rings_are_planned_stops_their_workers(tmp_path):
    """A finished sweep resumed with ``--symmetry`` plans only the rings (on two workers,
    the maps drawn beside them; at 64 rotations about 10 s of their work): Ctrl-C once the
    workers have started stops them at once and writes no symmetry file."""
    from test_pool import none_alive, wait_for_workers

    grid = {**SMALL, "rotations": 64, "every_rotation": False}
    out = run_sweep(SweepConfig(**grid), tmp_path / "f", workers=1, backend="inline").out_dir
    cmd = [sys.executable, "-m", "rotclone_sim.cli", "sweep"]
    cmd += [f"--{k}={v}" for k, v in grid.items() if k != "every_rotation"]
    cmd += ["--symmetry", "--workers=2", "--no-progress", "--out", str(out)]
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MUJOCO_GL": "egl"}
    proc = subprocess.Popen(
        cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True
    )
    workers = wait_for_workers(proc, 2)  # and 3 s more: they import and plan
    proc.send_signal(signal.SIGINT)
    assert proc.wait(timeout=HANG_S) == 130  # a hang guard only
    assert proc.stderr.read() == (
        f"interrupted: finished work is kept in {out}; resume with: rotclone sweep --config "
        f"{out / 'study.json'}\n"
    )
    assert none_alive(workers), "a worker outlived the sweep"
    assert not (out / "symmetry.csv").exists()


def test_a_sweep_over_the_cell_cap_is_refused_before_any_work(tmp_path, capsys, monkeypatch):
    from rotclone_sim.sweep import SweepConfig

    def listed(self):
        raise AssertionError("the cells were listed before the cap was checked")

    monkeypatch.setattr(SweepConfig, "cells", listed)
    assert main(["sweep", "--step", "1e-6", "--out", str(tmp_path / "fine")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "step: 1e-06 m gives 2000001 x 2000001" in err, err
    assert "more than 1000000; give a coarser --step or smaller bounds" in err
    assert not (tmp_path / "fine").exists()
