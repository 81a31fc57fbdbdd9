"""Each study from Python and from the command line writes the same files, byte for byte
but for the fields that change from run to run (``RUN_TO_RUN``); ``--config study.json``
reruns a study from the config it recorded. Every study here is tiny."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import pytest

from rotclone_sim import studies
from rotclone_sim.cli.main import main
from rotclone_sim.errors import ConfigError
from rotclone_sim.planning.registry import PlannerChoice, PlannerSpec
from rotclone_sim.studies.planners.plans import StudyConfig
from rotclone_sim.studies.record import config_from_json, config_to_json, read_study
from rotclone_sim.sweep import SweepConfig

RUN_TO_RUN = {
    "started",
    "finished",
    "interrupted",
    "wall_s",
    "cpu_s",
    "cells_per_s",
    "per_s",
    "real_time_factor",
    "host",
    "pid",
    "cpu_median_s",
    "cpu_p95_s",
}
"""Fields of JSON, JSON lines and CSV that change from one run to the next (times, the
host); the ``lock`` file holds the writer's pid and is no result."""
TIME_COLUMNS = ("time median [s]", "time p95 [s]")
"""Columns of the Markdown tables that hold times."""


def _strip(doc):
    if isinstance(doc, dict):
        return {k: _strip(v) for k, v in doc.items() if k not in RUN_TO_RUN}
    if isinstance(doc, list):
        return [_strip(v) for v in doc]
    return doc


def _markdown(text: str) -> str:
    """Markdown with the time columns of its tables blanked."""
    out, drop = [], []
    for line in text.splitlines():
        if line.startswith("|"):
            cells = line.split("|")
            if any(c.strip() in TIME_COLUMNS for c in cells):
                drop = [i for i, c in enumerate(cells) if c.strip() in TIME_COLUMNS]
            line = "|".join("" if i in drop else c for i, c in enumerate(cells))
        else:
            drop = []
        out.append(line)
    return "\n".join(out)


def _content(path: Path):
    """A file's content, less its run-to-run fields."""
    if path.suffix == ".json":
        return _strip(json.loads(path.read_text()))
    if path.suffix == ".jsonl":
        return [_strip(json.loads(line)) for line in path.read_text().splitlines()]
    if path.suffix == ".csv":
        return [_strip(row) for row in csv.DictReader(io.StringIO(path.read_text()))]
    if path.suffix == ".md":
        return _markdown(path.read_text())
    return path.read_bytes()


def _assert_same_files(api: Path, cli: Path) -> None:
    names = sorted(p.relative_to(api) for p in api.rglob("*") if p.is_file() and p.name != "lock")
    assert names == sorted(
        p.relative_to(cli) for p in cli.rglob("*") if p.is_file() and p.name != "lock"
    )
    assert Path("study.json") in names or any(n.name == "study.json" for n in names)
    for name in names:
        assert _content(api / name) == _content(cli / name), name


@pytest.mark.study
def test_the_symmetry_test_on_the_sweeps_workers_is_the_one_in_process(tmp_path):
    """``--symmetry`` on two worker processes writes the ``symmetry.csv`` of the inline
    backend (every ring point planned in this process), byte for byte."""
    grid = SweepConfig(rotations=4, xmin=0.4, xmax=0.4, ymin=0.0, ymax=0.0, step=0.1)
    config = studies.SweepStudyConfig(grid, symmetry=True)
    for backend, workers in (("inline", 1), ("process", 2)):
        out = tmp_path / backend
        studies.run_sweep_study(config, out, workers, backend, progress=False)
    pooled = (tmp_path / "process" / "symmetry.csv").read_text()
    assert pooled == (tmp_path / "inline" / "symmetry.csv").read_text()
    assert len(pooled.splitlines()) == 1 + 4 * 72  # header, 4 rings of 72 points


@pytest.mark.study
def test_sweep_from_python_and_from_the_command_line(tmp_path):
    grid = {"xmin": 0.2, "xmax": 0.6, "ymin": -0.2, "ymax": 0.2, "step": 0.2}
    config = studies.SweepStudyConfig(SweepConfig(rotations=4, **grid), symmetry=False)
    studies.run_sweep_study(config, tmp_path / "api", backend="inline", progress=False)
    flags = [f"--{k}={v}" for k, v in grid.items()]
    argv = ["sweep", *flags, "--rotations", "4", "--backend", "inline", "--no-progress"]
    assert main([*argv, "--out", str(tmp_path / "cli")]) == 0
    _assert_same_files(tmp_path / "api", tmp_path / "cli")
    # the record reruns it: into its own folder (all done), and into another one
    assert main(["sweep", "--config", str(tmp_path / "cli" / "study.json")]) == 0
    again = tmp_path / "again"
    argv = ["sweep", "--config", str(tmp_path / "api/study.json"), "--out", str(again)]
    assert main([*argv, "--backend", "inline"]) == 0
    _assert_same_files(tmp_path / "api", again)


