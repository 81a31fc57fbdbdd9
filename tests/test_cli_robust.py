"""The CLI's promise: a bad input prints one line and exits 2, before any work; results
are written whole or not at all; physics runs are reproducible from the recorded seed."""

from __future__ import annotations

import argparse
import importlib
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from rotclone_sim.constants import DEFAULT_DEMO
from rotclone_sim.errors import RenderError
from rotclone_sim.studies.outputs import atomic_path
from rotclone_sim.studies.pickup import write_film
from tests.conftest import HANG_S

cli = importlib.import_module("rotclone_sim.cli.main")  # the package exports main()
REPO = Path(__file__).resolve().parent.parent
READ_ONLY = "/proc/rotclone-test"
"""A folder nobody can create files in, root included (the tests may run as root)."""


def _no_work(*args, **kwargs):
    raise AssertionError("the command started its work before refusing a bad input")


@pytest.fixture
def no_work(monkeypatch):
    """Make planning, sweeps, physics and stills fail the test if they are reached."""
    monkeypatch.setattr("rotclone_sim.planning.planner.Planner.plan", _no_work)
    monkeypatch.setattr("rotclone_sim.studies.sweep.run_sweep", _no_work)
    monkeypatch.setattr("rotclone_sim.studies.regress.run_set", _no_work)
    monkeypatch.setattr("rotclone_sim.show.stills.write_stills", _no_work)


@pytest.fixture
def a_file(tmp_path) -> Path:
    path = tmp_path / "a_file"
    path.write_text("x\n")
    return path


def _one_line_error(capsys, *needles: str) -> str:
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    assert err.startswith("rotclone"), err
    for needle in needles:
        assert needle in err, f"{needle!r} not in {err!r}"
    return err


PLAN = ["plan", "--x", "0.4", "--y", "0"]
OUTPUT_CASES = [
    ("out-read-only", [*PLAN, "--out", f"{READ_ONLY}/plan.json"], ["--out", "cannot write"]),
    ("out-is-folder", [*PLAN, "--out", "{tmp}"], ["--out", "is a folder"]),
    ("out-parent-file", [*PLAN, "--out", "{file}/plan.json"], ["--out", "is a file"]),
    ("plot-parent-file", [*PLAN, "--plot", "{file}/plan.png"], ["--plot", "is a file"]),
    ("plot-read-only", [*PLAN, "--plot", f"{READ_ONLY}/p.png"], ["--plot", "cannot write"]),
    ("plot-suffix", [*PLAN, "--plot", "{tmp}/plan.txt"], ["--plot", "'.txt'"]),
    ("video-suffix", ["pickup", "--video", "{tmp}/out.txt"], ["--video", ".mp4"]),
    ("video-is-folder", ["pickup", "--video", "{tmp}"], ["--video", "'(none)'"]),
    ("video-read-only", ["pickup", "--video", f"{READ_ONLY}/v.mp4"], ["--video", "cannot"]),
    ("pickup-out-folder", ["pickup", "--out", "{tmp}"], ["--out", "is a folder"]),
    ("compare-out-file", ["compare", "--out", "{file}"], ["--out", "is a file; give a folder"]),
    ("demo-out-read-only", ["demo", "--out", READ_ONLY], ["--out", "cannot write"]),
    ("sweep-out-file", ["sweep", "--out", "{file}"], ["--out", "is a file"]),
    ("regress-out-file", ["regress", "--out", "{file}/r"], ["--out", "is a file"]),
    ("stills-out-file", ["stills", "--out", "{file}"], ["--out", "is a file"]),
    (
        "sweep-baseline-missing",
        ["sweep", "--out", "{tmp}/sweep", "--baseline", "/nonexistent"],
        ["--baseline /nonexistent", "cells.csv"],
    ),
    ("width-zero", ["pickup", "--width", "0", "--video", "{tmp}/v.mp4"], ["width", ">= 1"]),
    ("height-negative", ["pickup", "--height", "-3"], ["height", ">= 1"]),
    ("seed-negative", ["pickup", "--seed", "-1"], ["seed", ">= 0"]),
    ("slice-error-negative", ["pickup", "--slice-error", "-0.01"], ["slice_error_m"]),
    ("slice-unknown", ["pickup", "--slice", "crisp"], ["'crisp'", "neither a preset"]),
    ("slice-file-missing", ["demo", "--slice", "{tmp}/none.json"], ["none.json", "cannot read"]),
    ("x-nan", ["plan", "--x", "nan", "--y", "0"], ["--x", "not finite"]),
    ("missing-flag", ["plan", "--x", "0.4"], ["required", "--y"]),
]


