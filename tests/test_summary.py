"""Sweep summary and symmetry numbers (the README's Fig. 4 block), recomputed by hand."""

from __future__ import annotations

import math
import statistics

import numpy as np
import pytest

from rotclone_sim.sweep import (
    Cell,
    SweepConfig,
    SymmetryRing,
    read_cells_csv,
    summarize,
    symmetry_rings,
)
from rotclone_sim.sweep.store import write_cells_csv


def _cell(x, y, cost):
    ok = cost is not None
    return Cell(
        x,
        y,
        int(ok),
        cost,
        0.0 if ok else None,
        0 if ok else None,
        0 if ok else None,
        "" if ok else "unreachable",
    )


def test_summary_matches_a_hand_count(tmp_path):
    step = 0.5
    unrotated = [_cell(0, 0, 3.0), _cell(0.5, 0, 2.0), _cell(1, 0, None), _cell(1.5, 0, 4.0)]
    rotated = [_cell(0, 0, 2.5), _cell(0.5, 0, 2.0), _cell(1, 0, 1.0), _cell(1.5, 0, None)]
    write_cells_csv(tmp_path / "a.csv", unrotated)
    write_cells_csv(tmp_path / "b.csv", rotated)
    s = summarize(read_cells_csv(tmp_path / "a.csv"), read_cells_csv(tmp_path / "b.csv"), step)
    # by hand: feasible 3 and 3 cells of 0.25 m^2; both at x = 0 and 0.5
    assert s.area_unrotated == 0.75 and s.area_rotated == 0.75 and s.both == 2
    assert s.rotated_only_cells == 1 and s.unrotated_only_cells == 1
    assert s.mean_unrotated == 2.5 and s.mean_rotated == 2.25
    assert s.median_unrotated == statistics.median([3.0, 2.0])
    assert math.isclose(s.mean_saved, 0.25) and math.isclose(s.mean_saved_rel, 0.1)
    assert s.lines()[0].startswith("feasible area: unrotated 0.7500 m^2, rotated 0.7500 m^2")


def test_cells_csv_round_trip_is_exact(tmp_path):
    cells = [_cell(0.1, -0.2, 2.0 / 3.0), _cell(0.35, 0.0, None)]
    write_cells_csv(tmp_path / "c.csv", cells)
    assert read_cells_csv(tmp_path / "c.csv") == cells


def test_ring_statistics_by_hand():
    ring = SymmetryRing(0.5, np.linspace(0, np.pi, 4), np.array([2.0, np.nan, 2.2, 2.1]))
    assert ring.feasible_fraction == 0.75
    assert math.isclose(ring.spread, 0.2)
    assert math.isclose(ring.relative_spread, 0.2 / 2.1)
    assert "feasible at 75 % of 4 angles" in ring.line()


@pytest.mark.slow
def test_symmetry_rings_equal_the_exhaustive_plan(planner16):
    """Each ring point's best cost is the exhaustive plan's best cost at that point, to the
    1e-6 rad within which candidates tie (``cost_key``: a wrist flip gives the same path
    length to about 1e-10, and the two orders may pick either)."""
    rings = symmetry_rings(SweepConfig(rotations=16), radii=(0.45,), n_angles=6)
    for a, cost in zip(rings[0].angles, rings[0].cost, strict=True):
        plan = planner16.plan((0.45 * np.cos(a), 0.45 * np.sin(a)))
        expected = plan.best.cost if plan.best is not None else np.nan
        np.testing.assert_allclose(cost, expected, rtol=0, atol=1e-6)


def test_symmetry_rings_on_two_workers_are_the_rings_in_this_process():
    """The pool's rows (two spawned workers) give the same rings as the planning in this
    process, to the bit (a grid planner, 4 rotations, one ring of 8 points: 2 tasks)."""
    config = SweepConfig(rotations=4)
    inline = symmetry_rings(config, workers=1, radii=(0.45,), n_angles=8)
    pooled = symmetry_rings(config, workers=2, radii=(0.45,), n_angles=8)
    np.testing.assert_array_equal(pooled[0].cost, inline[0].cost)
    assert np.isfinite(inline[0].cost).any()
