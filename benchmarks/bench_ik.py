"""Closed-form UR5 IK throughput through the planner's own call, against the numpy path.

The planner's call is ``Planner.tip_ik`` (the compiled kernel ``ur5_ik_numba``) on the
world tip poses it solves for each cell: every waypoint of every rotation, (N, T, 4, 4).
The numpy path is what the planner called before, ``ur5_ik(W @ T_tip_flange)`` (the
reference, the tests' oracle). Both run in the same process on the same poses: the cells of
a 0.1 m grid over the table, the planner's 16 rotations. The bare kernel on batches of FK
poses of random configurations is printed beside them, and one branch of it
(``ur5_ik_branch``, what the tube's polish calls) against all eight. Each figure is the
best of several repeats, by the process's CPU time (the machine is shared: wall time counts
the other jobs' share of the core too; the planner's call is printed by wall time as well).
The first call's time in this (fresh) process is printed too: the compile, or the load from
numba's disk cache. Last, the numeric IK starts of the arms without a closed form (the
Niryo One, the Panda): the damped least-squares solve of every seed, the compiled kernel
(``NumericIK.solve``, what the planner calls) against the numpy reference
(``NumericIK.solve_reference``), on FK poses of random configurations. And the closed-form
tracker's walk over those solutions (``ClosedFormTracker.track_solutions``, compiled)
against its numpy reference (``tracking.walk_reference``) on the same cells. Run on one
core:

    NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1 python benchmarks/bench_ik.py
"""

from __future__ import annotations

import time

import numpy as np

from rotclone_sim.kinematics.ur5_dh import forward
from rotclone_sim.kinematics.ur5_ik import ur5_ik
from rotclone_sim.kinematics.ur5_ik_numba import ur5_ik_branch, ur5_ik_numba

BATCHES = (1000, 10_000)
REPEATS = 7
POSES_PER_REPEAT = 100_000
GRID_STEP = 0.1
"""Cell spacing [m] of the poses the planner's call is timed on (x, y in [-1, 1])."""


def _best(run) -> tuple[float, float]:
    """Best-of-``REPEATS`` (CPU time, wall time) [s] of ``run()``."""
    cpu = wall = np.inf
    for _ in range(REPEATS):
        c0, w0 = time.process_time(), time.perf_counter()
        run()
        cpu, wall = min(cpu, time.process_time() - c0), min(wall, time.perf_counter() - w0)
    return cpu, wall


