"""The layered (ladder-graph) dynamic programme shared by the ``tube`` and ``freeyaw`` planners.

Layer i is planning waypoint i. Its nodes are (sample s, IK branch b): the closed-form
solution of branch b at the waypoint's sampled pose s, wrapped to (-pi, pi]. An edge joins
(s, b) at layer i to (s2, b) at layer i + 1 (the same branch, as the trackers keep it) for
each allowed sample pair (s, s2) of ``pairs``; it takes every joint by its shortest 2 pi
step d = wrap(a2 - a) and is infeasible where any |d_j| exceeds ``step_max[i, j]`` (the
speed limit times the waypoint interval, and the trackers' jump limit). A path's cost is
the planner's cost (``planning.costs``) and the DP minimises it the way the cost adds up:
for a sum cost (``path_length``: ||d|| [rad]; ``duration``: max_j |d_j| / v_j [s]) the sum
of its edges' step terms (min-sum), for a maximum cost (``gravity_torque``) the largest
term of its nodes (min-max, a bottleneck path).

2 pi variants: a path's joint angles are unwrapped along it, so each joint is determined up
to one 2 pi k shift for the whole path. The solver first runs the DP without them (one
state per node, the relaxation) and shifts the winner into the joint limits as the grid
planner does (``fit_joint_limits``); if it fits, it is optimal among the variant paths too.
Only when it does not (a joint turning through more than 2 pi) is the DP rerun with every
variant as a state: node (s, b) and per joint the lift a_j or a_j - 2 pi sign(a_j), kept
inside [lower, upper].

Contacts are checked lazily (``solve_lazily``): the winning path is checked by a callback;
the node or edge it names is forbidden and the DP solved again, until the winner is clean.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from rotclone_sim.kinematics.ur5_ik import N_BRANCHES
from rotclone_sim.planning.costs import Cost, CostContext
from rotclone_sim.planning.ladder_dp import forward_pass
from rotclone_sim.planning.plan import Verdict
from rotclone_sim.planning.planner import Planner
from rotclone_sim.planning.prechecks import fit_joint_limits

_TWO_PI = 2 * math.pi


@dataclass(frozen=True)
class PathMeasure:
    """How the DP adds up a path's cost (``planning.costs.Cost``).

    Attributes:
        aggregate: 0: a sum over the edges of the step term; 1: the maximum over the nodes
            of ``node_cost``.
        step_norm: a sum cost's step term: 0: Euclidean ||d||, 1: max_j |d_j| w_j.
        step_weights: (6,) the w_j of ``step_norm`` 1 (ones otherwise).
        node_cost: (L, S, 8) each node's term of a maximum cost ((1, 1, 1) zeros for a sum).
    """

    aggregate: int = 0
    step_norm: int = 0
    step_weights: np.ndarray = field(default_factory=lambda: np.ones(6))
    node_cost: np.ndarray = field(default_factory=lambda: np.zeros((1, 1, 1)))


PATH_LENGTH = PathMeasure()
"""The joint path length [rad]: the default measure."""


@dataclass(frozen=True)
class LadderGraph:
    """The nodes and allowed sample pairs of a ladder graph.

    Attributes:
        angles: (L, S, 8, 6) IK solutions [rad], wrapped to (-pi, pi] (NaN where invalid).
        valid: (L, S, 8) bool, node exists (sample s of layer i has an IK solution on b;
            padding samples of layers with fewer than S samples are False).
        pairs: (P, 2) int, the allowed (s, s2) sample pairs between consecutive layers.
        step_max: (L - 1, 6) largest joint step of each edge [rad].
        measure: how a path's cost adds up (default: joint path length).
    """

    angles: np.ndarray
    valid: np.ndarray
    pairs: np.ndarray
    step_max: np.ndarray
    measure: PathMeasure = PATH_LENGTH

    @property
    def layers(self) -> int:
        return self.angles.shape[0]

    @property
    def nodes(self) -> int:
        """Nodes (sample, branch) with an IK solution, over all layers."""
        return int(self.valid.sum())


@dataclass(frozen=True)
class LadderPath:
    """The cheapest path found.

    Attributes:
        cost: its cost in the graph's measure (joint path length [rad] by default).
        samples: (L,) the sample index at each layer.
        branch: its IK branch.
        q: (L, 6) its joint angles [rad], inside the joint limits.
    """

    cost: float
    samples: np.ndarray
    branch: int
    q: np.ndarray


@dataclass(frozen=True)
class Obstruction:
    """What the lazy check found on a path: the node (sample, branch) at ``layer`` (edge:
    False), or the edge from it to the path's node at ``layer + 1`` (edge: True)."""

    layer: int
    edge: bool


