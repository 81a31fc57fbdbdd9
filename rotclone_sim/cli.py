"""The ``rotclone`` command line: each subcommand parses flags and calls the library."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from rotclone_sim.errors import RotcloneError
from rotclone_sim.robots import ASSETS_DIR, SCENES_DIR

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


def _cmd_stills(args: argparse.Namespace) -> None:
    import mujoco

    from rotclone_sim.render import FrameRenderer, write_image

    out = Path(args.out)
    for robot in COMPOSED_ROBOTS:
        model = mujoco.MjModel.from_xml_path(str(SCENES_DIR / f"{robot}_tomato.xml"))
        data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
        mujoco.mj_forward(model, data)
        with FrameRenderer(model, args.width, args.height) as renderer:
            for camera in ("side", "pickup"):
                print(
                    write_image(out / f"{robot}_tomato_{camera}.png", renderer.render(data, camera))
                )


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
    }
    for name, (func, help_text) in commands.items():
        p = sub.add_parser(name, help=help_text)
        p.set_defaults(func=func)
        if name == "stills":
            _add_stills_flags(p)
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
