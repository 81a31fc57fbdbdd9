"""The planners benchmark: rows against the planners called directly, resuming, the table
and the nesting count by hand, and the physics part against the regression set."""

from __future__ import annotations

import json

import numpy as np
import pytest

from rotclone_sim.errors import ConfigError
from rotclone_sim.planning import PlannerConfig, PlannerSpec
from rotclone_sim.studies.planners import figures as pp
from rotclone_sim.studies.planners import pickups as pk
from rotclone_sim.studies.planners import plans as ps
from rotclone_sim.studies.planners.study import planners_markdown

GRID, REFINED = PlannerSpec("grid"), PlannerSpec("refined")
NARROW, WIDE = PlannerSpec("tube", 0.0, 0.0), PlannerSpec("tube", 0.002, 0.0)
TINY = ps.StudyConfig(
    map_step=0.5,
    map_extent=0.5,
    series_cells=2,
    rotations=4,
    map_specs=(GRID, REFINED),
    series_specs=(GRID, NARROW, WIDE),
)


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("planners")
    return out, ps.run_plans(TINY, out / "plans", workers=1, progress=False)


@pytest.mark.study
def test_rows_match_the_planners_called_directly(study):
    _, rows = study
    assert [r.job for r in rows] == TINY.jobs()
    assert len(rows) == 9 * 2 + 2 * 3
    for r in rows:
        plan = TINY.spec(r.spec).build(TINY.demo, PlannerConfig(rotations=4)).plan((r.x, r.y))
        assert r.feasible == (plan.best is not None)
        assert r.cost == (None if plan.best is None else plan.best.cost)
        assert r.feasible or r.reason  # an infeasible cell names its furthest failure
        assert r.cpu_s >= 0 and r.wall_s >= 0
    tube = [r for r in rows if r.spec.startswith("tube") and r.feasible]
    assert tube and all(r.graph["layers"] > 0 and r.graph["edges"] >= 0 for r in tube)


@pytest.mark.study
def test_a_killed_study_resumes_with_only_the_missing_jobs(study, tmp_path, monkeypatch):
    out, rows = study
    folder = tmp_path / "plans"
    folder.mkdir()
    (folder / "manifest.json").write_text((out / "plans" / "manifest.json").read_text())
    lines = (out / "plans" / "rows.jsonl").read_text().splitlines()
    (folder / "rows.jsonl").write_text("\n".join(lines[:-3]) + "\n" + lines[-3][:20])
    calls = []
    real = ps.plan_job
    monkeypatch.setattr(ps, "plan_job", lambda c, j: calls.append(j) or real(c, j))
    again = ps.run_plans(TINY, folder, workers=1, progress=False)
    assert calls == [r.job for r in rows[-3:]]
    assert [(r.job, r.cost) for r in again] == [(r.job, r.cost) for r in rows]
    doc = json.loads((folder / "manifest.json").read_text())
    assert len(doc["sessions"]) == 2 and doc["sessions"][-1]["computed"] == 3


@pytest.mark.study
def test_another_config_is_refused(study):
    out, _ = study
    other = ps.StudyConfig(**{**TINY.__dict__, "series_cells": 3})
    with pytest.raises(ConfigError, match="another planners config"):
        ps.run_plans(other, out / "plans", workers=1, progress=False)


def _row(spec, x, cost, part="series"):
    return ps.PlanRow(
        part,
        spec,
        x,
        0.0,
        cost is not None,
        "" if cost else "unreachable",
        cost,
        None if cost is None else 0.0,
        0.1 * x,
        0.1 * x,
        {},
    )


def test_table_by_hand():
    config = ps.StudyConfig(series_specs=(GRID, NARROW, WIDE), map_specs=())
    rows = [
        _row("grid", 1, 3.0),
        _row("grid", 2, 2.0),
        _row("grid", 3, None),
        _row(NARROW.key, 1, 2.5),
        _row(NARROW.key, 2, 1.9),
        _row(NARROW.key, 3, 1.0),
        _row(WIDE.key, 1, 2.6),
        _row(WIDE.key, 2, None),
        _row(WIDE.key, 3, 0.9),
    ]
    table = {line.spec: line for line in ps.study_table(config, rows)}
    # cells feasible for all: x = 1 only (grid fails 3, wide fails 2)
    assert {line.common for line in table.values()} == {1}
    assert table["grid"].feasible == 2 and table["grid"].median_cost == 3.0
    assert table[NARROW.key].gain_vs_grid == pytest.approx(0.5)
    assert table[WIDE.key].gain_vs_grid == pytest.approx(0.4)
    assert table[NARROW.key].cpu_median_s == pytest.approx(0.2)
    assert table["grid"].area_m2 is None
    # nesting: narrow -> wide on the cells narrow holds (x = 1, 2, 3): 2 costs more at
    # x = 1 (by 0.1), lost x = 2; and wide -> narrow is no nesting pair (wider eps)
    cells = [(1, 0.0), (2, 0.0), (3, 0.0)]
    pairs, worse, excess, lost = ps.nesting(config.series_specs, cells, rows)
    assert (pairs, worse, lost) == (3, 1, 1) and excess == pytest.approx(0.1)


