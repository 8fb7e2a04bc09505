"""``reactive-gest run MODULE --broker ADDR``: one module as its own process."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ..avatar import Avatar, load_avatar
from ..compiler.rest import rest_tracks
from ..modules.curve import Curve, CurveError, is_loopback
from ..modules.gateway import GatewayModule
from ..modules.pose import PoseModule
from ..modules.recorder import RecorderModule
from ..modules.rtc import RtcModule
from ..modules.sms import ArmModule, HandModule
from ..motion import write_motion
from ..runtime.module import Module
from ..runtime.process import run_module_process

MODULES = ("rtc", "left-arm", "right-arm", "left-hand", "right-hand", "pose", "recorder", "gateway")


class FileRecorder(RecorderModule):
    """The recorder, writing its motion file when it stops."""

    def __init__(self, avatar: Avatar, path: Path, rate: float) -> None:
        super().__init__(avatar)
        self.path, self.rate = path, rate

    async def on_stop(self) -> None:
        if self.poses:
            write_motion(self.path, self.motion("", self.rate))


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "run",
        help="run one module as its own process",
        description="Run MODULE and join the engine at the broker ADDR (see 'reactive-gest "
        "broker'); SIGTERM or Ctrl-C makes it leave cleanly.",
    )
    parser.add_argument("module", choices=MODULES, metavar="MODULE", help=", ".join(MODULES))
    parser.add_argument("--broker", required=True, metavar="ADDR")
    parser.add_argument("--bind", metavar="ADDR", help="gateway: where commands come in")
    parser.add_argument("--output", metavar="OUT.npz", help="recorder: the motion file")
    parser.add_argument("--rate", type=float, default=100.0, help="recorder: the clock's rate")
    parser.add_argument("--height", type=float, default=1.75, metavar="M")
    parser.add_argument("--dominant", choices=("right", "left"), default="right")
    parser.add_argument("--curve-keys", metavar="DIR", help="CURVE client keys for the broker")
    parser.set_defaults(run=run)


def factory(args: argparse.Namespace) -> Callable[[], Module] | str:
    """What builds the module (in the process that runs it), or what is wrong."""
    name: str = args.module
    if name == "recorder" and not args.output:
        return "the recorder needs --output OUT.npz"
    if name == "gateway" and not args.bind:
        return "the gateway needs --bind ADDR (its command address)"
    if name == "gateway" and not args.curve_keys and not is_loopback(args.bind):
        return f"{args.bind} is not a loopback address: give --curve-keys DIR"

    def build() -> Module:
        avatar = load_avatar(args.height, args.dominant)
        side = name.partition("-")[0]
        if name == "rtc":
            return RtcModule(rest_tracks(avatar))
        if name.endswith("-arm"):
            return ArmModule(avatar, side)  # type: ignore[arg-type]
        if name.endswith("-hand"):
            return HandModule(avatar, side)  # type: ignore[arg-type]
        if name == "pose":
            return PoseModule(avatar)
        if name == "recorder":
            return FileRecorder(avatar, Path(args.output), args.rate)
        curve = Curve.from_folder(args.curve_keys, serving=True) if args.curve_keys else None
        return GatewayModule(avatar, args.bind, curve=curve)

    return build


def run(args: argparse.Namespace) -> int:
    build = factory(args)
    if isinstance(build, str):
        print(f"error: {build}", file=sys.stderr)
        return 2
    try:
        security = Curve.from_folder(args.curve_keys, serving=False) if args.curve_keys else None
    except CurveError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return run_module_process(build, args.broker, security=security)
