"""The ``rotclone`` command line: each subcommand parses flags and calls the library."""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from rotclone_sim.cli.outputs import atomic_path, check_file, check_folder, write_text
from rotclone_sim.cli.reports import (
    COMPARISON_COLUMNS,
    caption,
    comparison_doc,
    format_comparison,
    format_plan_table,
    sweep_label,
)
from rotclone_sim.constants import (
    DEFAULT_DEMO,
    DEMOS_DIR,
    MAX_ROTATIONS,
    MESH_DIR,
    TEXTURE_DIR,
)
from rotclone_sim.errors import ConfigError, RenderError, RotcloneError
from rotclone_sim.glbackend import ensure_gl_backend
from rotclone_sim.kinematics import TRACKERS
from rotclone_sim.models import PRESETS
from rotclone_sim.planning import COSTS, PLANNERS, PlannerConfig, build_planner
from rotclone_sim.sweep import BACKENDS

COMPOSED_ROBOTS = ("ur5", "niryo_one")
PLOT_SUFFIXES = (".png", ".pdf", ".svg")
"""Figure formats ``--plot`` accepts."""
VIDEO_SUFFIXES = (".mp4",)
"""Video formats ``--video`` accepts (``show.render.write_video`` writes H.264 MP4)."""


class OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line, ``rotclone CMD: error: ...``, exit 2."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {' '.join(message.split())}\n")


def _number(cast: type, minimum: float | None = None):
    """An argparse type: ``cast`` of the text, finite, and at least ``minimum`` if given.

    The returned parser carries ``minimum`` (tests read it to pick out-of-range values).
    """
    kind = "an integer" if cast is int else "a number"
    want = kind if minimum is None else f"{kind} >= {minimum}"

    def parse(text: str):
        try:
            value = cast(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not {kind}; give {want}") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{text!r} is not finite; give {want}")
        if minimum is not None and value < minimum:
            raise argparse.ArgumentTypeError(f"{text!r} is below {minimum}; give {want}")
        return value

    parse.__name__ = cast.__name__  # argparse names the type in its messages
    parse.minimum = minimum  # type: ignore[attr-defined]
    return parse


FLOAT = _number(float)
DISTANCE = _number(float, 0)
POSITIVE_INT = _number(int, 1)
SEED = _number(int, 0)


def _path(text: str) -> str:
    """An argparse type for a path flag: any non-empty text."""
    if not text.strip():
        raise argparse.ArgumentTypeError("empty path; give a file or folder name")
    return text


def _cmd_assets(args: argparse.Namespace) -> None:
    from rotclone_sim.authoring.meshes import write_meshes
    from rotclone_sim.authoring.textures import write_textures

    paths = write_meshes(MESH_DIR)
    print(f"wrote {len(paths)} meshes to {MESH_DIR}")
    for path in write_textures(TEXTURE_DIR):
        print(f"wrote {path}")


def _cmd_meshes(args: argparse.Namespace) -> None:
    from rotclone_sim.authoring.ur5_description import build_cache, render_overlay

    print(build_cache(Path(args.download_dir).expanduser()))
    if args.overlay is not None:
        for path in render_overlay(Path(args.overlay)):
            print(path)


def _cmd_scenes(args: argparse.Namespace) -> None:
    from rotclone_sim.models.fork import build_fork_mjcf
    from rotclone_sim.models.scenes import build_scene, export_scene

    print(export_scene(build_fork_mjcf(str(MESH_DIR))))
    for robot in COMPOSED_ROBOTS:
        print(export_scene(build_scene(robot, visuals="procedural")))


def _cmd_record_demos(args: argparse.Namespace) -> None:
    from rotclone_sim.authoring.demo_takes import write_shipped_demos

    for path in write_shipped_demos(DEMOS_DIR):
        print(path)


def _cmd_stills(args: argparse.Namespace) -> None:
    from rotclone_sim.show.stills import write_stills

    for path in write_stills(Path(args.out), args.width, args.height):
        print(path)


def _cmd_plan(args: argparse.Namespace) -> None:
    planner = _planner_from_args(args)
    plan = planner.plan((args.x, args.y))
    print(format_plan_table(plan))
    if args.out:
        _write_json(args.out, plan.to_json())
    if args.plot:
        from rotclone_sim.show.plots import plot_plan

        fig = plot_plan(plan, planner.world_tip_poses(plan.target_xy), planner.T_tip_flange)
        _save_figure(fig, args.plot)