@pytest.mark.study
def test_demo_from_python_and_from_the_command_line(tmp_path):
    config = studies.DemoConfig(
        studies.PickupConfig(tomato="ripe", planner=PlannerChoice(rotations=1)),
        studies.FilmConfig(width=64, height=48),
    )
    studies.run_demo(config, tmp_path / "api", workers=1, progress=False)
    argv = ["demo", "--tomato", "ripe", "--rotations", "1", "--width", "64", "--height", "48"]
    assert main([*argv, "--workers", "1", "--no-progress", "--out", str(tmp_path / "cli")]) == 0
    _assert_same_files(tmp_path / "api", tmp_path / "cli")
    assert (tmp_path / "api" / "pickup.mp4").stat().st_size > 1000


@pytest.mark.study
def test_regress_from_python_and_from_the_command_line(tmp_path):
    config = studies.RegressConfig(subset=1, presets=("ripe",))
    studies.run_regress(config, tmp_path / "api", workers=1, progress=False)
    argv = ["regress", "--subset", "1", "--presets", "ripe", "--workers", "1", "--no-progress"]
    assert main([*argv, "--out", str(tmp_path / "cli")]) == 0
    _assert_same_files(tmp_path / "api", tmp_path / "cli")


@pytest.mark.study
def test_robustness_from_python_and_from_the_command_line(tmp_path):
    config = studies.RobustnessConfig(
        factors=("sigma_mm",), presets=("ripe",), per_level=1, quick=True, hold_s=0.5
    )
    studies.run_robustness(config, tmp_path / "api", workers=1, progress=False)
    argv = ["robustness", "--factors", "sigma_mm", "--presets", "ripe", "--per-level", "1"]
    argv += ["--quick", "--hold", "0.5", "--workers", "1", "--no-progress"]
    assert main([*argv, "--out", str(tmp_path / "cli")]) == 0
    _assert_same_files(tmp_path / "api", tmp_path / "cli")


@pytest.mark.study
def test_strategies_from_python_and_from_the_command_line(tmp_path):
    config = studies.StrategiesConfig(trials=1, hold_s=0.2, strategies=("VS",), presets=("ripe",))
    studies.run_strategies(config, tmp_path / "api", workers=1, progress=False)
    argv = ["strategies", "--trials", "1", "--hold", "0.2", "--strategies", "VS"]
    argv += ["--presets", "ripe", "--no-progress", "--out", str(tmp_path / "cli")]
    assert main(argv) == 0
    _assert_same_files(tmp_path / "api", tmp_path / "cli")


TINY_PLANNERS = studies.PlannersConfig(
    StudyConfig(
        map_step=0.5,
        map_extent=0.5,
        series_cells=1,
        rotations=4,
        map_specs=(PlannerSpec("grid"), PlannerSpec("refined")),
        series_specs=(PlannerSpec("grid"), PlannerSpec("tube", 0.0, 0.0)),
    ),
    locations=1,
    physics=False,
    curve_step_deg=30.0,
)


@pytest.mark.study
def test_planners_from_python_and_from_its_record(tmp_path):
    """The planner lists take no flag: the command line runs them from a ``study.json``."""
    studies.run_planners(TINY_PLANNERS, tmp_path / "api", workers=1, progress=False)
    record = tmp_path / "api" / "study.json"
    assert read_study(record, "planners", studies.PlannersConfig) == TINY_PLANNERS
    argv = ["planners", "--config", str(record), "--workers", "1", "--no-progress"]
    assert main([*argv, "--out", str(tmp_path / "cli")]) == 0
    _assert_same_files(tmp_path / "api", tmp_path / "cli")


@pytest.mark.study
def test_a_flag_given_with_config_wins_and_a_wrong_record_is_refused(tmp_path, capsys):
    folder = tmp_path / "p"
    folder.mkdir()
    (folder / "study.json").write_text(
        json.dumps({"study": "planners", "config": config_to_json(TINY_PLANNERS)})
    )
    argv = ["planners", "--config", str(folder / "study.json"), "--series-cells", "0"]
    assert main([*argv, "--workers", "1", "--no-progress"]) == 0
    rerun = read_study(folder / "study.json", "planners", studies.PlannersConfig)
    assert rerun.plans.series_cells == 0 and rerun.plans.map_specs == TINY_PLANNERS.plans.map_specs
    capsys.readouterr()
    assert main(["sweep", "--config", str(folder / "study.json")]) == 2
    err = capsys.readouterr().err
    assert "field study: 'planners', not 'sweep'" in err and len(err.splitlines()) == 1


@pytest.mark.parametrize(
    ("doc", "needle"),
    [
        ({"grid": {"rotations": "16"}}, "grid.rotations: '16'; give a int"),
        ({"grid": {"colour": 1}}, "grid.colour: unknown field"),
        ({"symmetry": 1}, "symmetry: 1; give a bool"),
    ],
)
def test_a_bad_recorded_config_names_the_field(doc, needle):
    with pytest.raises(ConfigError, match=needle):
        config_from_json(studies.SweepStudyConfig, doc, "study.json")