@dataclass
class _DpTables:
    """One variant set's DP tables, kept between solves: cost (L, S, 8, V), back
    (L, S, 8, V, 2), and ``redo_from``, the first relaxation that what was forbidden since
    their last solve changes (``ladder_dp.forward_pass``'s ``first``; -1: all of them)."""

    cost: np.ndarray
    back: np.ndarray
    redo_from: int = -1

    @classmethod
    def empty(cls, layers: int, samples: int, variants: int) -> _DpTables:
        shape = (layers, samples, N_BRANCHES, variants)
        return cls(np.empty(shape), np.zeros((*shape, 2), dtype=np.int64))


class LadderSolver:
    """Solves one ladder graph, with forbidden nodes and edges added as contacts are found.

    Args:
        graph: the graph.
        lower, upper: (6,) joint limits [rad].
    """

    def __init__(self, graph: LadderGraph, lower: np.ndarray, upper: np.ndarray):
        self.graph = graph
        self.lower, self.upper = np.asarray(lower, float), np.asarray(upper, float)
        L, S = graph.valid.shape[:2]
        self.forbid_node = np.zeros((L, S, N_BRANCHES), dtype=bool)
        self.forbid_edge = np.zeros((L - 1, len(graph.pairs), N_BRANCHES), dtype=bool)
        self._pair_index = {(int(s), int(s2)): p for p, (s, s2) in enumerate(graph.pairs)}
        self.edges = 0
        """Feasible edges of the first solve (speed and jump limits, same branch)."""
        self.solves = 0
        self._tables: dict[bytes, _DpTables] = {}
        """The DP's tables per variant set (``vary``), kept between solves."""

    def solve(self) -> LadderPath | None:
        """The cheapest path inside the joint limits avoiding the forbidden nodes and
        edges, None if there is none (ties: the lowest flattened index at the last layer,
        then the first predecessor met)."""
        path = self._solve(np.zeros(0, dtype=np.int64))
        if path is None:
            return None
        shifted, fits = fit_joint_limits(path.q, self.lower, self.upper)
        if fits:
            return LadderPath(path.cost, path.samples, path.branch, shifted)
        wide = np.flatnonzero(self.upper - self.lower > _TWO_PI).astype(np.int64)
        return self._solve(wide)

    def _solve(self, vary: np.ndarray) -> LadderPath | None:
        """The DP with the 2 pi variants of joints ``vary``, again only from the first layer
        that what was forbidden since its last solve changes (the same bits as a solve
        from layer 0: the layers before it do not depend on it)."""
        g = self.graph
        L, S = g.valid.shape[:2]
        key = vary.tobytes()
        if key not in self._tables:
            self._tables[key] = _DpTables.empty(L, S, 1 << len(vary))
        tables = self._tables[key]
        cost, back = tables.cost, tables.back
        m = g.measure
        measure = (m.aggregate, m.step_norm, np.asarray(m.step_weights, float), m.node_cost)
        edges = forward_pass(
            g.angles, g.valid, g.pairs, g.step_max, self.forbid_node, self.forbid_edge,
            self.lower, self.upper, vary, measure, tables.redo_from, cost, back,
        )  # fmt: skip
        tables.redo_from = L - 1  # nothing to redo until something is forbidden
        if self.solves == 0:
            self.edges = edges
        self.solves += 1
        flat = int(np.argmin(cost[-1]))
        if not np.isfinite(cost[-1].flat[flat]):
            return None
        s, b, v = np.unravel_index(flat, cost.shape[1:])
        samples, variants = np.empty(L, dtype=int), np.empty(L, dtype=int)
        for i in range(L - 1, -1, -1):
            samples[i], variants[i] = s, v
            s, v = back[i, s, b, v]
        a = g.angles[np.arange(L), samples, b]  # (L, 6)
        q = np.empty((L, 6))
        q[0] = a[0]
        for k, j in enumerate(vary):
            q[0, j] = a[0, j] - _TWO_PI * np.sign(a[0, j] or 1.0) * ((variants[0] >> k) & 1)
        steps = np.diff(a, axis=0)
        steps -= _TWO_PI * np.floor((steps + math.pi) / _TWO_PI)
        q[1:] = q[0] + np.cumsum(steps, axis=0)
        return LadderPath(float(cost[-1].flat[flat]), samples, int(b), q)

    def forbid(self, path: LadderPath, obstruction: Obstruction) -> None:
        """Forbid the node or edge of ``path`` that ``obstruction`` names."""
        i, b = obstruction.layer, path.branch
        if obstruction.edge:
            p = self._pair_index[(int(path.samples[i]), int(path.samples[i + 1]))]
            self.forbid_edge[i, p, b] = True
            self._changed(i)
        else:
            self.forbid_node_at(i, int(path.samples[i]), b)

    def forbid_node_at(self, layer: int, sample: int, branch: int) -> None:
        """Forbid node (sample, branch) of ``layer``. Forbid through this method or
        ``forbid``, not by writing ``forbid_node``: a later solve redoes only the layers
        that what they forbid changes."""
        self.forbid_node[layer, sample, branch] = True
        self._changed(layer - 1)

    def _changed(self, relaxation: int) -> None:
        """Relaxation ``relaxation`` (layer i into i + 1; -1: layer 0 itself) and those
        after it are to be redone by every variant set's next solve."""
        for tables in self._tables.values():
            tables.redo_from = min(tables.redo_from, relaxation)

    def solve_lazily(
        self,
        check: Callable[[LadderPath], Obstruction | None],
        max_solves: int,
        node_collides: Callable[[np.ndarray], bool] | None = None,
    ) -> tuple[LadderPath | None, str]:
        """Solve, check the winner, forbid what the check names, until a winner is clean.

        ``node_collides(q)`` (q (6,) [rad]), when given, is run on every node of the same
        layer and branch as a colliding node, forbidding all that collide at once.
        Returns the clean cheapest path (None if there is none) and why not: '' or
        'exhausted' (no path left) or 'max_solves' (``max_solves`` DP solves spent).
        """
        while self.solves < max_solves:
            path = self.solve()
            if path is None:
                return None, "exhausted"
            obstruction = check(path)
            if obstruction is None:
                return path, ""
            self.forbid(path, obstruction)
            if node_collides is not None and not obstruction.edge:
                i, b = obstruction.layer, path.branch
                for s in np.flatnonzero(self.graph.valid[i, :, b] & ~self.forbid_node[i, :, b]):
                    if node_collides(self.graph.angles[i, s, b]):
                        self.forbid_node_at(i, int(s), b)
        return None, "max_solves"