def _add_planner_flags(p: argparse.ArgumentParser) -> None:
    """Flags of every command that plans: planner, rotations, tracker, cost, demo."""
    p.add_argument("--planner", default="grid", choices=sorted(PLANNERS), help="planner")
    p.add_argument(
        "--rotations",
        type=POSITIVE_INT,
        default=16,
        help=f"N rotations (1: unrotated; at most {MAX_ROTATIONS}, i.e. {360 / MAX_ROTATIONS} deg)",
    )
    p.add_argument("--tracker", default="closed-form", choices=sorted(TRACKERS))
    p.add_argument("--cost", default="path_length", choices=sorted(COSTS), help="path cost")
    p.add_argument(
        "--demo", type=_path, default=None, help="recording CSV (+ JSON sidecar) or pose CSV"
    )
    p.add_argument("--eps", type=FLOAT, default=None, help="tube: position offset [m]")
    p.add_argument("--delta", type=FLOAT, default=None, help="tube: fork-axis tilt [deg]")


def _add_plan_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument("--x", type=FLOAT, required=True, help="slice centre x [m]")
    p.add_argument("--y", type=FLOAT, required=True, help="slice centre y [m]")
    _add_planner_flags(p)
    p.add_argument("--out", type=_path, default=None, help="write the plan as JSON here")
    p.add_argument("--plot", type=_path, default=None, help="write a PNG of the tip paths here")


def _cmd_sweep(args: argparse.Namespace) -> None:
    import json

    from rotclone_sim.show import plots
    from rotclone_sim.sweep import (
        SweepConfig,
        SweepInterrupted,
        read_cells_csv,
        run_sweep,
        sweep_planner,
    )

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
        planner=args.planner,
        eps_m=args.eps,
        delta_deg=args.delta,
    )
    out = Path(args.out)
    try:
        result = run_sweep(
            config, out, workers=args.workers, backend=args.backend, progress=not args.no_progress
        )
    except SweepInterrupted as exc:
        print(f"{exc}; resume with: {_sweep_command(args)}", file=sys.stderr)
        raise SystemExit(130) from None
    cells = result.cells
    n_feasible = sum(c.feasible for c in cells)
    if result.computed_cells:
        print(
            f"{len(cells)} cells, {n_feasible} feasible; computed {result.computed_cells} "
            f"cells in {result.wall_s:.1f} s "
            f"({result.computed_cells / result.wall_s:.1f} cells/s)"
        )
    else:
        print(f"{len(cells)} cells, {n_feasible} feasible; all were done already (resumed)")
    planner = sweep_planner(config)
    identity = config.identity()

    def cost_map(sweep_cells, sweep_identity: dict, limits):
        title = f"min joint path length, {sweep_label(sweep_identity)}"
        return plots.plot_cost_map(sweep_cells, title, planner.waypoints.T_slice_tip, *limits)

    label = sweep_label(identity)

    # With a baseline both cost maps share the percentiles of their union (re-drawn there).
    base = read_cells_csv(Path(args.baseline) / "cells.csv") if args.baseline else []
    limits = plots.robust_limits(cells, base)
    figures = [
        (cost_map(cells, identity, limits), "cost_map.png"),
        (plots.plot_reason_map(cells, f"why infeasible, {label}"), "reasons.png"),
    ]
    if config.rotations > 1 or config.planner != "grid":
        title = None if config.planner == "grid" else f"chosen rotation, {label}"
        figures.append(
            (plots.plot_rotation_map(cells, config.rotations, title), "rotation_map.png")
        )
    lines = []
    if args.baseline:
        from rotclone_sim.sweep.summary import saved_by, summarize, sweep_name

        base_config = json.loads((Path(args.baseline) / "manifest.json").read_text())["config"]
        base_map = cost_map(base, base_config, limits)
        print(f"wrote {plots.save(base_map, Path(args.baseline) / 'cost_map.png')}")
        summary = summarize(base, cells, config.step)
        before, after = sweep_name(base_config), sweep_name(identity)
        lines += summary.lines(before, after)
        by = saved_by(before, after)
        only = "with rotation" if by == "rotating" else f"with {after}"
        figures.append((plots.plot_difference_map(base, cells, by, only), "difference_map.png"))
        write_text(out / "summary.json", json.dumps(summary.__dict__, indent=1))
    if args.symmetry:
        from rotclone_sim.sweep.summary import symmetry_rings

        rings = symmetry_rings(planner)
        lines += ["rotational symmetry (best cost over the polar angle):"]
        lines += ["  " + ring.line() for ring in rings]
        figures.append((plots.plot_symmetry(rings), "symmetry.png"))
        rows = ["radius_m,angle_rad,best_cost"]
        for ring in rings:
            for a, c in zip(ring.angles, ring.cost, strict=True):
                rows.append(f"{ring.radius},{a:.12g},{'' if np.isnan(c) else f'{c:.12g}'}")
        write_text(out / "symmetry.csv", "\n".join(rows) + "\n")
    for fig, name in figures:
        _save_figure(fig, out / name)
    if lines:
        write_text(out / "summary.txt", "\n".join(lines) + "\n")
        print("\n".join(lines))