def poses_per_second(solve, T: np.ndarray) -> float:
    """Throughput [poses/s of CPU time] of ``solve`` on batches T (B, 4, 4)."""
    calls = max(1, POSES_PER_REPEAT // len(T))

    def run():
        for _ in range(calls):
            solve(T)

    return calls * len(T) / _best(run)[0]


def cells_poses_per_second(solve, cells: list[np.ndarray]) -> tuple[float, float]:
    """Throughput [poses/s] of ``solve`` called once per cell's poses: (by CPU time, by
    wall time)."""
    n = sum(W[..., 0, 0].size for W in cells)

    def run():
        for W in cells:
            solve(W)

    cpu, wall = _best(run)
    return n / cpu, n / wall


def main() -> None:
    t0 = time.perf_counter()
    ur5_ik_numba(forward(np.zeros((1, 6))))
    first_call = time.perf_counter() - t0
    print(f"first call in this process (compile or numba cache load): {first_call:.2f} s")

    from rotclone_sim.constants import DEFAULT_DEMO
    from rotclone_sim.planning.planner import PlannerConfig
    from rotclone_sim.planning.registry import build_planner

    planner = build_planner(DEFAULT_DEMO, PlannerConfig(rotations=16))
    ticks = np.arange(-1.0, 1.0 + GRID_STEP / 2, GRID_STEP)
    cells = [planner.world_tip_poses((x, y)) for x in ticks for y in ticks]

    def numpy_path(W):
        return ur5_ik(W @ planner.T_tip_flange)

    (fast, fast_wall), (ref, ref_wall) = (
        cells_poses_per_second(planner.tip_ik, cells),
        cells_poses_per_second(numpy_path, cells),
    )
    print(
        f"planner's call (Planner.tip_ik), {len(cells)} cells x {cells[0].shape[0]} rotations "
        f"x {cells[0].shape[1]} waypoints: {fast / 1e6:6.3f} M poses/s; numpy path "
        f"{ref / 1e6:6.3f} M poses/s; ratio {fast / ref:5.1f}x (CPU time; by wall time "
        f"{fast_wall / 1e6:.3f} and {ref_wall / 1e6:.3f} M poses/s)"
    )
    tracker_walk(planner, cells)
    rng = np.random.default_rng(0)
    for batch in BATCHES:
        T = forward(rng.uniform(-np.pi, np.pi, (batch, 6)))
        ref, kernel = poses_per_second(ur5_ik, T), poses_per_second(ur5_ik_numba, T)
        one = poses_per_second(lambda T: ur5_ik_branch(T, 3), T)
        print(
            f"bare kernel, batch {batch:6d}: numpy {ref / 1e6:6.3f} M poses/s, numba "
            f"{kernel / 1e6:6.3f} M poses/s, ratio {kernel / ref:5.1f}x; one branch "
            f"(ur5_ik_branch, the tube's polish) {one / 1e6:6.3f} M poses/s, "
            f"{one / kernel:4.1f}x all eight (CPU time)"
        )

    for name in ("niryo_one", "panda"):
        numeric_starts(name)


def tracker_walk(planner, cells: list[np.ndarray]) -> None:
    """Print the closed-form tracker's walk from every start branch over each cell's IK
    solutions: compiled against the numpy reference, paths per second of CPU time."""
    from rotclone_sim.kinematics.tracking import walk_reference

    solved = [planner.tip_ik(W) for W in cells]
    step = planner.tracker.max_joint_step

    def compiled():
        for q, valid in solved:
            planner.tracker.track_solutions(q, valid, q[:, 0])

    def reference():
        for q, valid in solved:
            walk_reference(q, valid, q[:, 0], step)

    paths = sum(q.shape[0] * q.shape[2] for q, _ in solved)  # rotations x 8 starts
    fast, ref = paths / _best(compiled)[0], paths / _best(reference)[0]
    print(
        f"tracker walk, the same cells ({paths} paths of {cells[0].shape[1]} waypoints): "
        f"compiled {fast:8.0f} paths/s, numpy {ref:8.0f} paths/s, ratio {fast / ref:5.1f}x "
        "(CPU time)"
    )


def numeric_starts(name: str, n_poses: int = 10) -> None:
    """Print the seeded solves per second of arm ``name``'s numeric IK, kernel and numpy
    reference, on ``n_poses`` FK poses of random configurations (CPU time, one pass)."""
    from rotclone_sim.kinematics.chain import SerialChain
    from rotclone_sim.kinematics.numeric_ik import NumericIK
    from rotclone_sim.models.robots import get_robot
    from rotclone_sim.planning.collision import planning_model

    spec = get_robot(name)
    chain = SerialChain.from_model(planning_model(spec.name), spec.joint_names, "fork/tip")
    ik = NumericIK(chain, spec.lower, spec.upper)
    lo, hi = np.maximum(spec.lower, -np.pi), np.minimum(spec.upper, np.pi)
    poses = chain.forward(np.random.default_rng(1).uniform(lo, hi, (n_poses, len(lo))))
    hold = -1 if len(lo) == 7 else None
    ik.solve(poses[0], ik._seeds, hold)  # compile or load
    rates = []
    for solve in (ik.solve, ik.solve_reference):
        c0 = time.process_time()
        for T in poses:
            solve(T, ik._seeds, hold)
        rates.append(n_poses * ik.n_seeds / (time.process_time() - c0))
    print(
        f"numeric IK of {name}, {ik.n_seeds} seeds a pose: kernel {rates[0]:8.0f} solves/s, "
        f"numpy {rates[1]:8.0f} solves/s, ratio {rates[0] / rates[1]:5.1f}x (CPU time)"
    )


if __name__ == "__main__":
    main()
