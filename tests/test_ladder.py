"""The layered DP against brute force, and the tube and freeyaw planners' guarantees."""

from __future__ import annotations

import dataclasses
import itertools
import json
import math
import shutil

import numpy as np
import pytest

from rotclone_sim.constants import SLICE_THICKNESS
from rotclone_sim.motion.trajectory import TaskTrajectory
from rotclone_sim.planning import PLANNERS, PlannerConfig
from rotclone_sim.planning.freeyaw import FreeYawPlanner, FreeYawSettings
from rotclone_sim.planning.ladder import LadderGraph, LadderSolver, Obstruction, PathMeasure
from rotclone_sim.planning.refined import RefinedPlanner
from rotclone_sim.planning.tube import TubePlanner, TubeSettings
from rotclone_sim.planning.tube_offsets import offset_poses, star_lattice, tilt_axes
from tests.conftest import PICKUP_DEMO

CELLS = [(0.45, 0.10), (0.0, 0.55), (2.0, 0.0)]
CONFIG = PlannerConfig(rotations=4)
WIDE = np.full(6, 2 * np.pi)


def _wrap(x):
    return x - 2 * np.pi * np.floor((x + np.pi) / (2 * np.pi))


def _random_graph(seed: int, L=3, S=3, invalid=0.2) -> LadderGraph:
    rng = np.random.default_rng(seed)
    angles = _wrap(rng.uniform(-0.6, 0.6, (1, S, 8, 6)) + rng.uniform(-0.4, 0.4, (L, S, 8, 6)))
    angles[:, :, :, 0] = _wrap(angles[:, :, :, 0] + 3.0)  # joint 1 near +-pi: 2 pi steps
    valid = rng.random((L, S, 8)) > invalid
    pairs = np.array(list(itertools.product(range(S), range(S))))
    return LadderGraph(
        np.where(valid[..., None], angles, np.nan), valid, pairs, np.full((L - 1, 6), 0.5)
    )


def _measured(g: LadderGraph, samples, b, d) -> float:
    """A path's cost in the graph's measure, computed here: the sum of its steps' norms
    (Euclidean, or the weighted largest joint step) or the largest of its nodes' costs."""
    m = g.measure
    if m.aggregate == 1:
        return max(m.node_cost[i, s, b] for i, s in enumerate(samples))
    if m.step_norm == 1:
        return float((np.abs(d) * m.step_weights).max(axis=1).sum())
    return float(np.linalg.norm(d, axis=1).sum())


def _brute(g: LadderGraph, lower, upper):
    """Every path enumerated: (cost, samples, branch) of the cheapest inside the limits."""
    L, S = g.valid.shape[:2]
    best = (math.inf, None, None)
    for b in range(8):
        for samples in itertools.product(range(S), repeat=L):
            if not all(g.valid[i, s, b] for i, s in enumerate(samples)):
                continue
            a = g.angles[np.arange(L), list(samples), b]
            d = _wrap(np.diff(a, axis=0))
            if (np.abs(d) > g.step_max).any():
                continue
            q = a[0] + np.concatenate([np.zeros((1, 6)), np.cumsum(d, axis=0)])
            k = np.arange(-2, 3) * 2 * np.pi
            fits = (
                (q.min(0)[:, None] + k >= lower[:, None])
                & (q.max(0)[:, None] + k <= upper[:, None])
            ).any(1)
            cost = _measured(g, samples, b, d)
            if fits.all() and cost < best[0] - 1e-12:
                best = (cost, samples, b)
    return best


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize(
    "limits", [WIDE, np.array([3.3, 2 * np.pi, np.pi, 2 * np.pi, 2 * np.pi, 2 * np.pi])]
)
def test_dp_equals_brute_force(seed, limits):
    g = _random_graph(seed)
    cost, samples, b = _brute(g, -limits, limits)
    path = LadderSolver(g, -limits, limits).solve()
    if samples is None:
        assert path is None
        return
    assert path.cost == pytest.approx(cost, abs=1e-9)
    assert (path.q >= -limits - 1e-12).all() and (path.q <= limits + 1e-12).all()
    assert np.linalg.norm(np.diff(path.q, axis=0), axis=1).sum() == pytest.approx(cost)


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("kind", ["duration", "maximum"])
def test_dp_minimises_every_kind_of_cost_as_brute_force(seed, kind):
    """Min-sum of the weighted largest joint step (``duration``) and min-max of node costs
    (``gravity_torque``) against every path enumerated."""
    g = _random_graph(seed)
    rng = np.random.default_rng(100 + seed)
    if kind == "duration":
        measure = PathMeasure(0, 1, 1 / rng.uniform(1, 4, 6))
    else:
        measure = PathMeasure(aggregate=1, node_cost=rng.uniform(0, 1, g.valid.shape))
    g = dataclasses.replace(g, measure=measure)
    cost, samples, b = _brute(g, -WIDE, WIDE)
    path = LadderSolver(g, -WIDE, WIDE).solve()
    assert (path is None) == (samples is None)
    if path is not None:
        assert path.cost == pytest.approx(cost, abs=1e-9)
        d = _wrap(
            np.diff(g.angles[np.arange(len(path.samples)), path.samples, path.branch], axis=0)
        )
        assert _measured(g, path.samples, path.branch, d) == pytest.approx(cost, abs=1e-9)