def _add_sweep_flags(p: argparse.ArgumentParser) -> None:
    for name, default in (("xmin", -1.0), ("xmax", 1.0), ("ymin", -1.0), ("ymax", 1.0)):
        p.add_argument(f"--{name}", type=FLOAT, default=default, help=f"grid {name} [m]")
    p.add_argument("--step", type=FLOAT, default=0.025, help="grid spacing [m]")
    _add_planner_flags(p)
    p.add_argument(
        "--workers",
        type=POSITIVE_INT,
        default=None,
        help="processes, 1 up to this machine's cores (default: all cores)",
    )
    p.add_argument("--backend", default="process", choices=sorted(BACKENDS))
    p.add_argument(
        "--out",
        type=_path,
        required=True,
        help="sweep folder (resumed if it exists; locked while a sweep writes it; Ctrl-C "
        "keeps the finished cells and exits 130)",
    )
    p.add_argument(
        "--baseline",
        type=_path,
        default=None,
        help="an unrotated sweep folder: adds the summary and difference map",
    )
    p.add_argument(
        "--symmetry",
        action="store_true",
        help="measure the best cost around circles about the base",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def _sweep_command(args: argparse.Namespace) -> str:
    """The ``rotclone sweep`` command line of these args (flags at their default left out)."""
    import shlex

    parser = argparse.ArgumentParser(add_help=False)
    _add_sweep_flags(parser)
    words = ["rotclone", "sweep"]
    for action in parser._actions:
        value, flag = getattr(args, action.dest), action.option_strings[0]
        if value == action.default:
            continue
        words += [flag] if isinstance(action, argparse._StoreTrueAction) else [flag, str(value)]
    return shlex.join(words)


def _planner_from_args(args: argparse.Namespace):
    from rotclone_sim.planning.tube import TubeSettings

    config = PlannerConfig(rotations=args.rotations, tracker=args.tracker, cost=args.cost)
    tube = {"eps_m": args.eps, "delta_deg": args.delta}
    given = {k: v for k, v in tube.items() if v is not None}
    if given and args.planner != "tube":
        raise ConfigError(f"--eps / --delta: apply to --planner tube, not {args.planner!r}")
    settings = TubeSettings(**given) if args.planner == "tube" else None
    return build_planner(args.demo or DEFAULT_DEMO, config, args.planner, settings)


def _write_json(path: str | Path, doc: dict) -> None:
    import json

    print(f"wrote {write_text(path, json.dumps(doc, indent=1))}")


def _save_figure(fig, path: str | Path) -> None:
    """Save a matplotlib figure atomically (format by suffix) and say so."""
    from rotclone_sim.show.plots import save

    with atomic_path(path) as tmp:
        save(fig, tmp)
    print(f"wrote {path}")


def _cmd_pickup(args: argparse.Namespace) -> None:
    from rotclone_sim.physics.pickup import pickup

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
        f"pickup ({args.tomato}): {result.outcome}, {100 * result.carried_fraction:.0f} % "
        f"of the weight carried; slice {100 * result.slice_height_m:.1f} cm above the board, "
        f"{100 * result.slice_to_tip_m:.1f} cm from the tip; {result.captures} captures, "
        f"{result.slips} slips, {result.tears} tears; real-time factor "
        f"{result.real_time_factor:.2f}"
    )
    if args.out:  # before the video, so a failing video never loses the result
        doc = result.to_json()
        doc.update(
            target_xy=list(plan.target_xy),
            tomato=args.tomato,
            seed=args.seed,
            slice_error_m=args.slice_error,
            rotation_rad=best.rotation_rad,
            cost=best.cost,
        )
        _write_json(args.out, doc)
    if film is not None:
        _write_film(film, args.video, caption(best.rotation_rad, best.cost, args.tomato, result))


