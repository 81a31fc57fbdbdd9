"""Plan one slice, run the pickup in physics and save a two-view MP4 of it.

Run: python examples/pickup_video.py [OUT.mp4] [--width 640] [--height 480]
"""

from __future__ import annotations

import argparse
from pathlib import Path

from rotclone_sim import PlannerConfig, build_planner, pickup
from rotclone_sim.constants import DEFAULT_DEMO
from rotclone_sim.show.render import PickupFilm, write_video


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", default="results/examples/pickup.mp4", help="MP4")
    parser.add_argument("--width", type=int, default=640, help="width of each view [px]")
    parser.add_argument("--height", type=int, default=480, help="height of each view [px]")
    parser.add_argument("--tomato", default="firm", help="tomato preset")
    args = parser.parse_args()

    plan = build_planner(DEFAULT_DEMO, PlannerConfig()).plan((0.45, 0.10))
    film = PickupFilm(width=args.width, height=args.height)
    try:
        result = pickup(plan, tomato=args.tomato, on_frame=film)
    finally:
        film.close()
    path = write_video(Path(args.out), film.frames, fps=30)
    print(
        f"pickup: {result.outcome}, {100 * result.carried_fraction:.0f} % of the weight "
        f"carried; wrote {path} ({len(film.frames)} frames)"
    )


if __name__ == "__main__":
    main()