@pytest.mark.parametrize(
    ("case", "argv", "needles"), OUTPUT_CASES, ids=[c[0] for c in OUTPUT_CASES]
)
def test_bad_outputs_and_values_refused_before_work(
    case, argv, needles, tmp_path, a_file, no_work, capsys
):
    argv = [a.format(tmp=tmp_path, file=a_file) for a in argv]
    assert cli.main(argv) == 2
    _one_line_error(capsys, *needles)
    assert not (tmp_path / "sweep").exists()  # nothing created on the way


def _copy_demo(tmp_path: Path, sidecar: bool = True) -> Path:
    csv_path = tmp_path / "take.csv"
    shutil.copy(DEFAULT_DEMO, csv_path)
    if sidecar:
        shutil.copy(DEFAULT_DEMO.with_suffix(".json"), csv_path.with_suffix(".json"))
    return csv_path


def _binary(path: Path) -> None:
    path.write_bytes(b"t,joint_1\x00\x89PNG\r\n")


def _latin1(path: Path) -> None:
    path.write_bytes(path.read_bytes().replace(b"t,", "t\xe9,".encode("latin-1"), 1))


def _cut(path: Path) -> None:
    path.write_bytes(path.read_bytes().rstrip(b"\n")[:-3])


def _slice_high(path: Path) -> None:
    sidecar = path.with_suffix(".json")
    meta = json.loads(sidecar.read_text())
    meta["slice_center"][2] = 1.5
    sidecar.write_text(json.dumps(meta))


def _no_sidecar(path: Path) -> None:
    path.with_suffix(".json").unlink()


def _rows(n: int):
    def write(path: Path) -> None:
        """A take of ``n`` short rows: refused before any work past the caps."""
        header = path.read_text().splitlines()[0]
        path.write_text("\n".join([header, *(f"{i}e-2,0,0,0,0,0,0" for i in range(n))]) + "\n")

    return write


def _deep_sidecar(path: Path) -> None:
    path.with_suffix(".json").write_text("[" * 200_000 + "]" * 200_000)


def _long_rate(path: Path) -> None:
    sidecar = path.with_suffix(".json")
    sidecar.write_text(sidecar.read_text().replace("50.00000000000001", "5" * 5000, 1))


DEMO_CASES = [
    ("binary", _binary, ["take.csv", "binary file"]),
    ("not-utf8", _latin1, ["take.csv", "not UTF-8", "0xe9"]),
    ("cut", _cut, ["take.csv", "file ends without a newline", "re-export it"]),
    ("no-sidecar", _no_sidecar, ["take.json", "sidecar of take.csv not found"]),
    ("slice-center-off", _slice_high, ["take.json", "'slice_center'", "1486 mm vertically"]),
    ("10^5+1 rows", _rows(100_001), ["take.csv", "100001 data rows, more than 100000"]),
    ("10^6 rows", _rows(1_000_000), ["take.csv", "more than the 16777216 a demo file may"]),
    ("deep sidecar", _deep_sidecar, ["take.json", "nested 200000 levels deep, more than 64"]),
    ("long rate_hz", _long_rate, ["take.json", "field rate_hz: a number of 5000 characters"]),
]


