"""Physics speed: real-time factor of the pickup scene, and what each layer costs.

Real-time factor (RTF) = simulated time / time of the physics loop (no rendering). Three
variants of the same pickup (the shipped demo planned at (0.45, 0.10), timestep 2 ms),
measured in the same run because the machine is shared:

1. ``mj_step`` alone: the full loop's run replayed, its per-step inputs (the actuator
   commands, the skewer's forces ``xfrc_applied`` and the nodes' dof damping) recorded and
   written back before each step: the same physics, state for state (the replay's final
   state is checked equal to the loop's), with nothing else in Python;
2. ``mj_step`` + ``Skewer.step_update``: the arm's actuators driven along the plan's joint
   path (the controls the pickup computes), the skewer's laws every step, no measurements;
3. the full pickup loop (``run_pickup``): also the outcome bookkeeping (carried force,
   board lift-off, bend, contact forces).

Every variant lets the settled slice sleep as the pickup does (``pickup.sleep_after``). Each
runs ``--repeat`` times (default 2), interleaved; the best counts. Two figures each: by wall
time, and by this process's CPU time (``time.process_time``), which a machine shared with
other jobs does not inflate. Then the time per regression run (plan + physics) on one
process.

Run: .venv/bin/python benchmarks/bench_physics.py [--repeat N] [--no-regress]   (or `make bench`)
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from rotclone_sim.models.tomato import resolve_preset
from rotclone_sim.physics.pickup import build_pickup_model, run_pickup, sleep_after
from rotclone_sim.physics.servo import feedforward_ctrl
from rotclone_sim.physics.skewer import Skewer
from rotclone_sim.studies import regress
from rotclone_sim.sweep import SweepConfig, sweep_planner

SETTLE_S = 0.3
HOLD_S = 1.0
VARIANTS = ("mj_step", "mj_step + skewer", "full pickup loop")


def _controls(model, q_ref: np.ndarray, t_ref: np.ndarray, n_steps: int) -> np.ndarray:
    """(n_steps, 6) the pickup's actuator commands (settle, track, hold), precomputed."""
    dt = model.opt.timestep
    qdot = np.gradient(q_ref, t_ref, axis=0)
    tau = np.arange(n_steps) * dt - SETTLE_S
    q = np.stack([np.interp(tau, t_ref, q_ref[:, j]) for j in range(6)], axis=1)
    v = np.stack([np.interp(tau, t_ref, qdot[:, j]) for j in range(6)], axis=1)
    v[(tau < 0) | (tau > t_ref[-1])] = 0.0
    return feedforward_ctrl(model, q, v, np.arange(6))


def _start(model, q_ref):
    """The pickup's first state (``MjData``): the arm at rest at the path's start, the slice
    unsettled."""
    import mujoco  # after rotclone_sim, which chooses the GL backend

    data = mujoco.MjData(model)
    data.qpos[:6] = q_ref[0]
    data.ctrl[:6] = q_ref[0]
    mujoco.mj_forward(model, data)
    return data


class _Recorder:
    """The full loop's inputs to each next step, read after each step (``on_frame`` at every
    step): ``ctrl`` (steps, nu), ``xfrc`` (steps, nbody, 6), ``damping`` (steps, nv)."""

    def __init__(self) -> None:
        self.ctrl: list[np.ndarray] = []
        self.xfrc: list[np.ndarray] = []
        self.damping: list[np.ndarray] = []
        self.qpos: np.ndarray | None = None

    def __call__(self, model, data) -> None:
        self.ctrl.append(data.ctrl.copy())
        self.xfrc.append(data.xfrc_applied.copy())
        self.damping.append(model.dof_damping.copy())
        self.qpos = data.qpos.copy()


