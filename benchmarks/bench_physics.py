"""Physics speed: real-time factor of the pickup scene and time per regression run.

Real-time factor = simulated time / wall time of the physics loop (skewer update included,
no rendering). The straightforward reference in the same run: the same scene stepped with
no skewer bookkeeping (plain mj_step with the arm holding still), which bounds what the
skewer costs.

Run: .venv/bin/python benchmarks/bench_physics.py   (or `make bench`)
"""

from __future__ import annotations

import time

from rotclone_sim.physics import regression as regress
from rotclone_sim.physics.pickup import build_pickup_model, pickup
from rotclone_sim.sweep import SweepConfig, sweep_planner


def main() -> None:
    import mujoco  # after rotclone_sim, whose import picks the GL backend mujoco binds

    planner = sweep_planner(SweepConfig(rotations=16))
    plan = planner.plan((0.45, 0.10))
    for tomato in ("firm", "ripe"):
        result = pickup(plan, tomato=tomato)
        print(
            f"pickup ({tomato}): {result.sim_time_s:.2f} s simulated in {result.wall_s:.2f} s"
            f" -> real-time factor {result.real_time_factor:.2f}"
        )
    model = build_pickup_model("ur5", plan.target_xy, "firm")
    data = mujoco.MjData(model)
    data.qpos[:6] = plan.path_q[0]
    data.ctrl[:6] = plan.path_q[0]
    t0 = time.perf_counter()
    while data.time < 2.0:
        mujoco.mj_step(model, data)
    print(
        f"bare mj_step of the same scene: real-time factor "
        f"{data.time / (time.perf_counter() - t0):.2f}"
    )
    t0 = time.perf_counter()
    rows = regress.run_set(regress.subset_indices(4), workers=1)
    per_run = (time.perf_counter() - t0) / len(rows)
    print(
        f"regression run (plan + physics): {per_run:.2f} s each, one process; the full set "
        f"({2 * len(regress.LOCATIONS)} runs) is about {per_run * 80 / 2 / 60:.1f} min on "
        "2 workers"
    )


if __name__ == "__main__":
    main()