def test_forbidden_node_is_avoided():
    g = _random_graph(1, invalid=0.0)
    solver = LadderSolver(g, -WIDE, WIDE)
    first = solver.solve()
    solver.forbid_node_at(1, first.samples[1], first.branch)
    second = solver.solve()
    assert second.cost >= first.cost
    assert (second.samples[1], second.branch) != (first.samples[1], first.branch)


class _RedoNothing(LadderSolver):
    """Negative control: a solver that never redoes a layer after a forbid."""

    def _changed(self, relaxation):
        pass


def _lazy_solves(solver_cls, g, limits, seed):
    """Solve, forbid a random node or edge of the winner, solve again, ...: each winner
    (cost, samples, branch, q), with the same solves by a fresh solver given the same
    forbids (its first solve runs every layer)."""
    rng = np.random.default_rng(seed)
    solver, done, out = solver_cls(g, -limits, limits), [], []
    for _ in range(12):
        path = solver.solve()
        fresh = LadderSolver(g, -limits, limits)
        for forbidden in done:
            fresh.forbid(*forbidden)
        out.append((path, fresh.solve()))
        if path is None:
            break
        obstruction = Obstruction(int(rng.integers(0, len(path.samples) - 1)), rng.random() < 0.5)
        done.append((path, obstruction))
        solver.forbid(path, obstruction)
    return out


def _same(a, b) -> bool:
    if a is None or b is None:
        return a is b
    return (a.cost, a.branch) == (b.cost, b.branch) and (
        np.array_equal(a.samples, b.samples) and np.array_equal(a.q, b.q)
    )


@pytest.mark.parametrize("seed", range(6))
def test_a_solve_after_forbidding_redoes_only_later_layers_to_the_same_bits(seed):
    """The solver keeps its DP tables and redoes only the layers a forbid changes: every
    winner equals, bit for bit, a fresh solver's with the same forbids, also when the
    winner needs the 2 pi variants (joint 1's limits at 3.3 rad)."""
    g = _random_graph(seed, L=5, S=6, invalid=0.0)
    for limits in (WIDE, np.array([3.3, 2 * np.pi, np.pi, 2 * np.pi, 2 * np.pi, 2 * np.pi])):
        pairs = _lazy_solves(LadderSolver, g, limits, seed)
        assert len(pairs) >= 4 and all(_same(kept, fresh) for kept, fresh in pairs)


def test_a_solver_that_redoes_nothing_after_a_forbid_fails_the_test_above():
    stale = [
        not _same(kept, fresh)
        for seed in range(6)
        for kept, fresh in _lazy_solves(_RedoNothing, _random_graph(seed, 5, 6, 0.0), WIDE, seed)
    ]
    assert any(stale)


def test_lattice_nests():
    small, big = star_lattice(0.004, 5.0), star_lattice(0.01, 10.0)
    assert {tuple(r) for r in small} <= {tuple(r) for r in big}
    assert len(star_lattice(0, 0)) == 1 and len(big) == 1 + 30 + 16


def test_offset_poses_turn_the_fork_axis_by_the_tilt_and_take_given_axes():
    """A tilt (a1, a2) turns the tip's z by |(a1, a2)| rad and keeps it perpendicular to
    the axis a1 e1 + a2 e2; the position moves by (dx, dy, dz); axes computed once (the
    polish's batch of six perturbed paths) give the same poses, bit for bit."""
    rng = np.random.default_rng(3)
    T = np.tile(np.eye(4), (7, 1, 1))
    T[:, :3, :3] = np.linalg.qr(rng.normal(size=(7, 3, 3)))[0]
    T[:, :3, :3] *= np.sign(np.linalg.det(T[:, :3, :3]))[:, None, None]
    T[:, :3, 3] = rng.normal(size=(7, 3))
    x = rng.uniform(-0.3, 0.3, (6, 7, 5))
    moved = offset_poses(T, x)
    np.testing.assert_array_equal(moved, offset_poses(T, x, tilt_axes(T)))
    z0, z1 = T[:, :3, 2], moved[..., :3, 2]
    angle = np.arccos(np.clip((z0 * z1).sum(-1), -1, 1))
    np.testing.assert_allclose(angle, np.linalg.norm(x[..., 3:], axis=-1), atol=1e-12)
    axis = np.einsum("...k,...kj->...j", x[..., 3:], tilt_axes(T))
    np.testing.assert_allclose((axis * z1).sum(-1), 0, atol=1e-12)
    np.testing.assert_allclose(moved[..., :3, 3] - T[:, :3, 3], x[..., :3], atol=1e-15)


