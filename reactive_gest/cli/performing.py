"""Arguments and reporting shared by the commands that perform: compile, estimate, simulate,
render."""

from __future__ import annotations

import argparse
import sys

from ..compiler.pipeline import Prepared, prepare

#: Diagnostics printed per run; the rest are counted.
SHOWN = 100


def add_performance_args(parser: argparse.ArgumentParser, motion: bool = False) -> None:
    what = "QSL files (what the last one performs is played), or one .score file"
    parser.add_argument(
        "files",
        nargs="+",
        metavar="FILE",
        help=what + (", or one motion file (.npz)" if motion else ""),
    )
    parser.add_argument(
        "--lexicon",
        action="append",
        default=[],
        metavar="DIR",
        help="a folder of QSL files whose descriptions the files may name (repeatable)",
    )
    parser.add_argument("--play", metavar="ID", help="perform this description instead")
    parser.add_argument(
        "--height", type=float, default=1.75, metavar="M", help="the avatar's height (m)"
    )
    parser.add_argument(
        "--dominant",
        choices=("right", "left"),
        default="right",
        help="the dominant hand (the arm of elementary gestures that name none)",
    )


def prepare_from(args: argparse.Namespace) -> Prepared | None:
    """The Score of the command line's input; prints diagnostics; None on errors."""
    if not 1.0 <= args.height <= 2.5:
        print(f"error: --height {args.height} is outside 1.0 to 2.5 m", file=sys.stderr)
        return None
    prepared = prepare(args.files, args.lexicon, args.play, args.height, args.dominant)
    for d in prepared.diagnostics[:SHOWN]:
        print(prepared.render(d), file=sys.stderr)
    hidden = len(prepared.diagnostics) - SHOWN
    if hidden > 0:
        print(f"... and {hidden} more", file=sys.stderr)
    if prepared.score is None or prepared.errors:
        n = len(prepared.errors)
        print(f"failed: {n} error{'s' * (n != 1)}", file=sys.stderr)
        return None
    return prepared
