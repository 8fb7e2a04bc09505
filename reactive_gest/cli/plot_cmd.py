"""``reactive-gest plot``: hand speed profiles, the description timeline and 3-D hand paths."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from .motion_args import add_motion, fail, load_motion


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "plot",
        help="plot a motion's hand speeds, timeline and paths",
        description="Plot the palms' speed profiles with the description timeline under "
        "them, and the palms' 3-D paths, as a PNG.",
    )
    add_motion(parser)
    parser.add_argument("-o", "--output", type=Path, required=True, metavar="FILE.png")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..visualizer.plots import plot_motion

    if args.output.suffix.lower() != ".png":
        return fail(f"{args.output}: the plot is written as .png")
    motion = load_motion(args.motion)
    if motion is None:
        return 1
    try:
        plot_motion(motion, args.output)
    except OSError as exc:
        return fail(str(exc))
    print(f"wrote {args.output}")
    return 0