def _cmd_strip(args: argparse.Namespace) -> None:
    from rotclone_sim.physics.pickup import pickup
    from rotclone_sim.show.render import write_image
    from rotclone_sim.show.strip import PickupRecorder, render_strip

    plan = _planner_from_args(args).plan((args.x, args.y))
    recorder = PickupRecorder()
    result = pickup(
        plan, tomato=args.tomato, seed=args.seed, slice_error_m=args.slice_error, on_frame=recorder
    )
    print(
        f"pickup ({args.tomato}): {result.outcome}, {100 * result.carried_fraction:.0f} % carried; "
        f"{len(recorder.states)} frames recorded"
    )
    strip = render_strip(recorder, args.frames, args.width, args.height)
    with atomic_path(args.out) as tmp:
        write_image(tmp, strip)
    print(f"wrote {args.out} ({args.frames} x 2 views of {args.width} x {args.height} px)")


def _film(args: argparse.Namespace):
    if not getattr(args, "video", None):
        return None
    from rotclone_sim.show.render import PickupFilm

    return PickupFilm(width=args.width, height=args.height)


def _write_film(film, path: str | Path, caption: str) -> None:
    """Write the film's frames as a video atomically; RenderError if nothing came out."""
    from rotclone_sim.show.render import with_caption, write_video

    with atomic_path(path) as tmp:
        write_video(tmp, with_caption(film.frames, caption), fps=30)
        if not film.frames or tmp.stat().st_size == 0:
            raise RenderError(
                f"{path}: the video came out empty ({len(film.frames)} frames); check "
                "--width/--height and MUJOCO_GL"
            )
    print(f"wrote {path} ({len(film.frames)} frames)")


def _write_comparison(out: Path, doc: dict) -> None:
    import csv
    import io

    _write_json(out / "compare.json", doc)
    table = io.StringIO(newline="")
    writer = csv.DictWriter(table, COMPARISON_COLUMNS, extrasaction="ignore")
    writer.writeheader()
    writer.writerows(doc["rotations"])
    print(f"wrote {write_text(out / 'compare.csv', table.getvalue())}")


def _rotation_progress(progress):
    """The ``on_outcome`` of compare_rotations that reports each rotation's pickup."""

    def report(outcome, total: int) -> None:
        verdict = outcome.result.outcome
        which = "" if outcome.planner == "grid" else f" ({outcome.planner} plan)"
        progress.advance(
            f"rotation {np.degrees(outcome.rotation_rad):.1f} deg{which}: {verdict}", total=total
        )

    return report


def _compare(args: argparse.Namespace, planner, target_xy: tuple[float, float], plan=None):
    """Every feasible rotation's best candidate in physics, and a non-grid plan's own
    path, with a progress line each."""
    from rotclone_sim.physics.rotation_comparison import compare_rotations
    from rotclone_sim.progress import Progress

    with Progress("compare", unit="run") as progress:
        return compare_rotations(
            planner,
            target_xy,
            args.tomato,
            seed=args.seed,
            slice_error_m=args.slice_error,
            workers=args.workers,
            on_outcome=_rotation_progress(progress),
            plan=plan,
        )


def _cmd_compare(args: argparse.Namespace) -> None:
    outcomes = _compare(args, _planner_from_args(args), (args.x, args.y))
    print(format_comparison(outcomes))
    if args.out:
        _write_comparison(Path(args.out), _comparison_doc(args, outcomes))