@pytest.mark.parametrize(("case", "breaker", "needles"), DEMO_CASES, ids=[c[0] for c in DEMO_CASES])
def test_bad_demo_files_are_one_line_naming_the_file(case, breaker, needles, tmp_path, capsys):
    demo = _copy_demo(tmp_path)
    breaker(demo)
    assert cli.main([*PLAN, "--demo", str(demo)]) == 2
    _one_line_error(capsys, *needles)


def test_shipped_demo_copy_is_accepted(tmp_path, capsys):
    assert cli.main([*PLAN, "--rotations", "1", "--demo", str(_copy_demo(tmp_path))]) == 0


def test_atomic_path_replaces_only_on_success(tmp_path):
    target = tmp_path / "result.json"
    target.write_text("old")
    with pytest.raises(RuntimeError), atomic_path(target) as tmp:
        tmp.write_text("half")
        raise RuntimeError
    assert target.read_text() == "old" and os.listdir(tmp_path) == ["result.json"]
    with atomic_path(target) as tmp:
        assert tmp.parent == tmp_path and tmp.suffix == ".json"
        tmp.write_text("new")
    assert target.read_text() == "new" and os.listdir(tmp_path) == ["result.json"]
    mask = os.umask(0)
    os.umask(mask)
    assert target.stat().st_mode & 0o777 == 0o666 & ~mask


def test_empty_video_is_an_error_and_leaves_no_file(tmp_path):
    film = argparse.Namespace(frames=[])
    with pytest.raises(RenderError, match="came out empty"):
        write_film(film, tmp_path / "v.mp4", "caption")
    assert os.listdir(tmp_path) == []


def test_failed_video_keeps_the_result_json(tmp_path, monkeypatch, capsys):
    """The result JSON is written before the video, so a failing video loses nothing."""
    result = argparse.Namespace(
        outcome="held",
        success=True,
        carried_fraction=1.0,
        slice_height_m=0.1,
        slice_to_tip_m=0.01,
        captures=1,
        slips=0,
        tears=0,
        real_time_factor=1.0,
        to_json=lambda: {"success": True},
    )
    pickup_module = importlib.import_module("rotclone_sim.studies.pickup")
    monkeypatch.setattr(pickup_module, "pickup", lambda *a, **k: result)
    out, video = tmp_path / "r.json", tmp_path / "v.mp4"
    argv = ["pickup", "--rotations", "1", "--out", str(out), "--video", str(video)]
    assert cli.main(argv) == 2
    _one_line_error(capsys, "came out empty")
    assert json.loads(out.read_text())["seed"] == 0 and not video.exists()


@pytest.mark.physics
def test_pickup_without_seed_records_seed_0_and_slice_xy(tmp_path, capsys):
    out = tmp_path / "r.json"
    argv = ["pickup", "--rotations", "1", "--slice-error", "0.01", "--out", str(out)]
    assert cli.main(argv) == 0
    doc = json.loads(out.read_text())
    assert doc["seed"] == 0 and doc["slice_error_m"] == 0.01
    dx, dy = (a - b for a, b in zip(doc["slice_xy"], doc["target_xy"], strict=True))
    assert (dx * dx + dy * dy) ** 0.5 == pytest.approx(0.01)
    from rotclone_sim.physics.pickup import perturbed_slice_xy

    assert doc["slice_xy"] == list(perturbed_slice_xy(tuple(doc["target_xy"]), 0, 0.01))


@pytest.mark.physics
def test_compare_records_seed_and_slice_xy(tmp_path, capsys):
    argv = ["compare", "--rotations", "1", "--workers", "1", "--slice-error", "0.01"]
    assert cli.main([*argv, "--seed", "3", "--out", str(tmp_path)]) == 0
    doc = json.loads((tmp_path / "compare.json").read_text())
    assert doc["seed"] == 3 and doc["slice_error_m"] == 0.01
    assert all(len(row["slice_xy"]) == 2 for row in doc["rotations"]) and doc["rotations"]


