"""The rotclone command line: outputs, and one-line errors with exit status 2."""

from __future__ import annotations

import json

import pytest

from rotclone_sim.cli.main import main


def test_plan_writes_json_and_plot(tmp_path, capsys):
    out, plot = tmp_path / "plan.json", tmp_path / "plan.png"
    assert (
        main(
            [
                "plan",
                "--x",
                "0.3",
                "--y",
                "-0.4",
                "--rotations",
                "4",
                "--out",
                str(out),
                "--plot",
                str(plot),
            ]
        )
        == 0
    )
    doc = json.loads(out.read_text())
    assert doc["target_xy"] == [0.3, -0.4] and len(doc["candidates"]) == 4 * 8
    assert doc["best"] is not None and plot.stat().st_size > 10_000
    assert "<- plan" in capsys.readouterr().out


def test_unreachable_plan_prints_null_best(tmp_path, capsys):
    out = tmp_path / "plan.json"
    assert main(["plan", "--x", "2.0", "--y", "0", "--out", str(out)]) == 0
    assert json.loads(out.read_text())["best"] is None
    assert "best is null" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["plan", "--x", "nan", "--y", "0"], "--x"),
        (["plan", "--x", "0.4", "--y", "0", "--rotations", "0"], "rotations"),
        (["plan", "--x", "0.4", "--y", "0", "--demo", "/nonexistent.csv"], "/nonexistent.csv"),
        (["sweep", "--step", "-1", "--out", "/tmp/never"], "step"),
    ],
)
def test_user_errors_are_one_line_and_exit_2(argv, needle, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert needle in err and len(err.splitlines()) == 1 and "Traceback" not in err


def test_package_exports_resolve():
    import rotclone_sim

    for name in rotclone_sim.__all__:
        assert getattr(rotclone_sim, name) is not None
