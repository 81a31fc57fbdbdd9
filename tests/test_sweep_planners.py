"""Sweeps with every planner: a cell of a non-grid planner is its plan's best (checked
against calling the planner directly), the planner is part of the config identity, and the
grid sweep is the one it was."""

from __future__ import annotations

import importlib
import json
import shutil

import numpy as np
import pytest

from rotclone_sim.constants import DEFAULT_DEMO
from rotclone_sim.errors import ConfigError
from rotclone_sim.planning import PlannerConfig, build_planner, selection_key
from rotclone_sim.planning.tube import TubeSettings
from rotclone_sim.show.report import build_report
from rotclone_sim.sweep import SweepConfig, read_cells_csv, run_sweep, symmetry_rings

cli = importlib.import_module("rotclone_sim.cli.main")

ROTATIONS = 4
THREE = dict(xmin=0.3, xmax=0.9, ymin=0.1, ymax=0.1, step=0.3)
"""(0.3, 0.1) and (0.6, 0.1) feasible, (0.9, 0.1) out of reach."""
TWO = dict(THREE, xmin=0.6)
TUBE = TubeSettings(eps_m=0.002, delta_deg=0.0)
GRID_FLAGS = ["--xmin", "0.3", "--xmax", "0.9", "--ymin", "0.1", "--ymax", "0.1", "--step", "0.3"]


def _cli_sweep(out, *flags: str) -> None:
    argv = ["sweep", *GRID_FLAGS, "--rotations", str(ROTATIONS), "--out", str(out)]
    argv += ["--backend", "inline", "--no-progress", *flags]
    assert cli.main(argv) == 0


@pytest.fixture(scope="module")
def folders(tmp_path_factory):
    """The CLI's sweeps of the three cells: grid, then refined against it as baseline, and
    the tube on the two right-hand cells (each tube cell takes seconds)."""
    root = tmp_path_factory.mktemp("planners")
    _cli_sweep(root / "grid")
    _cli_sweep(root / "refined", "--planner", "refined", "--baseline", str(root / "grid"))
    tube = SweepConfig(**TWO, rotations=ROTATIONS, planner="tube", eps_m=0.002, delta_deg=0.0)
    run_sweep(tube, root / "tube", workers=1, backend="inline", progress=False)
    return root


def _direct(name: str, settings=None):
    """The planner built by hand, as ``rotclone plan --planner NAME`` builds it."""
    return build_planner(DEFAULT_DEMO, PlannerConfig(rotations=ROTATIONS), name, settings)


def _grid_reason(xy) -> str:
    """The reason of an infeasible cell straight from the exhaustive grid plan's
    candidates: the one that passed the most checks (then the cheaper, the lower rotation,
    the lower branch)."""
    plan = _direct("grid").plan(xy)
    top = min(
        plan.candidates,
        key=lambda v: (*selection_key(v.reason, v.cost, v.rotation_index), v.start_index),
    )
    return top.reason


def _assert_cells_are_plans(cells, planner) -> None:
    assert cells
    for c in cells:
        plan = planner.plan((c.x, c.y))
        if plan.best is None:
            assert not c.feasible and c.best_cost is None and c.best_rotation_rad is None
            assert c.reason == _grid_reason((c.x, c.y)) != ""
            continue
        assert c.feasible and c.reason == ""
        assert c.best_cost == plan.best.cost
        assert c.best_rotation_rad == plan.best.rotation_rad
        assert c.best_rotation_index == plan.best.rotation_index
        assert c.best_start == plan.best.start_index


def test_refined_cells_are_the_refined_plans(folders):
    cells = read_cells_csv(folders / "refined" / "cells.csv")
    assert len(cells) == 3 and sum(c.feasible for c in cells) == 2
    _assert_cells_are_plans(cells, _direct("refined"))
    # Off the grid: a continuous rotation, not one of 2 pi k / N.
    k = np.array([c.best_rotation_rad for c in cells if c.feasible]) / (2 * np.pi / ROTATIONS)
    assert np.abs(k - np.round(k)).max() > 1e-3


def test_tube_cells_are_the_tube_plans(folders):
    cells = read_cells_csv(folders / "tube" / "cells.csv")
    assert len(cells) == 2 and [c.feasible for c in cells] == [1, 0]
    _assert_cells_are_plans(cells, _direct("tube", TUBE))


def test_one_row_per_cell_and_the_planner_in_the_manifest(folders):
    for name, n in (("refined", 3), ("tube", 2)):
        rows = (folders / name / "rows.jsonl").read_text().splitlines()
        assert len(rows) == n
        config = json.loads((folders / name / "manifest.json").read_text())["config"]
        assert config["planner"] == name
    tube = json.loads((folders / "tube" / "manifest.json").read_text())["config"]
    assert (tube["eps_m"], tube["delta_deg"]) == (0.002, 0.0)
    grid_rows = (folders / "grid" / "rows.jsonl").read_text().splitlines()
    assert len(grid_rows) == 3  # the grid's too: a cell's best (not --every-rotation)