def _comparison_doc(args: argparse.Namespace, outcomes) -> dict:
    """``comparison_doc`` with the seed and slice error that drew the slice position."""
    doc = comparison_doc((args.x, args.y), args.tomato, outcomes)
    doc.update(seed=args.seed, slice_error_m=args.slice_error)
    return doc


def _cmd_demo(args: argparse.Namespace) -> None:
    """The main job: plan, compare the rotations in physics, film the best, print tables."""
    import time

    from rotclone_sim.physics.pickup import pickup
    from rotclone_sim.show.plots import plot_plan

    t0 = time.perf_counter()
    out = Path(args.out)
    planner = _planner_from_args(args)
    plan = planner.plan((args.x, args.y))
    print(format_plan_table(plan))
    _write_json(out / "plan.json", plan.to_json())
    fig = plot_plan(plan, planner.world_tip_poses(plan.target_xy), planner.T_tip_flange)
    _save_figure(fig, out / "plan.png")
    if plan.best is None:
        return
    outcomes = _compare(args, planner, plan.target_xy, plan)
    print(format_comparison(outcomes))
    _write_comparison(out, _comparison_doc(args, outcomes))
    film = _film(args)
    try:
        result = pickup(
            plan, tomato=args.tomato, seed=args.seed, slice_error_m=args.slice_error, on_frame=film
        )
    finally:
        film.close()
    _write_film(
        film,
        out / "pickup.mp4",
        caption(plan.best.rotation_rad, plan.best.cost, args.tomato, result),
    )
    print(f"demo done in {time.perf_counter() - t0:.0f} s")


def _cmd_regress(args: argparse.Namespace) -> None:
    from rotclone_sim.physics import regression as regress
    from rotclone_sim.progress import Progress

    indices = (
        list(range(len(regress.LOCATIONS)))
        if args.subset is None
        else regress.subset_indices(args.subset)
    )

    def report(row, total: int) -> None:
        verdict = row.outcome
        progress.advance(f"location {row.index} ({row.tomato}): {verdict}", total=total)

    with Progress("regress", unit="run") as progress:
        rows = regress.run_set(indices, workers=args.workers, on_row=report)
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


def _cmd_robustness(args: argparse.Namespace) -> None:
    from rotclone_sim.physics.robustness import RobustnessConfig, run_robustness

    config = RobustnessConfig(per_level=args.per_level, quick=args.quick)
    try:
        result = run_robustness(config, Path(args.out), workers=args.workers)
    except KeyboardInterrupt:
        print(f"interrupted; finished runs are in {args.out}, rerun to resume", file=sys.stderr)
        raise SystemExit(130) from None
    from rotclone_sim.show.plots import plot_robustness

    plot_robustness(result.out_dir, config, result.rates)
    for r in result.rates:
        unstable = r.outcomes.get("unstable", 0)
        print(
            f"{r.factor:14s} {r.level:7g} {r.preset:4s}: {r.successes}/{r.n} held, 95 % Wilson "
            f"[{r.low:.2f}, {r.high:.2f}]" + (f", {unstable} unstable" if unstable else "")
        )
    print(
        f"computed {result.computed} runs in {result.wall_s:.0f} s; wrote rates.csv, "
        f"rates.json and the figures to {result.out_dir}"
    )


def _cmd_planners(args: argparse.Namespace) -> None:
    from rotclone_sim.cli.planners import cmd_planners

    cmd_planners(args)


def _cmd_strategies(args: argparse.Namespace) -> None:
    from rotclone_sim.physics import strategies as st
    from rotclone_sim.progress import Progress

    out = Path(args.out)

    def report(row: dict, done: int, total: int) -> None:
        progress.advance(
            f"{row['strategy']} {row['tomato']} trial {row['trial']}: {row['outcome']}",
            n=done - progress.count,  # a resumed run starts at the trials already done
            total=total,
        )

    with Progress("strategies", unit="trial") as progress:
        rows = st.run_population(
            out, args.trials, hold_s=args.hold, workers=args.workers, on_row=report
        )
    table = st.comparison_markdown(rows)
    print(table, end="")
    write_text(out / "comparison.md", table)
    print(f"wrote {out / 'trials.jsonl'}, {out / 'comparison.md'}")