@pytest.mark.study
def test_figures_and_markdown_of_the_tiny_study(study, tmp_path):
    _, rows = study
    table = ps.study_table(TINY, rows)
    written = pp.plot_maps(tmp_path, TINY, rows) + pp.plot_eps_series(tmp_path, table)
    written += pp.plot_grid_gap(tmp_path, rows)
    names = {p.name for p in written}
    assert {"map_grid.png", "map_refined.png", "diff_refined.png", "eps_series.png"} <= names
    doc = planners_markdown(TINY, rows, table, [])
    for spec in (*TINY.map_specs, *TINY.series_specs):
        assert f"| {spec.label} |" in doc


def test_rates_with_wilson_intervals_by_hand():
    rows = [
        pk.PlannerPickupRow("grid", i, "firm", 0.0, 0.0, o, 1.0, 2.0 + i, {})
        for i, o in enumerate(["held", "held", "dropped", "unplanned"])
    ]
    (firm, ripe) = pk.planner_rates((GRID,), rows)
    assert (firm.successes, firm.n, firm.unplanned) == (2, 3, 1)
    assert firm.outcomes == {"held": 2, "dropped": 1, "unplanned": 1}
    assert firm.mean_cost == pytest.approx(3.0)  # the planned runs: 2, 3, 4
    assert firm.low < 2 / 3 < firm.high and ripe.n == 0


def test_a_task_plans_each_planner_location_once_for_every_preset(monkeypatch):
    """The physics part's task (both presets of a plan, or any jobs after a resume):
    one plan per (planner, location), each job run on its own plan, rows in job order."""
    planned, ran = [], []

    class Planner:
        def plan(self, xy):
            planned.append(xy)
            return ("plan of", xy)

    monkeypatch.setattr(pk, "cached_planner", lambda spec, demo, rotations: Planner())
    monkeypatch.setattr(pk, "run_plan", lambda plan, job: ran.append((plan, job)) or job)
    jobs = [pk.PickupJob("grid", 0, "firm"), pk.PickupJob("grid", 0, "ripe")]
    jobs += [pk.PickupJob("refined", 0, "firm"), pk.PickupJob("grid", 3, "ripe")]
    rows = pk.run_jobs_planning_once((GRID, REFINED), "demo.csv", 16, jobs)
    assert rows == jobs
    assert planned == [pk.LOCATIONS[0], pk.LOCATIONS[0], pk.LOCATIONS[3]]  # grid 0 once
    assert [plan for plan, _ in ran] == [("plan of", pk.LOCATIONS[i]) for i in (0, 0, 0, 3)]


@pytest.mark.study
def test_the_grid_run_is_the_regression_set_run(tmp_path):
    """The grid's run at location 0 plans and draws exactly as the regression set's run 0."""
    from rotclone_sim.studies.regress import run_case

    (firm, ripe) = pk.run_planner_pickups((GRID,), tmp_path, workers=1, progress=False, locations=1)
    reference = run_case((0, "ripe"))
    assert (ripe.outcome, ripe.carried_fraction) == (
        reference.outcome,
        round(reference.carried_fraction, 4),
    )
    assert ripe.cost == reference.cost and ripe.draw == reference.draw
    assert firm.tomato == "firm" and firm.draw != ripe.draw


def test_cost_curve_meets_the_grid_at_its_rotations_and_refined_below_it(tmp_path):
    xy = (0.45, 0.10)
    curve = ps.cost_curve(TINY, xy, step_deg=30.0)
    grid = GRID.build(TINY.demo, PlannerConfig(rotations=4)).best_per_rotation(xy)
    at = dict(zip(curve["theta_deg"], curve["cost"], strict=True))
    assert sorted(at) == sorted({*range(0, 360, 30), 0.0, 90.0, 180.0, 270.0})
    for s in grid:
        assert at[round(float(np.degrees(s.rotation_rad)), 6)] == s.cost
    # refined never costs more than the grid (the curve at the grid's angles)
    assert curve["refined"]["cost"] <= min(s.cost for s in grid if s.feasible) + 1e-9
    assert pp.plot_cost_curves(tmp_path, [curve], 4) == [tmp_path / "cost_curves.png"]
