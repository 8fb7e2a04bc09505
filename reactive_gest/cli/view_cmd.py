"""``reactive-gest view``: a window that follows the pose stream of a running `serve`."""

from __future__ import annotations

import argparse
import signal
import sys
from pathlib import Path
from typing import Any

from ..modules.service import DEFAULT_BIND, plan
from ..runtime.address import AddressError, BrokerAddress
from .common import has_display
from .live_args import add_curve
from .render_cmd import CAMERAS, _size


def default_streams() -> str:
    """The streams address of a `serve` started with its default ``--bind``."""
    return BrokerAddress.parse(plan(DEFAULT_BIND)[1]).subscribe


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "view",
        help="show the live engine's avatar in a window",
        description="Follow the pose stream of a running `reactive-gest serve` (local or "
        "remote) in an open3d window, drawing the newest pose each frame, with the running "
        "signs as captions (printed too). Survives the engine's restart; closing the window "
        "or Ctrl-C stops it. Without a display, --offscreen N draws N frames to PNG files.",
    )
    parser.add_argument(
        "--broker", "--connect", dest="broker", default=default_streams(), metavar="ADDR",
        help=f"the streams address `serve` prints (default {default_streams()})",
    )  # fmt: skip
    add_curve(parser)
    parser.add_argument(
        "--offscreen", type=int, metavar="N",
        help="no window: draw N frames into --output as PNGs, then stop",
    )  # fmt: skip
    parser.add_argument("-o", "--output", type=Path, default=Path("view-frames"), metavar="DIR",
                        help="where --offscreen writes (view-frames)")  # fmt: skip
    parser.add_argument("--size", type=_size, default=(640, 480), metavar="WxH")
    parser.add_argument("--camera", choices=CAMERAS, default="front")
    parser.add_argument("--no-trail", action="store_true", help="do not draw the hands' trails")
    parser.add_argument("--height", type=float, default=1.75, metavar="M",
                        help="the signer's height, as `serve` was given it (1.75)")  # fmt: skip
    parser.add_argument("--dominant", choices=("right", "left"), default="right")
    parser.set_defaults(run=run)


def _address(text: str) -> str:
    """The subscribe endpoint in ADDR (a broker's ``PUBLISH,SUBSCRIBE`` pair names it second)."""
    address = text.rpartition(",")[2]
    if not address.startswith(("tcp://", "ipc://")):
        raise AddressError(f"--broker {text!r} is not tcp://HOST:PORT or ipc://PATH")
    return address


def run(args: argparse.Namespace) -> int:
    if args.offscreen is None and not has_display():
        print(
            "error: no display (DISPLAY and WAYLAND_DISPLAY are unset): cannot open the viewer "
            "window; --offscreen N draws N frames to PNG files instead",
            file=sys.stderr,
        )
        return 1
    from ..avatar import load_avatar
    from ..modules.curve import Curve, CurveError
    from ..visualizer.frames import FrameOptions
    from ..visualizer.live_feed import FeedError, PoseFeed
    from ..visualizer.live_view import FrameSink, LiveView
    from ..visualizer.viewer import PoseViewer

    try:
        address = _address(args.broker)
        curve = Curve.from_folder(args.curve_keys, serving=False) if args.curve_keys else None
        sink = FrameSink(args.output, args.offscreen) if args.offscreen is not None else None
        avatar = load_avatar(args.height, args.dominant)
        feed = PoseFeed(address, len(avatar.joint_names), curve=curve)
    except (AddressError, CurveError, FeedError, OSError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    stopping: list[int] = []

    def stop_on(signum: int, _frame: Any) -> None:
        stopping.append(signum)

    previous = {s: signal.signal(s, stop_on) for s in (signal.SIGINT, signal.SIGTERM)}
    width, height = args.size
    options = FrameOptions(width, height, args.camera, not args.no_trail, True)
    try:
        viewer = PoseViewer(avatar, options, visible=sink is None, title="reactive-gest view")
    except (ImportError, RuntimeError, ValueError) as exc:
        feed.close()
        print(f"error: {exc}", file=sys.stderr)
        return 1
    print(f"viewing {address}", flush=True)
    view = LiveView(viewer, feed.start(), sink=sink,
                    on_caption=lambda text: print(f"caption {text}", flush=True))  # fmt: skip
    try:
        view.run(stop=lambda: bool(stopping))
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
        feed.close()
        viewer.close()
        if sink is not None:
            sink.close()
    print(f"stopped: drew {viewer.drawn} poses of {feed.received} received "
          f"({feed.slot.skipped} skipped, {feed.restarts} restarts)", flush=True)  # fmt: skip
    return 0
