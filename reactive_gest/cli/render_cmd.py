"""``reactive-gest render``: a motion file to a video, a GIF, a contact sheet or PNG frames."""

from __future__ import annotations

import argparse
import re
from pathlib import Path
from typing import Any

from .motion_args import add_motion, fail, load_motion


def _size(text: str) -> tuple[int, int]:
    match = re.fullmatch(r"(\d{1,5})x(\d{1,5})", text)
    if not match:
        raise argparse.ArgumentTypeError(f"size {text!r} is not WIDTHxHEIGHT, e.g. 640x480")
    return int(match[1]), int(match[2])


def register(sub: Any) -> None:
    from ..visualizer.camera import CAMERAS

    parser = sub.add_parser(
        "render",
        help="render a motion to .mp4, .gif, .png (contact sheet) or a folder of frames",
        description="Render a motion file offscreen. OUT ending in .mp4 or .gif is a video, "
        ".png a contact sheet of key frames labelled with sign names and times, anything "
        "else a folder of PNG frames.",
    )
    add_motion(parser)
    parser.add_argument("-o", "--output", type=Path, required=True, metavar="OUT")
    parser.add_argument("--size", type=_size, default=(640, 480), metavar="WxH",
                        help="frame size in pixels (640x480)")  # fmt: skip
    parser.add_argument("--fps", type=float, default=25.0, help="video frames per second (25)")
    parser.add_argument("--camera", choices=CAMERAS, default="front", help="view (front)")
    parser.add_argument("--no-trail", action="store_true", help="do not draw the hands' trails")
    parser.add_argument("--no-captions", action="store_true", help="do not caption the signs")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..visualizer.frames import FrameOptions
    from ..visualizer.motion_file import MotionFileError
    from ..visualizer.render import output_kind, render_motion

    try:
        output_kind(args.output)
    except ValueError as exc:
        return fail(str(exc))
    motion = load_motion(args.motion)
    if motion is None:
        return 1
    width, height = args.size
    options = FrameOptions(width, height, args.camera, not args.no_trail, not args.no_captions)
    try:
        result = render_motion(motion, args.output, options, args.fps, progress=True)
    except (ValueError, MotionFileError, OSError, RuntimeError) as exc:
        return fail(str(exc))
    what = "stills" if result.kind == "sheet" else "frames"
    print(f"wrote {result.path} ({result.frames} {what})")
    return 0
