"""The layered DP against brute force, and the tube and freeyaw planners' guarantees."""

from __future__ import annotations

import itertools
import json
import math

import numpy as np
import pytest

from rotclone_sim.planning import PLANNERS, PlannerConfig
from rotclone_sim.planning.freeyaw import FreeYawPlanner, FreeYawSettings
from rotclone_sim.planning.ladder import LadderGraph, LadderSolver
from rotclone_sim.planning.refined import RefinedPlanner
from rotclone_sim.planning.tube import TubePlanner, TubeSettings, star_lattice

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
            cost = np.linalg.norm(d, axis=1).sum()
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


def test_forbidden_node_is_avoided():
    g = _random_graph(1, invalid=0.0)
    solver = LadderSolver(g, -WIDE, WIDE)
    first = solver.solve()
    solver.forbid_node[1, first.samples[1], first.branch] = True
    second = solver.solve()
    assert second.cost >= first.cost
    assert (second.samples[1], second.branch) != (first.samples[1], first.branch)


def test_lattice_nests():
    small, big = star_lattice(0.004, 5.0), star_lattice(0.01, 10.0)
    assert {tuple(r) for r in small} <= {tuple(r) for r in big}
    assert len(star_lattice(0, 0)) == 1 and len(big) == 1 + 30 + 16


def test_registered():
    assert PLANNERS["tube"] is TubePlanner and PLANNERS["freeyaw"] is FreeYawPlanner


@pytest.fixture(scope="module")
def refined(pickup_trajectory):
    return RefinedPlanner(pickup_trajectory, CONFIG)


def _strip(doc):
    return {k: doc[k] for k in ("candidates", "best", "target_xy", "path") if k in doc}


def test_tube_at_zero_equals_refined(pickup_trajectory, refined):
    tube = TubePlanner(pickup_trajectory, CONFIG, tube=TubeSettings(eps_m=0, delta_deg=0))
    for xy in CELLS:
        a, b = refined.plan(xy).to_json(), tube.plan(xy).to_json()
        b["best"] and b["best"].pop("offsets")
        assert _strip(a) == _strip(b)


def test_wider_tube_never_costs_more(pickup_trajectory):
    costs = []
    for eps, delta in [(0.0, 0.0), (0.004, 5.0), (0.01, 10.0)]:
        tube = TubePlanner(pickup_trajectory, CONFIG, tube=TubeSettings(eps, delta, polish=False))
        costs.append([tube.plan(xy).best for xy in CELLS[:2]])
    for narrow, wide in itertools.pairwise(costs):
        for n, w in zip(narrow, wide, strict=True):
            assert n is None or (w is not None and w.cost <= n.cost + 1e-9)


def test_tube_plan_is_checked_and_inside_the_tube(pickup_trajectory):
    tube = TubePlanner(pickup_trajectory, CONFIG, tube=TubeSettings(0.01, 10.0))
    plan = tube.plan(CELLS[0])
    eps, delta = tube.tube_radii()
    assert plan.best.feasible and plan.best.cost <= plan.refined_best_cost
    assert (np.linalg.norm(plan.offsets[:, :3], axis=1) <= eps + 1e-9).all()
    assert (np.linalg.norm(plan.offsets[:, 3:], axis=1) <= delta + 1e-9).all()
    doc = json.loads(json.dumps(plan.to_json()))
    assert doc["planner"] == "tube" and doc["settings"]["tube"]["eps_m"] == 0.01
    assert doc["graph"]["layers"] == len(tube.waypoints.t) and doc["graph"]["edges"] > 0
    assert len(doc["path"]["q"]) == len(tube.trajectory.t)
    assert tube.plan(CELLS[0]).to_json() == plan.to_json()  # deterministic


@pytest.fixture(scope="module")
def freeyaw(pickup_trajectory):
    return FreeYawPlanner(pickup_trajectory, CONFIG)


def test_freeyaw_never_costs_more_than_grid(freeyaw):
    for xy in CELLS:
        plan = freeyaw.plan(xy)
        if plan.grid_best_cost is not None:
            assert plan.best.cost <= plan.grid_best_cost
        doc = plan.to_json()
        assert doc["planner"] == "freeyaw" and doc["settings"]["max_change_deg"] == 5.0


def test_freeyaw_without_yaw_change_is_the_best_constant_yaw(pickup_trajectory):
    planner = FreeYawPlanner(
        pickup_trajectory, CONFIG, yaw=FreeYawSettings(step_deg=15, max_change_deg=0)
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
