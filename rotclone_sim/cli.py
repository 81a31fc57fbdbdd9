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
"""The shipped tilt recording, ``demo.SHIPPED_DEMOS["tilt"]`` (not imported: importing
the CLI must not load MuJoCo before the GL backend is chosen)."""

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
    if plan.path_q is None:
        raise RotcloneError(f"stills: no feasible plan at {plan.target_xy}")
    mid = _mid_tilt_index(trajectory.T_slice_tip)
    poses = {"niryo_one": demo.q[mid], "ur5": plan.path_q[mid]}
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

    planner = _planner_from_args(args)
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


def _add_planner_flags(p: argparse.ArgumentParser) -> None:
    """Flags of every command that plans: rotations, tracker, cost, demo."""
    p.add_argument("--rotations", type=int, default=16, help="N rotations (1: unrotated)")
    p.add_argument("--tracker", default="closed-form", choices=("closed-form", "mink"))
    p.add_argument("--cost", default="path_length", help="cost name (rotclone_sim.costs)")
    p.add_argument("--demo", default=None, help="recording CSV (+ JSON sidecar) or pose CSV")


def _add_plan_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument("--x", type=float, required=True, help="slice centre x [m]")
    p.add_argument("--y", type=float, required=True, help="slice centre y [m]")
    _add_planner_flags(p)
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
    if result.computed_cells:
        print(
            f"{len(cells)} cells, {n_feasible} feasible; computed {result.computed_cells} "
            f"cells in {result.wall_s:.1f} s "
            f"({result.computed_cells / result.wall_s:.1f} cells/s)"
        )
    else:
        print(f"{len(cells)} cells, {n_feasible} feasible; all were done already (resumed)")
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
    _add_planner_flags(p)
    p.add_argument("--workers", type=int, default=None, help="processes (default: all cores)")
    p.add_argument("--backend", default="process", choices=("process", "ray", "inline"))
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


def _planner_from_args(args: argparse.Namespace):
    from rotclone_sim.planner import Planner, PlannerConfig

    config = PlannerConfig(rotations=args.rotations, tracker=args.tracker, cost=args.cost)
    return Planner(_load_trajectory(args.demo), config)


def _write_json(path: str | Path, doc: dict) -> None:
    import json

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc, indent=1))
    print(f"wrote {path}")


def _caption(rotation_rad: float, cost: float, tomato: str, success: bool) -> str:
    return (
        f"rotation {np.degrees(rotation_rad):.1f} deg | cost {cost:.3f} rad | {tomato} | "
        f"pickup {'SUCCESS' if success else 'FAILED'}"
    )


def _cmd_pickup(args: argparse.Namespace) -> None:
    from rotclone_sim.pickup import pickup

    plan = _planner_from_args(args).plan((args.x, args.y))
    film = _film(args)
    try:
        result = pickup(
            plan, tomato=args.tomato, seed=args.seed, slice_error_m=args.slice_error, on_frame=film
        )
    finally:
        if film is not None:
            film.close()
    best = plan.best
    print(f"plan: rotation {np.degrees(best.rotation_rad):.1f} deg, cost {best.cost:.4f} rad")
    print(
        f"pickup ({args.tomato}): {'SUCCESS' if result.success else 'FAILED'}; slice "
        f"{100 * result.slice_height_m:.1f} cm above the board, "
        f"{100 * result.slice_to_tip_m:.1f} cm from the tip; {result.captures} captures, "
        f"{result.slips} slips, {result.tears} tears; real-time factor "
        f"{result.real_time_factor:.2f}"
    )
    if film is not None:
        _write_film(
            film, args.video, _caption(best.rotation_rad, best.cost, args.tomato, result.success)
        )
    if args.out:
        doc = result.to_json()
        doc.update(
            target_xy=list(plan.target_xy),
            tomato=args.tomato,
            seed=args.seed,
            rotation_rad=best.rotation_rad,
            cost=best.cost,
        )
        _write_json(args.out, doc)


def _film(args: argparse.Namespace):
    if not getattr(args, "video", None):
        return None
    from rotclone_sim.render import PickupFilm

    return PickupFilm(width=args.width, height=args.height)


def _write_film(film, path: str | Path, caption: str) -> None:
    from rotclone_sim.render import with_caption, write_video

    print(
        f"wrote {write_video(Path(path), with_caption(film.frames, caption), fps=30)} "
        f"({len(film.frames)} frames)"
    )


def format_comparison(outcomes) -> str:
    lines = [
        f"{'rot [deg]':>9} {'start':>5} {'cost [rad]':>10} {'pickup':>8} "
        f"{'height [cm]':>11} {'to tip [cm]':>11}"
    ]
    for o in outcomes:
        r = o.result
        lines.append(
            f"{np.degrees(o.rotation_rad):9.1f} {o.start_index:>5} {o.cost:10.4f} "
            f"{'success' if r.success else 'failed':>8} "
            f"{100 * r.slice_height_m:11.1f} {100 * r.slice_to_tip_m:11.1f}"
        )
    ok = sum(o.result.success for o in outcomes)
    lines.append(f"{ok}/{len(outcomes)} feasible rotations picked the slice up")
    return "\n".join(lines)


def _comparison_doc(args, outcomes) -> dict:
    return {
        "target_xy": [args.x, args.y],
        "tomato": args.tomato,
        "rotations": [
            {
                "rotation_rad": o.rotation_rad,
                "rotation_index": o.rotation_index,
                "start_index": o.start_index,
                "cost": o.cost,
                "success": o.result.success,
                "slice_height_m": o.result.slice_height_m,
                "slice_to_tip_m": o.result.slice_to_tip_m,
                "slips": o.result.slips,
                "tears": o.result.tears,
                "warnings": o.result.warnings,
            }
            for o in outcomes
        ],
    }


