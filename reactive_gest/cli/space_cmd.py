"""``reactive-gest space``: the sign space of the avatar as a picture or as tables."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from ..avatar import SignSpace
from .avatar_cmd import add_body_options, load_or_report


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "space",
        help="picture or tables of the sign space",
        description="Draw the sign space around the avatar (front, side and top views), "
        "or print its directions, distances and body locations with coordinates.",
    )
    add_body_options(parser)
    parser.add_argument("--side", choices=("right", "left"), help="acting arm (the dominant)")
    what = parser.add_mutually_exclusive_group(required=True)
    what.add_argument("--plot", type=Path, metavar="FILE.png", help="write the picture")
    what.add_argument("--table", action="store_true", help="print Markdown tables")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    avatar = load_or_report(args)
    if avatar is None:
        return 1
    space = SignSpace(avatar)
    side = args.side or avatar.dominant
    if args.table:
        from ..avatar.space_table import body_table, space_table

        print("\n".join(space_table(space, side)))
        print()
        print("\n".join(body_table(space, side)))
        return 0
    if args.plot.suffix.lower() != ".png":
        print(
            f"error: {args.plot}: the picture is written as PNG (use a .png name)", file=sys.stderr
        )
        return 2
    from ..avatar.space_plot import plot_space

    try:
        plot_space(space, args.plot, side)
    except OSError as exc:
        print(f"error: {args.plot}: cannot write ({exc.strerror})", file=sys.stderr)
        return 1
    print(f"wrote {args.plot}")
    return 0