def test_registered():
    assert PLANNERS["tube"] is TubePlanner and PLANNERS["freeyaw"] is FreeYawPlanner


@pytest.fixture(scope="module")
def refined(pickup_trajectory):
    return RefinedPlanner(pickup_trajectory, CONFIG)


def _strip(doc):
    return {k: doc[k] for k in ("candidates", "best", "target_xy", "path") if k in doc}


@pytest.mark.slow
def test_tube_at_zero_equals_refined(pickup_trajectory, refined):
    tube = TubePlanner(pickup_trajectory, CONFIG, TubeSettings(eps_m=0, delta_deg=0))
    for xy in CELLS:
        a, b = refined.plan(xy).to_json(), tube.plan(xy).to_json()
        b["best"] and b["best"].pop("offsets")
        assert _strip(a) == _strip(b)


@pytest.mark.slow
def test_wider_tube_never_costs_more(pickup_trajectory):
    costs = []
    for eps, delta in [(0.0, 0.0), (0.004, 5.0), (0.01, 10.0)]:
        tube = TubePlanner(pickup_trajectory, CONFIG, TubeSettings(eps, delta, polish=False))
        costs.append([tube.plan(xy).best for xy in CELLS[:2]])
    for narrow, wide in itertools.pairwise(costs):
        for n, w in zip(narrow, wide, strict=True):
            assert n is None or (w is not None and w.cost <= n.cost + 1e-9)


@pytest.mark.slow
def test_tube_plan_is_checked_and_inside_the_tube(pickup_trajectory):
    tube = TubePlanner(pickup_trajectory, CONFIG, TubeSettings(0.01, 10.0))
    plan = tube.plan(CELLS[0])
    eps, delta = tube.tube_radii()
    assert plan.best.feasible and plan.best.cost <= plan.refined_best_cost
    assert (np.linalg.norm(plan.offsets[:, :3], axis=1) <= eps + 1e-9).all()
    assert (np.linalg.norm(plan.offsets[:, 3:], axis=1) <= delta + 1e-9).all()
    doc = json.loads(json.dumps(plan.to_json()))
    assert doc["planner"] == "tube" and doc["settings"]["tube"]["eps_m"] == 0.01
    assert doc["settings"]["tube"]["radii_from"] == "phases"  # the shipped demo has them
    assert doc["graph"]["layers"] == len(tube.waypoints.t) and doc["graph"]["edges"] > 0
    assert len(doc["path"]["q"]) == len(tube.trajectory.t)
    assert tube.plan(CELLS[0]).to_json() == plan.to_json()  # deterministic


def _z_rule(tube: TubePlanner) -> tuple[np.ndarray, np.ndarray]:
    """The fallback radii, computed here: at or below the slice top min(eps, pierce_eps_m),
    no tilt from the first such waypoint on."""
    z = tube.waypoints.T_slice_tip[:, 2, 3]
    low = z <= SLICE_THICKNESS / 2
    settings = tube.settings
    eps = np.where(low, min(settings.eps_m, settings.pierce_eps_m), settings.eps_m)
    later = np.arange(len(z)) >= np.flatnonzero(low)[0]
    return eps, np.where(later, 0.0, math.radians(settings.delta_deg))


def test_tube_radii_from_the_shipped_phases(pickup_trajectory):
    """The shipped pickup's phases: the executed path (offsets interpolated in time) stays
    within 2 mm and no tilt in the pierce and the tilt, no tilt in the lift; the tube is
    never wider than the z rule's, and it is eps, delta at the start of the approach."""
    phases = pickup_trajectory.phases
    assert phases is not None and phases.names == ("approach", "pierce", "tilt", "lift")
    tube = TubePlanner(pickup_trajectory, CONFIG, TubeSettings(0.01, 10.0))
    eps, delta = tube.tube_radii()
    t, tw = pickup_trajectory.t, tube.waypoints.t
    name = np.array(phases.names)[phases.index(t)]
    dense_eps, dense_delta = np.interp(t, tw, eps), np.interp(t, tw, delta)
    assert (dense_eps[(name == "pierce") | (name == "tilt")] <= 0.002 + 1e-12).all()
    assert (dense_delta[name != "approach"] == 0).all()
    z_eps, z_delta = _z_rule(tube)
    assert (eps <= z_eps).all() and (delta <= z_delta).all()
    assert eps[0] == 0.01 and delta[0] == pytest.approx(math.radians(10.0))
    assert (eps[tw > 6.0] == 0.01).all()  # the peel 3 cm up, the lift: eps


