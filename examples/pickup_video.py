"""A pickup from Python: plan one slice, run it in physics and save a two-view MP4 (the
study that ``rotclone pickup`` runs).

Run: python examples/pickup_video.py [OUT.mp4] [--width 640] [--height 480] [--tomato firm]
"""

from __future__ import annotations

import argparse
from pathlib import Path

from rotclone_sim.studies import FilmConfig, PickupConfig, run_pickup_study


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", default="results/examples/pickup.mp4", help="MP4")
    parser.add_argument("--width", type=int, default=640, help="width of each view [px]")
    parser.add_argument("--height", type=int, default=480, help="height of each view [px]")
    parser.add_argument("--tomato", default="firm", help="a preset or a .json slice file")
    args = parser.parse_args()

    config = PickupConfig(x=0.45, y=0.10, tomato=args.tomato)
    film = FilmConfig(width=args.width, height=args.height)
    result = run_pickup_study(config, video=Path(args.out), film=film)
    print(result.text)
    print(f"pickup: {result.result.outcome}; wrote {result.written[0]}")


if __name__ == "__main__":
    main()
