"""Rotation independence by construction: the pickup's outcome does not depend on which
feasible rotation of the clone runs (success rates agree within their 95 % Wilson
intervals). Quick: one cell, three rotations; slow: every feasible rotation of six spread
cells, both presets (the README's table)."""

from __future__ import annotations

import pytest

from rotclone_sim.studies.rotations import (
    intervals_agree,
    rotation_rates,
    rotation_table_markdown,
    run_rotation_set,
)
from tests.test_pickup import SPREAD

pytestmark = pytest.mark.physics


def test_three_rotations_of_one_cell_all_hold(planner16, tmp_path):
    path = tmp_path / "rows.jsonl"
    rows = run_rotation_set(
        planner16, [SPREAD[0]], ["firm"], path=path, rotation_indices=[0, 5, 10]
    )
    assert [r["rotation_index"] for r in rows] == [0, 5, 10]
    assert all(r["outcome"] == "held" for r in rows), rows
    assert intervals_agree(rotation_rates(rows, "rotation"))
    table = rotation_table_markdown(rows).splitlines()
    assert len(table) == 3 and "3/3" in table[2]
    # a restart reads the rows back instead of running them again
    assert (
        run_rotation_set(planner16, [SPREAD[0]], ["firm"], path=path, rotation_indices=[0, 5, 10])
        == rows
    )


@pytest.mark.slow
def test_every_feasible_rotation_of_six_cells_agrees(planner16):
    rows = run_rotation_set(planner16, SPREAD[:6], ["firm", "ripe"], workers=2)
    assert len({(tuple(r["xy"]), r["rotation_index"]) for r in rows}) >= 6 * 8
    assert not [r for r in rows if r["outcome"] == "unstable"]
    for by in ("cell", "rotation"):
        assert intervals_agree(rotation_rates(rows, by)), rotation_table_markdown(rows)