def test_without_phases_the_z_rule_stands_in(pickup_trajectory, tmp_path):
    """An older or user file without phases: the radii follow the z rule."""
    csv = tmp_path / "take.csv"
    shutil.copy(PICKUP_DEMO, csv)
    meta = json.loads(PICKUP_DEMO.with_suffix(".json").read_text())
    del meta["phases"]
    csv.with_suffix(".json").write_text(json.dumps(meta))
    trajectory = TaskTrajectory.from_file(csv)
    assert trajectory.phases is None
    tube = TubePlanner(trajectory, CONFIG, TubeSettings(0.01, 10.0))
    for got, want in zip(tube.tube_radii(), _z_rule(tube), strict=True):
        np.testing.assert_array_equal(got, want)
    assert tube.tube_radii()[0].min() == 0.002


@pytest.mark.slow
def test_a_phase_capped_at_zero_keeps_the_demo_there(tmp_path):
    """A custom file narrowing a middle phase (1.0 s to 2.0 s) to 0: the tube's offsets are
    zero at its waypoints and on the executed path through it, not elsewhere."""
    csv = tmp_path / "take.csv"
    shutil.copy(PICKUP_DEMO, csv)
    meta = json.loads(PICKUP_DEMO.with_suffix(".json").read_text())
    meta["phases"] = [
        {"name": "before", "until_s": 1.0},
        {"name": "held", "until_s": 2.0, "max_eps_m": 0, "max_delta_deg": 0},
        {"name": "after", "until_s": 9.2},
    ]
    csv.with_suffix(".json").write_text(json.dumps(meta))
    trajectory = TaskTrajectory.from_file(csv)
    tube = TubePlanner(trajectory, CONFIG, TubeSettings(0.002, 2.5))
    plan = tube.plan(CELLS[0])
    assert plan.best.feasible and plan.best.cost < plan.refined_best_cost
    eps, delta = tube.tube_radii()
    held = (eps == 0) & (delta == 0)
    tw = tube.waypoints.t
    assert held[(tw > 1.0) & (tw <= 2.0)].all()
    assert (plan.offsets[held] == 0).all() and np.abs(plan.offsets).max() > 0
    dense = tube.dense_offsets(plan.offsets)
    assert (dense[(trajectory.t > 1.0) & (trajectory.t <= 2.0)] == 0).all()


@pytest.fixture(scope="module")
def freeyaw(pickup_trajectory):
    return FreeYawPlanner(pickup_trajectory, CONFIG)


@pytest.mark.slow
def test_freeyaw_never_costs_more_than_grid(freeyaw):
    for xy in CELLS:
        plan = freeyaw.plan(xy)
        if plan.grid_best_cost is not None:
            assert plan.best.cost <= plan.grid_best_cost
        doc = plan.to_json()
        assert doc["planner"] == "freeyaw" and doc["settings"]["max_change_deg"] == 5.0


def test_freeyaw_without_yaw_change_is_the_best_constant_yaw(pickup_trajectory):
    planner = FreeYawPlanner(
        pickup_trajectory, CONFIG, FreeYawSettings(step_deg=15, max_change_deg=0)
    )
    xy = CELLS[1]
    brute = min(v.cost for v in planner.evaluate_thetas(xy, planner.yaws, True) if v.feasible)
    plan = planner.plan(xy)
    assert plan.best.cost == pytest.approx(brute, abs=1e-9)
    assert np.ptp(plan.yaws) == 0


@pytest.mark.parametrize("name", ["grid", "refined"])
def test_every_plan_json_names_its_planner_settings_and_path(pickup_trajectory, name):
    plan = PLANNERS[name](pickup_trajectory, CONFIG).plan(CELLS[0])
    doc = plan.to_json()
    assert doc["planner"] == name and doc["config"]["rotations"] == 4 and "settings" in doc
    assert len(doc["path"]["t"]) == len(doc["path"]["q"]) == len(pickup_trajectory.t)


@pytest.mark.slow
def test_freeyaw_reports_the_circularly_nearest_grid_rotation(freeyaw):
    plan = freeyaw.plan((0.3, 0.1))
    theta = np.degrees(plan.best.rotation_rad)
    apart = np.abs(np.degrees(freeyaw.thetas) - theta)
    nearest = int(np.argmin(np.minimum(apart, 360 - apart)))
    assert plan.best.rotation_index == nearest
