"""Sweeps: resume, config mismatch, backends, and what rotation may and may not do."""

from __future__ import annotations

import json
import shutil

import pytest

from rotclone_sim.errors import ConfigError
from rotclone_sim.provenance import config_hash
from rotclone_sim.sweep import SweepConfig, load_rows, read_cells_csv, run_sweep

SMALL = dict(xmin=-0.6, xmax=0.6, ymin=-0.6, ymax=0.6, step=0.3, every_rotation=True)  # 5 x 5


def _sweep(tmp_path, name, backend="inline", workers=1, **kw):
    config = SweepConfig(**{**SMALL, "rotations": 4, **kw})
    return run_sweep(
        config, tmp_path / name, workers=workers, backend=backend, cells_per_task=3, progress=False
    )


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    return _sweep(tmp_path_factory.mktemp("ref"), "ref")


def test_outputs(reference):
    out = reference.out_dir
    cells = read_cells_csv(out / "cells.csv")
    assert len(cells) == 25 and cells == reference.cells
    assert len((out / "rows.jsonl").read_text().splitlines()) == 25 * 4
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["config"]["rotations"] == 4
    for key in ("python", "mujoco", "numpy", "mink", "rotclone_sim", "git_sha", "cpu"):
        assert key in manifest["sessions"][-1]["environment"]
    assert manifest["finished"] and manifest["wall_s"] > 0
    session = manifest["sessions"][-1]
    assert session["started"] and session["finished"] and session["computed"] == 25
    assert any(c.feasible for c in cells) and not all(c.feasible for c in cells)


def test_a_cells_best_alone_gives_the_same_cells(reference, tmp_path):
    """The default sweep stores a row a cell, its best (``Planner.cheapest``): the cells
    are those of every rotation's rows (``every_rotation``, the reference), and a folder
    of every rotation's rows is not resumed as one of cells' bests."""
    best = _sweep(tmp_path, "best", every_rotation=False)
    assert best.cells == reference.cells
    rows = (best.out_dir / "rows.jsonl").read_text().splitlines()
    assert len(rows) == 25
    out = tmp_path / "every"
    shutil.copytree(reference.out_dir, out)
    with pytest.raises(ConfigError, match="every_rotation"):
        run_sweep(SweepConfig(**{**SMALL, "every_rotation": False, "rotations": 4}), out,
                  backend="inline", progress=False)  # fmt: skip


def test_every_rotation_is_a_grid_setting():
    with pytest.raises(ConfigError, match="every_rotation: planner 'refined'"):
        SweepConfig(**SMALL, planner="refined")


def test_killed_sweep_resumes_without_losing_rows(reference, tmp_path):
    out = tmp_path / "killed"
    shutil.copytree(reference.out_dir, out)
    lines = (out / "rows.jsonl").read_text().splitlines()
    # A kill: 41 complete rows (10 cells and 1 of 4 rotations of the next), a torn line.
    (out / "rows.jsonl").write_text("\n".join(lines[:41]) + "\n" + lines[41][:17])
    (out / "cells.csv").unlink()
    assert len(load_rows(out, 4, config_hash(SweepConfig(**SMALL, rotations=4).identity()))) == 40
    resumed = run_sweep(
        SweepConfig(**SMALL, rotations=4),
        out,
        workers=1,
        backend="inline",
        cells_per_task=3,
        progress=False,
    )
    assert resumed.computed_cells == 15
    assert resumed.cells == reference.cells
    # Never rewritten: the 41 complete rows stay as they were (the torn line cut off), the
    # resumed cells follow; the cell stored in part is stored again whole, read once.
    text = (out / "rows.jsonl").read_text()
    assert text.startswith("\n".join(lines[:41]) + "\n")
    rows = [json.loads(x) for x in text.splitlines()]
    assert len(rows) == 101 and len({(r["ix"], r["iy"], r["rotation_index"]) for r in rows}) == 100
    sessions = json.loads((out / "manifest.json").read_text())["sessions"]
    assert [s["computed"] for s in sessions] == [25, 15]


def test_folder_of_another_config_is_refused(reference, tmp_path):
    out = tmp_path / "other"
    shutil.copytree(reference.out_dir, out)
    with pytest.raises(ConfigError, match="another sweep config .field rotations: 4 there, 8 now"):
        run_sweep(SweepConfig(**SMALL, rotations=8), out, backend="inline", progress=False)


@pytest.mark.slow
def test_process_pool_equals_inline(reference, tmp_path):
    result = _sweep(tmp_path, "pool", backend="process", workers=2)
    assert result.cells == reference.cells


@pytest.mark.slow
def test_ray_equals_process_pool(reference, tmp_path):
    pytest.importorskip("ray")
    result = _sweep(tmp_path, "ray", backend="ray", workers=2)
    assert result.cells == reference.cells


def test_rotation_never_lowers_feasible_area_nor_raises_cost(reference, tmp_path):
    unrotated = {(c.x, c.y): c for c in _sweep(tmp_path, "n1", rotations=1).cells}
    for c in reference.cells:
        u = unrotated[(c.x, c.y)]
        if u.feasible:
            assert c.feasible and c.best_cost <= u.best_cost + 1e-12


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(step=0),
        dict(step=float("nan")),
        dict(xmax=-2),
        dict(rotations=0),
        dict(demo="/nonexistent.csv"),
    ],
)
def test_bad_config_is_refused(kwargs):
    with pytest.raises(ConfigError):
        SweepConfig(**{**SMALL, **kwargs})