def _cmd_report(args: argparse.Namespace) -> None:
    from rotclone_sim.show.report import build_report

    folder = Path(args.dir)
    if not folder.is_dir():
        raise RotcloneError(f"{folder}: not a folder")
    out = Path(args.out) if args.out else folder / "report.html"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(build_report(folder))
    print(f"wrote {out}")


def _add_physics_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument("--x", type=FLOAT, default=0.45, help="slice centre x [m]")
    p.add_argument("--y", type=FLOAT, default=0.10, help="slice centre y [m]")
    _add_planner_flags(p)
    p.add_argument("--tomato", default="firm", choices=sorted(PRESETS))
    p.add_argument(
        "--seed", type=SEED, default=0, help="seed of the slice position error (default 0)"
    )
    p.add_argument(
        "--slice-error",
        type=DISTANCE,
        default=0.0,
        help="distance of the real slice from the target [m]",
    )
    p.add_argument("--workers", type=POSITIVE_INT, default=2, help="processes for physics runs")
    p.add_argument("--width", type=POSITIVE_INT, default=640, help="video view width [px]")
    p.add_argument("--height", type=POSITIVE_INT, default=480, help="video view height [px]")


def _add_stills_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", type=_path, default="results/stills", help="output folder")
    p.add_argument("--width", type=POSITIVE_INT, default=640, help="image width [px]")
    p.add_argument("--height", type=POSITIVE_INT, default=480, help="image height [px]")


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog="rotclone", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    commands: dict[str, tuple[Callable[[argparse.Namespace], None], str]] = {
        "assets": (_cmd_assets, "write the procedural meshes and the slice texture"),
        "meshes": (_cmd_meshes, "fetch and convert the real UR5 meshes (ur_description, BSD-3)"),
        "scenes": (_cmd_scenes, "export scenes/fork.xml and scenes/<robot>_tomato.xml"),
        "record-demos": (_cmd_record_demos, "re-record the shipped Niryo One demonstrations"),
        "stills": (_cmd_stills, "render a picture of each composed scene"),
        "plan": (_cmd_plan, "plan the cloned pickup for one slice location"),
        "sweep": (_cmd_sweep, "plan over a grid of slice locations; figures and summary"),
        "pickup": (_cmd_pickup, "plan one location and run the pickup in physics"),
        "compare": (_cmd_compare, "run every feasible rotation's plan in physics"),
        "regress": (_cmd_regress, "success-rate regression set against the baseline"),
        "robustness": (_cmd_robustness, "success rate against one factor at a time"),
        "demo": (_cmd_demo, "the main job: plan, compare rotations in physics, video"),
        "strip": (_cmd_strip, "a pickup as one picture: N moments, close view above side view"),
        "strategies": (_cmd_strategies, "VS / TV / TA / pierce-tilt-lift against Feng et al."),
        "planners": (_cmd_planners, "every planner on the same cells: maps, series, physics"),
        "report": (_cmd_report, "one self-contained HTML page of a sweep/regress/demo folder"),
    }
    for name, (func, help_text) in commands.items():
        p = sub.add_parser(name, help=help_text)
        p.set_defaults(func=func)
        if name == "stills":
            _add_stills_flags(p)
        elif name == "meshes":
            p.add_argument(
                "--download-dir",
                type=_path,
                default="~/.cache/rotclone_sim",
                help="where pip downloads the rtb-data archive (kept for later runs)",
            )
            p.add_argument(
                "--overlay", type=_path, default=None, help="folder for the overlay pictures"
            )
        elif name == "plan":
            _add_plan_flags(p)
        elif name == "sweep":
            _add_sweep_flags(p)
        elif name in ("pickup", "compare", "demo", "strip"):
            _add_physics_flags(p)
            if name == "strip":
                p.add_argument(
                    "--out", type=_path, default="results/strip/pickup_strip.png", help="PNG"
                )
                p.add_argument("--frames", type=POSITIVE_INT, default=6, help="moments (columns)")
                p.set_defaults(width=320, height=240)
            elif name == "pickup":
                p.add_argument("--video", type=_path, default=None, help="write an MP4 here")
                p.add_argument("--out", type=_path, default=None, help="write the result JSON here")
            elif name == "compare":
                p.add_argument(
                    "--out", type=_path, default=None, help="folder for compare.json/.csv"
                )
            else:
                p.add_argument("--out", type=_path, default="results/demo", help="output folder")
                p.set_defaults(video=True)
        elif name == "regress":
            p.add_argument(
                "--subset",
                type=POSITIVE_INT,
                default=None,
                help="run only this many locations (1 up to the set's size), spread over the set",
            )
            p.add_argument("--workers", type=POSITIVE_INT, default=2, help="processes")
            p.add_argument(
                "--update-baseline",
                action="store_true",
                help="write this run's rates as the new baseline first",
            )
            p.add_argument("--out", type=_path, default=None, help="folder for regress.json")
        elif name == "robustness":
            p.add_argument("--out", type=_path, default="results/robustness", help="folder")
            p.add_argument(
                "--per-level", type=POSITIVE_INT, default=4, help="runs per level and preset"
            )
            p.add_argument(
                "--quick", action="store_true", help="two levels per factor (the extremes)"
            )
            p.add_argument("--workers", type=POSITIVE_INT, default=2, help="processes")

        elif name == "strategies":
            p.add_argument("--out", type=_path, default="results/strategies", help="output folder")
            p.add_argument(
                "--trials", type=POSITIVE_INT, default=30, help="trials per strategy and preset"
            )
            p.add_argument(
                "--hold",
                type=DISTANCE,
                default=5.0,
                help="hold after the motion [s] (the study: 5 s on the fork after lift-off)",
            )
            p.add_argument("--workers", type=POSITIVE_INT, default=1, help="processes")
        elif name == "planners":
            p.add_argument("--out", type=_path, default="results/planners", help="folder")
            p.add_argument(
                "--quick", action="store_true", help="CI size: maps at 0.5 m, 6 series cells"
            )
            p.add_argument("--no-physics", action="store_true", help="plans and maps only")
            p.add_argument("--workers", type=POSITIVE_INT, default=2, help="processes")
        elif name == "report":
            p.add_argument(
                "dir", type=_path, help="a sweep, regress, compare or demo output folder"
            )
            p.add_argument(
                "--out", type=_path, default=None, help="the HTML file (default DIR/report.html)"
            )
    return parser