def _value_flags():
    """(command, flag, action) for every flag of every command that takes a value."""
    parser = cli.build_parser()
    (commands,) = (a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    for name, sub in commands.choices.items():
        for action in sub._actions:
            if action.option_strings and action.nargs != 0:
                yield name, action.option_strings[0], action


def _bad_values(action, a_file: Path) -> list[str]:
    if action.choices is not None:
        return ["bogus", ""]
    if action.type in (None, str) or action.type.__name__ == "path_text":
        return ["", f"{a_file}/under/a_file.mp4"]
    bad = ["nan", "inf", "", "abc"]
    if getattr(action.type, "minimum", None) is not None:
        bad.append("-5")
    return bad


REQUIRED = {"plan": ["--x", "0.4", "--y", "0"], "sweep": ["--out", "{tmp}/sweep"]}
"""Flags a command cannot run without (replaced when the flag under test is one of them)."""


@pytest.mark.slow
def test_every_value_flag_refuses_bad_values_in_one_line(tmp_path, a_file, no_work, capsys):
    flags = list(_value_flags())
    assert {"--out", "--video", "--seed", "--width", "--demo", "--baseline"} <= {
        f for _, f, _ in flags
    }
    for command, flag, action in flags:
        base = REQUIRED.get(command, [])
        pairs = [base[i : i + 2] for i in range(0, len(base), 2)]
        base = [a.format(tmp=tmp_path) for pair in pairs if pair[0] != flag for a in pair]
        for bad in _bad_values(action, a_file):
            argv = [command, *base, flag, bad]
            assert cli.main(argv) == 2, argv
            err = capsys.readouterr().err
            assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, (argv, err)
            assert err.startswith(f"rotclone {command}: error: "), (argv, err)


@pytest.mark.study
@pytest.mark.parametrize(
    "argv",
    [
        ["plan", "--x", "nan", "--y", "0"],
        ["pickup", "--video", "out.txt", "--out", "r.json"],
        ["plan", "--x", "0.4", "--y", "0", "--out", f"{READ_ONLY}/p.json"],
    ],
)
def test_real_command_one_line_exit_2(argv, tmp_path):
    env = dict(os.environ, PYTHONPATH=str(REPO))
    proc = subprocess.run(
        [sys.executable, "-m", "rotclone_sim.cli", *argv],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=HANG_S,
    )
    assert proc.returncode == 2, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and "Traceback" not in proc.stderr
    assert os.listdir(tmp_path) == []  # --out r.json not half-written, nothing else


@pytest.mark.parametrize("seed", [-1, None, 1.5, True])
def test_slice_position_needs_a_seed_that_is_an_integer_from_0(seed):
    from rotclone_sim.errors import ConfigError
    from rotclone_sim.physics.pickup import perturbed_slice_xy

    with pytest.raises(ConfigError, match="seed"):
        perturbed_slice_xy((0.4, 0.1), seed, 0.01)


@pytest.mark.parametrize("command", ["sweep", "compare", "demo"])
@pytest.mark.parametrize("planner", ["grid", "refined"])
def test_tube_settings_with_another_planner_are_refused(
    command, planner, tmp_path, capsys, no_work
):
    """Every planner runs in sweeps and comparisons; --eps/--delta belong to the tube and
    are refused in one line with any other planner, before any work."""
    argv = [command, "--planner", planner, "--eps", "0.002", "--out", str(tmp_path / "o")]
    assert cli.main(argv) == 2
    _one_line_error(capsys, "--eps", "tube")


def test_an_internal_error_keeps_its_traceback(monkeypatch, tmp_path):
    def broken(*args, **kwargs):
        raise RuntimeError("a bug, not a user's error")

    monkeypatch.setattr("rotclone_sim.studies.regress.run_set", broken)
    with pytest.raises(RuntimeError, match="a bug"):
        cli.main(["regress", "--subset", "1", "--workers", "1", "--out", str(tmp_path / "r")])
