"""``reactive-gest render``: QSL (performed offline) or a motion file to a video, a GIF, a
contact sheet or PNG frames."""

from __future__ import annotations

import argparse
import asyncio
import re
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .bml_args import add_bml_args, is_bml, perform_bml_files
from .common import has_display
from .motion_args import fail, load_motion
from .performing import add_performance_args, prepare_from

if TYPE_CHECKING:
    import numpy as np

    from ..motion import Motion
    from ..visualizer.frames import FrameOptions


#: A sound track: 16-bit mono samples and their rate.
Sound = tuple["np.ndarray", int]


def _size(text: str) -> tuple[int, int]:
    match = re.fullmatch(r"(\d{1,5})x(\d{1,5})", text)
    if not match:
        raise argparse.ArgumentTypeError(f"size {text!r} is not WIDTHxHEIGHT, e.g. 640x480")
    return int(match[1]), int(match[2])


#: The camera presets (visualizer.camera.CAMERAS), named here so that building the parser
#: does not import the visualizer.
CAMERAS = ("front", "three-quarter", "side", "top")


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "render",
        help="render QSL or a motion to .mp4, .gif, .png (contact sheet), .glb or PNG frames",
        description="Render offscreen what FILE performs (simulated first, as `simulate` "
        "does) or a motion file (MOTION.npz). OUT ending in .mp4 or .gif is a video, .png a "
        "contact sheet of key frames labelled with sign names and times, .glb or .gltf a "
        "glTF 2.0 scene (the character animated at the motion's own rate), anything else a "
        "folder of PNG frames; -o may be given several times.",
    )
    add_performance_args(parser, motion=True)
    add_bml_args(parser)
    parser.add_argument("-o", "--output", type=Path, action="append", required=True, metavar="OUT")
    parser.add_argument("--rate", type=float, default=100.0, metavar="HZ",
                        help="simulation ticks per second (100)")  # fmt: skip
    parser.add_argument("--size", type=_size, default=(640, 480), metavar="WxH",
                        help="frame size in pixels (640x480)")  # fmt: skip
    parser.add_argument("--fps", type=float, default=25.0, help="video frames per second (25)")
    parser.add_argument("--camera", choices=CAMERAS, default="front", help="view (front)")
    parser.add_argument("--no-trail", action="store_true", help="do not draw the hands' trails")
    parser.add_argument("--no-captions", action="store_true", help="do not caption the signs")
    parser.add_argument(
        "--targets", action="store_true", help="draw the current target as a sphere of its accuracy"
    )
    parser.add_argument(
        "--show", action="store_true",
        help="then replay the motion in a window (skipped, saying so, without a display)",
    )  # fmt: skip
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..motion import MotionFileError
    from ..visualizer.frames import FrameOptions
    from ..visualizer.render import output_kind, render_motion
    from ..visualizer.targets import motion_targets

    try:
        for out in args.output:
            output_kind(out)
    except ValueError as exc:
        return fail(str(exc))
    motion, sound = _motion(args)
    if motion is None:
        return 1
    width, height = args.size
    targets = motion_targets(motion) if args.targets else ()
    options = FrameOptions(
        width, height, args.camera, not args.no_trail, not args.no_captions, targets
    )
    for out in args.output:
        try:
            out.parent.mkdir(parents=True, exist_ok=True)
            result = render_motion(motion, out, options, args.fps, progress=True)
            if sound is not None and result.kind == "mp4":
                from ..visualizer.audio import add_audio

                add_audio(result.path, *sound)
        except (ValueError, MotionFileError, OSError, RuntimeError) as exc:
            return fail(str(exc))
        what = "stills" if result.kind == "sheet" else "frames"
        print(f"wrote {result.path} ({result.frames} {what})")
    if args.show:
        show(motion, options)
    return 0


def show(motion: Motion, options: FrameOptions) -> None:
    """Replay ``motion`` in a window where a display exists; else say it was skipped."""
    if not has_display():
        print("no display: skipped showing the motion in a window")
        return
    from ..visualizer.frames import avatar_for
    from ..visualizer.replay import replay
    from ..visualizer.viewer import PoseViewer

    try:
        viewer = PoseViewer(avatar_for(motion), options, visible=True, title="reactive-gest")
    except (ImportError, RuntimeError, ValueError) as exc:
        print(f"could not open a window ({exc}): skipped showing the motion")
        return
    try:
        replay(motion, viewer)
    except KeyboardInterrupt:
        pass
    finally:
        viewer.close()


def _motion(args: argparse.Namespace) -> tuple[Motion | None, Sound | None]:
    """The motion file given, or the performance of the QSL (or .score, or BML) files
    given; and the speech to put in a video, if any."""
    if len(args.files) == 1 and Path(args.files[0]).suffix == ".npz":
        return load_motion(Path(args.files[0])), None
    if is_bml(args.files):
        performed = perform_bml_files(args)
        if performed is None:
            return None, None
        return performed.motion, performed.speech()
    from ..modules.assembly import simulate

    prepared = prepare_from(args)
    if prepared is None or prepared.score is None:
        return None, None
    return asyncio.run(simulate(prepared.score, prepared.avatar, args.rate)), None