def _check_paths(args: argparse.Namespace) -> None:
    """Refuse bad output paths (and a sweep baseline without cells) before any work."""
    for flag, kind, suffixes in OUTPUTS.get(args.command, ()):
        value = getattr(args, flag.removeprefix("--").replace("-", "_"), None)
        if value is None:
            continue
        if kind == "folder":
            check_folder(value, flag)
        else:
            check_file(value, flag, suffixes)
    baseline = getattr(args, "baseline", None)
    if baseline is not None and not (Path(baseline) / "cells.csv").is_file():
        raise ConfigError(
            f"--baseline {baseline}: no cells.csv in it; give the folder of a finished sweep"
        )


OUTPUTS: dict[str, tuple[tuple[str, str, tuple[str, ...]], ...]] = {
    "stills": (("--out", "folder", ()),),
    "meshes": (("--overlay", "folder", ()), ("--download-dir", "folder", ())),
    "plan": (("--out", "file", ()), ("--plot", "file", PLOT_SUFFIXES)),
    "sweep": (("--out", "folder", ()),),
    "pickup": (("--out", "file", ()), ("--video", "file", VIDEO_SUFFIXES)),
    "compare": (("--out", "folder", ()),),
    "demo": (("--out", "folder", ()),),
    "strip": (("--out", "file", (".png",)),),
    "regress": (("--out", "folder", ()),),
    "robustness": (("--out", "folder", ()),),
    "strategies": (("--out", "folder", ()),),
    "planners": (("--out", "folder", ()),),
}
"""Each command's output flags: kind ('file' or 'folder') and accepted suffixes."""


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; a user error prints one line and returns 2."""
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:  # argparse: --help (0) or a one-line error (2)
        return int(exc.code or 0)
    try:
        _check_paths(args)
        if (
            args.command in ("demo", "stills", "strip")
            or getattr(args, "video", None)
            or getattr(args, "overlay", None)
        ):
            ensure_gl_backend()  # fail before any work when nothing can render
        args.func(args)
    except RotcloneError as exc:
        print(f"rotclone {args.command}: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
