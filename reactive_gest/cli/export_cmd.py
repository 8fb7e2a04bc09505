"""``reactive-gest export``: a motion file to BVH (Blender, MotionBuilder) or glTF 2.0
(three.js, Blender, game engines)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from .motion_args import add_motion, fail, load_motion


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "export",
        help="export a motion as BVH or glTF (.glb, .gltf)",
        description="Export a motion file as BVH (the avatar's hierarchy, joints named as "
        "its frames, offsets in the rest pose, Y up, centimetres) or as glTF 2.0 (.glb, or "
        ".gltf with its data inline: the character's mesh on nodes named as the avatar's "
        "frames, one animation at the motion's own rate, the captions as markers).",
    )
    add_motion(parser)
    parser.add_argument("-o", "--output", type=Path, required=True, metavar="FILE.bvh|.glb|.gltf")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..motion import MotionFileError

    suffix = args.output.suffix.lower()
    if suffix not in (".bvh", ".glb", ".gltf"):
        return fail(f"{args.output}: the export is written as .bvh, .glb or .gltf")
    motion = load_motion(args.motion)
    if motion is None:
        return 1
    try:
        if suffix == ".bvh":
            from ..visualizer.bvh import write_bvh

            write_bvh(args.output, motion)
        else:
            from ..visualizer.gltf import write_gltf

            write_gltf(args.output, motion)
    except (MotionFileError, OSError, ValueError) as exc:
        return fail(str(exc))
    print(f"wrote {args.output} ({motion.frames} frames)")
    return 0