def _replayed(model, q_ref, rec: _Recorder) -> tuple[float, float, float]:
    """(simulated s, wall s, CPU s) of variant 1; raises if the replay leaves the loop's run."""
    import mujoco

    data = _start(model, q_ref)
    damping0 = model.dof_damping.copy()
    zero = np.zeros_like(data.xfrc_applied)
    t0, c0 = time.perf_counter(), time.process_time()
    for k in range(len(rec.ctrl)):
        data.ctrl[:] = rec.ctrl[k]
        data.xfrc_applied[:] = rec.xfrc[k - 1] if k else zero
        model.dof_damping[:] = rec.damping[k - 1] if k else damping0
        sleep_after(model, data, SETTLE_S)
        mujoco.mj_step(model, data)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    if not np.array_equal(data.qpos, rec.qpos):
        raise RuntimeError("the replay of the loop's inputs left the loop's run")
    return data.time, wall, cpu


def _with_skewer(model, q_ref, t_ref, tomato: str) -> tuple[float, float, float]:
    """(simulated s, wall s, CPU s) of variant 2."""
    import mujoco

    data = _start(model, q_ref)
    n_steps = int(round((SETTLE_S + t_ref[-1] + HOLD_S) / model.opt.timestep))
    ctrl = _controls(model, q_ref, t_ref, n_steps)
    sk = Skewer(model, data, resolve_preset(tomato))
    t0, c0 = time.perf_counter(), time.process_time()
    for k in range(n_steps):
        data.ctrl[:6] = ctrl[k]
        sleep_after(model, data, SETTLE_S)
        mujoco.mj_step(model, data)
        sk.step_update(model, data)
    return data.time, time.perf_counter() - t0, time.process_time() - c0


def measure(plan, tomato: str, repeat: int) -> dict[str, tuple[float, float]]:
    """Best (wall, CPU) RTF of each variant over ``repeat`` interleaved runs."""
    t_ref = plan.path_t - plan.path_t[0]
    best = dict.fromkeys(VARIANTS, (0.0, 0.0))

    def keep(name: str, sim: float, wall: float, cpu: float) -> None:
        best[name] = (max(best[name][0], sim / wall), max(best[name][1], sim / cpu))

    def build():
        return build_pickup_model("ur5", plan.target_xy, tomato)

    for _ in range(repeat):
        rec = _Recorder()
        model = build()
        run_pickup(
            plan.path_q, plan.path_t, "ur5", plan.target_xy, tomato, HOLD_S,
            on_frame=rec, frame_dt=model.opt.timestep, model=model,
        )  # fmt: skip
        keep(VARIANTS[0], *_replayed(build(), plan.path_q, rec))
        keep(VARIANTS[1], *_with_skewer(build(), plan.path_q, t_ref, tomato))
        model = build()
        c0 = time.process_time()
        r = run_pickup(plan.path_q, plan.path_t, "ur5", plan.target_xy, tomato, HOLD_S, model=model)
        keep(VARIANTS[2], r.sim_time_s, r.wall_s, time.process_time() - c0)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--no-regress", action="store_true", help="skip the regression timing")
    args = parser.parse_args()
    planner = sweep_planner(SweepConfig())
    plan = planner.plan((0.45, 0.10))
    for tomato in ("firm", "ripe"):
        rtf = measure(plan, tomato, args.repeat)
        wall0, cpu0 = rtf[VARIANTS[0]]
        for name, (wall, cpu) in rtf.items():
            print(
                f"{tomato:4s} {name:17s}: real-time factor {wall:5.2f} by wall time "
                f"({wall / wall0:.2f} x mj_step alone), {cpu:5.2f} by CPU time "
                f"({cpu / cpu0:.2f} x)",
                flush=True,
            )
    if args.no_regress:
        return
    t0 = time.perf_counter()
    rows = regress.run_regress(regress.RegressConfig(subset=4), workers=1, progress=False).rows
    per_run = (time.perf_counter() - t0) / len(rows)
    print(
        f"regression run (plan + physics): {per_run:.2f} s each, one process; the full set "
        f"({2 * len(regress.LOCATIONS)} runs) is about {per_run * 80 / 2 / 60:.1f} min on "
        "2 workers"
    )


if __name__ == "__main__":
    main()
