"""The ``rotclone`` command line: each subcommand parses flags and calls the library."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from rotclone_sim.errors import RotcloneError
from rotclone_sim.robots import ASSETS_DIR, SCENES_DIR

DEFAULT_DEMO = ASSETS_DIR / "demos" / "niryo_tomato_pickup.csv"

COMPOSED_ROBOTS = ("ur5", "niryo_one")


def _cmd_assets(args: argparse.Namespace) -> None:
    from rotclone_sim.meshes import write_meshes

    paths = write_meshes(ASSETS_DIR / "meshes")
    print(f"wrote {len(paths)} meshes to {ASSETS_DIR / 'meshes'}")


def _cmd_scenes(args: argparse.Namespace) -> None:
    from rotclone_sim.fork import build_fork_mjcf
    from rotclone_sim.scenes import MESH_DIR, build_scene, export_scene

    print(export_scene(build_fork_mjcf(str(MESH_DIR))))
    for robot in COMPOSED_ROBOTS:
        print(export_scene(build_scene(robot)))


def _cmd_demos(args: argparse.Namespace) -> None:
    from rotclone_sim.demo import write_shipped_demos

    for path in write_shipped_demos(ASSETS_DIR / "demos"):
        print(path)


def _mid_tilt_index(T_tip: np.ndarray) -> int:
    """Index of the pose whose tines are closest to 45 deg from vertical, (T, 4, 4) poses."""
    return int(np.argmin(np.abs(T_tip[:, 2, 2] + np.cos(np.pi / 4))))


def _cmd_stills(args: argparse.Namespace) -> None:
    import mujoco

    from rotclone_sim.demo import Demonstration
    from rotclone_sim.planner import Planner
    from rotclone_sim.render import FrameRenderer, write_image
    from rotclone_sim.robots import get_robot
    from rotclone_sim.scenes import DEFAULT_SLICE_XY
    from rotclone_sim.trajectory import TaskTrajectory

    demo = Demonstration.from_csv(DEFAULT_DEMO)
    trajectory = TaskTrajectory.from_demo(demo)
    plan = Planner(trajectory).plan(DEFAULT_SLICE_XY["ur5"])
    poses = {
        "niryo_one": demo.q[_mid_tilt_index(trajectory.T_slice_tip)],
        "ur5": plan.best.q[_mid_tilt_index(Planner(trajectory).waypoints.T_slice_tip)],
    }
    out = Path(args.out)
    for robot, q in poses.items():
        model = mujoco.MjModel.from_xml_path(str(SCENES_DIR / f"{robot}_tomato.xml"))
        data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
        for name, angle in zip(get_robot(robot).joint_names, q, strict=True):
            data.qpos[model.jnt_qposadr[model.joint(name).id]] = angle
        mujoco.mj_forward(model, data)
        with FrameRenderer(model, args.width, args.height) as renderer:
            for camera in ("overview", "pickup"):
                print(
                    write_image(out / f"{robot}_tomato_{camera}.png", renderer.render(data, camera))
                )


def _load_trajectory(demo: str | None):
    from rotclone_sim.demo import Demonstration
    from rotclone_sim.trajectory import TaskTrajectory

    path = Path(demo) if demo else DEFAULT_DEMO
    if path.suffix == ".csv" and path.with_suffix(".json").exists():
        return TaskTrajectory.from_demo(Demonstration.from_csv(path))
    return TaskTrajectory.from_pose_csv(path)


def _cmd_plan(args: argparse.Namespace) -> None:
    import json

    from rotclone_sim.planner import Planner, PlannerConfig

    config = PlannerConfig(rotations=args.rotations, tracker=args.tracker, cost=args.cost)
    planner = Planner(_load_trajectory(args.demo), config)
    plan = planner.plan((args.x, args.y))
    print(format_plan_table(plan))
    if args.out:
        out = Path(args.out)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(json.dumps(plan.to_json(), indent=1))
        print(f"wrote {out}")
    if args.plot:
        from rotclone_sim.plots import plot_plan, save

        fig = plot_plan(plan, planner.world_tip_poses(plan.target_xy), planner.T_tip_flange)
        print(f"wrote {save(fig, args.plot)}")


def format_plan_table(plan) -> str:
    """One line per rotation: angle, feasible starts, best cost, failure reasons."""
    from collections import Counter

    lines = [
        f"slice at ({plan.target_xy[0]:.3f}, {plan.target_xy[1]:.3f}) m, {len(plan.t)} waypoints",
        f"{'rot [deg]':>9} {'feasible':>8} {'best cost [rad]':>15}  failures",
    ]
    for s in plan.rotation_summaries():
        group = [v for v in plan.candidates if v.rotation_index == s.rotation_index]
        reasons = Counter(v.reason for v in group if not v.feasible)
        cost = f"{s.cost:.4f}" if s.cost is not None else "-"
        marker = " <- plan" if plan.best and plan.best.rotation_index == s.rotation_index else ""
        text = ", ".join(f"{r} x{n}" for r, n in sorted(reasons.items()))
        lines.append(
            f"{np.degrees(s.rotation_rad):9.1f} {sum(v.feasible for v in group):>5}/"
            f"{len(group):<2} {cost:>15}  {text}{marker}"
        )
    if plan.best is None:
        lines.append("no feasible rotation: best is null")
    else:
        lines.append(
            f"plan: rotation {np.degrees(plan.best.rotation_rad):.1f} deg, start "
            f"branch {plan.best.start_index}, cost {plan.best.cost:.4f} rad"
        )
    return "\n".join(lines)


def _add_plan_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument("--x", type=float, required=True, help="slice centre x [m]")
    p.add_argument("--y", type=float, required=True, help="slice centre y [m]")
    p.add_argument("--rotations", type=int, default=16, help="N rotations (1: unrotated)")
    p.add_argument("--tracker", default="closed-form", choices=("closed-form", "mink"))
    p.add_argument("--cost", default="path_length", help="cost name (rotclone_sim.costs)")
    p.add_argument("--demo", default=None, help="recording CSV (+ JSON sidecar) or pose CSV")
    p.add_argument("--out", default=None, help="write the plan as JSON here")
    p.add_argument("--plot", default=None, help="write a PNG of the tip paths here")


def _cmd_sweep(args: argparse.Namespace) -> None:
    import json

    from rotclone_sim import plots
    from rotclone_sim.sweep import SweepConfig, read_cells_csv, run_sweep, sweep_planner

    config = SweepConfig(
        xmin=args.xmin,
        xmax=args.xmax,
        ymin=args.ymin,
        ymax=args.ymax,
        step=args.step,
        rotations=args.rotations,
        tracker=args.tracker,
        cost=args.cost,
        demo=args.demo or str(DEFAULT_DEMO),
    )
    out = Path(args.out)
    result = run_sweep(
        config, out, workers=args.workers, backend=args.backend, progress=not args.no_progress
    )
    cells = result.cells
    n_feasible = sum(c["feasible"] for c in cells)
    rate = result.computed_cells / result.wall_s if result.wall_s > 0 else float("nan")
    print(
        f"{len(cells)} cells, {n_feasible} feasible; computed {result.computed_cells} cells "
        f"in {result.wall_s:.1f} s ({rate:.1f} cells/s)"
    )
    planner = sweep_planner(config)
    label = "unrotated clone" if config.rotations == 1 else f"best of {config.rotations} rotations"
    figures = [
        (
            plots.plot_cost_map(
                cells, f"min joint path length, {label}", planner.waypoints.T_slice_tip
            ),
            "cost_map.png",
        ),
        (plots.plot_reason_map(cells, f"why infeasible, {label}"), "reasons.png"),
    ]
    if config.rotations > 1:
        figures.append((plots.plot_rotation_map(cells, config.rotations), "rotation_map.png"))
    lines = []
    if args.baseline:
        from rotclone_sim.analysis import summarize

        base = read_cells_csv(Path(args.baseline) / "cells.csv")
        summary = summarize(base, cells, config.step)
        lines += summary.lines()
        figures.append((plots.plot_difference_map(base, cells), "difference_map.png"))
        (out / "summary.json").write_text(json.dumps(summary.__dict__, indent=1))
    if args.symmetry:
        from rotclone_sim.analysis import symmetry_rings

        rings = symmetry_rings(planner)
        lines += ["rotational symmetry (best cost over the polar angle):"]
        lines += ["  " + ring.line() for ring in rings]
        figures.append((plots.plot_symmetry(rings), "symmetry.png"))
        with (out / "symmetry.csv").open("w") as f:
            f.write("radius_m,angle_rad,best_cost\n")
            for ring in rings:
                for a, c in zip(ring.angles, ring.cost, strict=True):
                    f.write(f"{ring.radius},{a:.12g},{'' if np.isnan(c) else f'{c:.12g}'}\n")
    for fig, name in figures:
        print(f"wrote {plots.save(fig, out / name)}")
    if lines:
        (out / "summary.txt").write_text("\n".join(lines) + "\n")
        print("\n".join(lines))


def _add_sweep_flags(p: argparse.ArgumentParser) -> None:
    for name, default in (("xmin", -1.0), ("xmax", 1.0), ("ymin", -1.0), ("ymax", 1.0)):
        p.add_argument(f"--{name}", type=float, default=default, help=f"grid {name} [m]")
    p.add_argument("--step", type=float, default=0.025, help="grid spacing [m]")
    p.add_argument("--rotations", type=int, default=16, help="N rotations (1: unrotated)")
    p.add_argument("--workers", type=int, default=None, help="processes (default: all cores)")
    p.add_argument("--backend", default="process", choices=("process", "ray", "inline"))
    p.add_argument("--tracker", default="closed-form", choices=("closed-form", "mink"))
    p.add_argument("--cost", default="path_length", help="cost name (rotclone_sim.costs)")
    p.add_argument("--demo", default=None, help="recording CSV (+ JSON sidecar) or pose CSV")
    p.add_argument("--out", required=True, help="sweep folder (resumed if it exists)")
    p.add_argument(
        "--baseline",
        default=None,
        help="an unrotated sweep folder: adds the summary and difference map",
    )
    p.add_argument(
        "--symmetry",
        action="store_true",
        help="measure the best cost around circles about the base",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def _add_stills_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", default="results/stills", help="output folder")
    p.add_argument("--width", type=int, default=640, help="image width [px]")
    p.add_argument("--height", type=int, default=480, help="image height [px]")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="rotclone", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    commands: dict[str, tuple[Callable[[argparse.Namespace], None], str]] = {
        "assets": (_cmd_assets, "write the procedural meshes to assets/meshes"),
        "scenes": (_cmd_scenes, "export scenes/fork.xml and scenes/<robot>_tomato.xml"),
        "demos": (_cmd_demos, "re-record the shipped Niryo One demonstrations"),
        "stills": (_cmd_stills, "render a picture of each composed scene"),
        "plan": (_cmd_plan, "plan the cloned pickup for one slice location"),
        "sweep": (_cmd_sweep, "plan over a grid of slice locations; figures and summary"),
    }
    for name, (func, help_text) in commands.items():
        p = sub.add_parser(name, help=help_text)
        p.set_defaults(func=func)
        if name == "stills":
            _add_stills_flags(p)
        elif name == "plan":
            _add_plan_flags(p)
        elif name == "sweep":
            _add_sweep_flags(p)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; a user error prints one line and exits 2."""
    args = build_parser().parse_args(argv)
    try:
        args.func(args)
    except RotcloneError as exc:
        print(f"rotclone {args.command}: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