def _write_comparison(out: Path, doc: dict) -> None:
    import csv

    _write_json(out / "compare.json", doc)
    with (out / "compare.csv").open("w", newline="") as f:
        keys = [
            "rotation_rad",
            "rotation_index",
            "start_index",
            "cost",
            "success",
            "slice_height_m",
            "slice_to_tip_m",
            "slips",
            "tears",
        ]
        writer = csv.DictWriter(f, keys, extrasaction="ignore")
        writer.writeheader()
        writer.writerows(doc["rotations"])
    print(f"wrote {out / 'compare.csv'}")


def _cmd_compare(args: argparse.Namespace) -> None:
    from rotclone_sim.compare import compare_rotations

    outcomes = compare_rotations(
        _planner_from_args(args),
        (args.x, args.y),
        args.tomato,
        seed=args.seed,
        slice_error_m=args.slice_error,
        workers=args.workers,
    )
    print(format_comparison(outcomes))
    if args.out:
        _write_comparison(Path(args.out), _comparison_doc(args, outcomes))


def _cmd_demo(args: argparse.Namespace) -> None:
    """The main job: plan, compare the rotations in physics, film the best, print tables."""
    import time

    from rotclone_sim.compare import compare_rotations
    from rotclone_sim.pickup import pickup
    from rotclone_sim.plots import plot_plan, save

    t0 = time.perf_counter()
    out = Path(args.out)
    planner = _planner_from_args(args)
    plan = planner.plan((args.x, args.y))
    print(format_plan_table(plan))
    _write_json(out / "plan.json", plan.to_json())
    fig = plot_plan(plan, planner.world_tip_poses(plan.target_xy), planner.T_tip_flange)
    print(f"wrote {save(fig, out / 'plan.png')}")
    if plan.best is None:
        return
    outcomes = compare_rotations(planner, plan.target_xy, args.tomato, workers=args.workers)
    print(format_comparison(outcomes))
    _write_comparison(out, _comparison_doc(args, outcomes))
    film = _film(args)
    try:
        result = pickup(plan, tomato=args.tomato, on_frame=film)
    finally:
        film.close()
    _write_film(
        film,
        out / "pickup.mp4",
        _caption(plan.best.rotation_rad, plan.best.cost, args.tomato, result.success),
    )
    print(f"demo done in {time.perf_counter() - t0:.0f} s")


def _cmd_regress(args: argparse.Namespace) -> None:
    from rotclone_sim import regress

    indices = (
        regress.subset_indices(args.subset) if args.subset else list(range(len(regress.LOCATIONS)))
    )
    rows = regress.run_set(indices, workers=args.workers)
    if args.update_baseline:
        print(f"wrote {regress.write_baseline(rows)}")
    rates = regress.rates(rows, regress.load_baseline())
    for r in rates:
        print(r.line())
    if args.out:
        _write_json(
            Path(args.out) / "regress.json",
            {
                "rows": [r.__dict__ for r in rows],
                "rates": [dict(p.__dict__, rate=p.rate, regressed=p.regressed) for p in rates],
            },
        )
    if any(r.regressed for r in rates):
        print("regression: a success rate dropped below its baseline", file=sys.stderr)
        raise SystemExit(1)


def _add_physics_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument("--x", type=float, default=0.45, help="slice centre x [m]")
    p.add_argument("--y", type=float, default=0.10, help="slice centre y [m]")
    _add_planner_flags(p)
    p.add_argument("--tomato", default="firm", choices=("firm", "ripe"))
    p.add_argument("--seed", type=int, default=None, help="seed of the slice position error")
    p.add_argument(
        "--slice-error",
        type=float,
        default=0.0,
        help="distance of the real slice from the target [m]",
    )
    p.add_argument("--workers", type=int, default=2, help="processes for physics runs")
    p.add_argument("--width", type=int, default=640, help="video view width [px]")
    p.add_argument("--height", type=int, default=480, help="video view height [px]")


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
        "pickup": (_cmd_pickup, "plan one location and run the pickup in physics"),
        "compare": (_cmd_compare, "run every feasible rotation's plan in physics"),
        "regress": (_cmd_regress, "success-rate regression set against the baseline"),
        "demo": (_cmd_demo, "the main job: plan, compare rotations in physics, video"),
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
        elif name in ("pickup", "compare", "demo"):
            _add_physics_flags(p)
            if name == "pickup":
                p.add_argument("--video", default=None, help="write an MP4 here")
                p.add_argument("--out", default=None, help="write the result JSON here")
            elif name == "compare":
                p.add_argument("--out", default=None, help="folder for compare.json/.csv")
            else:
                p.add_argument("--out", default="results/demo", help="output folder")
                p.set_defaults(video=True)
        elif name == "regress":
            p.add_argument(
                "--subset",
                type=int,
                default=None,
                help="run only this many locations, spread over the set",
            )
            p.add_argument("--workers", type=int, default=2, help="processes")
            p.add_argument(
                "--update-baseline",
                action="store_true",
                help="write this run's rates as the new baseline first",
            )
            p.add_argument("--out", default=None, help="folder for regress.json")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; a user error prints one line and exits 2."""
    args = build_parser().parse_args(argv)
    try:
        if args.command in ("demo", "stills") or getattr(args, "video", None):
            from rotclone_sim.glbackend import ensure_gl_backend

            ensure_gl_backend()  # before anything imports mujoco
        args.func(args)
    except RotcloneError as exc:
        print(f"rotclone {args.command}: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