def ladder_graph(
    planner: Planner, W: np.ndarray, pairs: np.ndarray, sample_ok: np.ndarray | None = None
) -> LadderGraph:
    """The graph of world tip poses W (L, S, 4, 4) for ``planner``'s arm and waypoint times.

    Args:
        planner: gives the tip-to-flange transform, speed limits and waypoint times.
        W: sampled tip poses per waypoint.
        pairs: (P, 2) allowed sample pairs.
        sample_ok: (L, S) bool, samples that exist (default: all).
    """
    angles, valid = planner.tip_ik(W)  # (L, S, 8, 6), (L, S, 8)
    if sample_ok is not None:
        valid &= sample_ok[..., None]
    dt = np.diff(planner.waypoints.t)[:, None]
    step_max = np.minimum(planner.spec.max_velocity * dt, planner.tracker.max_joint_step)
    measure = path_measure(planner.cost, planner.cost_context, angles, valid)
    return LadderGraph(angles, valid, np.asarray(pairs, dtype=np.int64), step_max, measure)


def path_measure(
    cost: Cost, ctx: CostContext, angles: np.ndarray, valid: np.ndarray
) -> PathMeasure:
    """The DP's measure of ``cost`` on a graph's nodes (angles (L, S, 8, 6) [rad], valid
    (L, S, 8)): a sum cost's step term, or a maximum cost's term at every valid node."""
    if cost.aggregate == "sum":
        norm = {"euclidean": 0, "time": 1}[str(cost.step)]
        return PathMeasure(0, norm, cost.step_weights(ctx))
    assert cost.node is not None
    node_cost = np.full(valid.shape, np.inf)
    node_cost[valid] = cost.node(angles[valid], ctx)
    return PathMeasure(aggregate=1, node_cost=node_cost)


def executed_obstruction(
    planner: Planner, path: LadderPath, W_dense: np.ndarray
) -> tuple[Obstruction | None, np.ndarray | None]:
    """The grid's contact checks (README "Checks, in order", 4) of a ladder path whose
    executed tip poses are W_dense (S, 4, 4): contacts at the waypoints, then the dense
    closed-form tracking from ``path.q[0]`` (it must pass through every node of the path),
    then contacts between waypoints. Returns the first obstruction (None: clean) and the
    executed joint path (S, 6) [rad] (None if it could not be tracked)."""
    checker, samples = planner.checker, planner.waypoint_samples
    hit = checker.first_collision(path.q)
    if hit is not None:
        return Obstruction(hit.waypoint, edge=False), None
    result = planner.dense_tracker.track_path(W_dense, path.q[0])
    dense = result.q[0, 0]
    lost = int(result.failed_at[0, 0])
    off = np.abs(dense[samples] - path.q).max(axis=1) > 1e-6  # left the path's branch
    if lost >= 0 or off.any():
        first = int(np.searchsorted(samples, lost, side="left")) if lost >= 0 else len(samples)
        layer = min(first, int(np.argmax(off)) if off.any() else len(samples)) - 1
        return Obstruction(max(layer, 0), edge=True), None
    hit = checker.first_collision_between(path.q, dense, samples)
    if hit is not None:
        return Obstruction(hit.waypoint, edge=True), None
    return None, dense


def ladder_verdict(path: LadderPath, rotation_index: int, rotation_rad: float) -> Verdict:
    """A clean ladder path as a feasible candidate."""
    return Verdict(
        rotation_index=rotation_index,
        rotation_rad=rotation_rad,
        start_index=path.branch,
        feasible=True,
        reason="",
        waypoint=None,
        detail="",
        cost=path.cost,
        q=path.q,
    )