def test_grid_sweep_is_unchanged(folders):
    """The grid's identity holds no planner field, so with ``every_rotation`` its rows'
    config hash is the one it had before sweeps took other planners and stored a cell's
    best alone (``every_rotation`` named only when off); its cells are the exhaustive
    plan's."""
    identity = SweepConfig(**THREE, rotations=ROTATIONS).identity()
    assert not {"planner", "eps_m", "delta_deg"} & set(identity)
    assert identity["every_rotation"] is False
    every = SweepConfig(**THREE, rotations=ROTATIONS, every_rotation=True).identity()
    assert every == {k: v for k, v in identity.items() if k != "every_rotation"}
    manifest = json.loads((folders / "grid" / "manifest.json").read_text())
    assert manifest["config"] == identity
    _assert_cells_are_plans(read_cells_csv(folders / "grid" / "cells.csv"), _direct("grid"))


@pytest.mark.parametrize(
    "config, message",
    [
        (dict(planner="tube", eps_m=0.002, delta_deg=0.0), r"planner: 'refined' there, 'tube'"),
        (dict(), r"planner: 'refined' there, 'grid' now"),
    ],
)
def test_resume_with_another_planner_is_refused(folders, tmp_path, config, message):
    out = tmp_path / "resume"
    shutil.copytree(folders / "refined", out)
    with pytest.raises(ConfigError, match=message):
        run_sweep(SweepConfig(**THREE, rotations=ROTATIONS, **config), out, progress=False)


def test_resume_with_another_tube_or_from_grid_is_refused(folders, tmp_path):
    shutil.copytree(folders / "tube", tmp_path / "tube")
    wider = SweepConfig(**TWO, rotations=ROTATIONS, planner="tube", eps_m=0.004, delta_deg=0.0)
    with pytest.raises(ConfigError, match=r"eps_m: 0.002 there, 0.004 now"):
        run_sweep(wider, tmp_path / "tube", progress=False)
    shutil.copytree(folders / "grid", tmp_path / "grid")
    refined = SweepConfig(**THREE, rotations=ROTATIONS, planner="refined")
    with pytest.raises(ConfigError, match=r"planner: 'grid' there, 'refined' now"):
        run_sweep(refined, tmp_path / "grid", progress=False)


def test_resumed_refined_sweep_computes_nothing(folders, tmp_path):
    out = tmp_path / "again"
    shutil.copytree(folders / "refined", out)
    config = SweepConfig(**THREE, rotations=ROTATIONS, planner="refined")
    result = run_sweep(config, out, backend="inline", progress=False)
    assert result.computed_cells == 0
    assert result.cells == read_cells_csv(folders / "refined" / "cells.csv")


@pytest.mark.parametrize(
    "kwargs, field",
    [
        (dict(eps_m=0.002), "eps_m"),
        (dict(planner="grid", delta_deg=0.0), "delta_deg"),
        (dict(planner="refined", eps_m=0.002), "eps_m"),
        (dict(planner="bogus"), "planner"),
        (dict(planner="tube", eps_m=-0.001), "eps_m"),
        (dict(planner="tube", delta_deg=120.0), "delta_deg"),
    ],
)
def test_planner_settings_that_do_not_apply_are_refused(kwargs, field):
    with pytest.raises(ConfigError, match=rf"^{field}: "):
        SweepConfig(**THREE, **kwargs)


def test_tube_defaults_are_named_in_the_identity():
    config = SweepConfig(**THREE, planner="tube")
    default = TubeSettings()
    assert (config.eps_m, config.delta_deg) == (default.eps_m, default.delta_deg)
    assert config == SweepConfig(**THREE, planner="tube", eps_m=default.eps_m)


def test_summary_figures_and_report_name_the_planner(folders):
    out = folders / "refined"
    summary = (out / "summary.txt").read_text().splitlines()
    assert summary[0].startswith("feasible area: rotated ") and ", refined " in summary[0]
    assert summary[3].startswith("cost saved by refined over rotated: ")
    saved = json.loads((out / "summary.json").read_text())["mean_saved"]
    assert saved >= 0  # refined never costs more than the grid that brackets it
    for name in ("cost_map.png", "reasons.png", "rotation_map.png", "difference_map.png"):
        assert (out / name).stat().st_size > 0
    page = build_report(out)
    assert "refined" in page and "cells</td><td class='num'>3" in page


@pytest.mark.slow
def test_symmetry_rings_of_refined_are_its_plans():
    planner = _direct("refined")
    config = SweepConfig(rotations=ROTATIONS, planner="refined")
    (ring,) = symmetry_rings(config, radii=(0.45,), n_angles=2)
    for a, cost in zip(ring.angles, ring.cost, strict=True):
        plan = planner.plan((0.45 * np.cos(a), 0.45 * np.sin(a)))
        np.testing.assert_equal(cost, plan.best.cost if plan.best is not None else np.nan)
