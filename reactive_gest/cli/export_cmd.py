"""``reactive-gest export``: a motion file to BVH (Blender, MotionBuilder)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from .motion_args import add_motion, fail, load_motion


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "export",
        help="export a motion as BVH",
        description="Export a motion file as BVH: the avatar's hierarchy (joints named as "
        "its frames), offsets in the rest pose, Y up, centimetres.",
    )
    add_motion(parser)
    parser.add_argument("-o", "--output", type=Path, required=True, metavar="FILE.bvh")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..motion import MotionFileError
    from ..visualizer.bvh import write_bvh

    if args.output.suffix.lower() != ".bvh":
        return fail(f"{args.output}: the export is written as .bvh")
    motion = load_motion(args.motion)
    if motion is None:
        return 1
    try:
        write_bvh(args.output, motion)
    except (MotionFileError, OSError) as exc:
        return fail(str(exc))
    print(f"wrote {args.output} ({motion.frames} frames)")
    return 0
