"""``reactive-gest broker``: the bus and the clock, for modules that run as processes."""

from __future__ import annotations

import argparse
import asyncio
import sys
from typing import Any

from ..modules.curve import CurveError
from ..modules.service import security_for
from ..runtime.address import AddressError
from ..runtime.clock import RealTimeClock
from ..runtime.engine import Engine
from ..runtime.errors import RuntimeFailure
from .live_args import add_bind, add_rate, rate_ok, stop_on_signals

CHUNK = 10


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "broker",
        help="run the bus and the clock for modules in other processes",
        description="Listen at ADDR (tcp://HOST:PORT uses PORT and PORT + 1, ipc://PATH "
        "uses PATH.in and PATH.out) and drive the real-time clock; start modules with "
        "'reactive-gest run MODULE --broker ADDR'. A module that goes silent is reported "
        "on the system stream; a restarted one rejoins.",
    )
    add_bind(parser, default="tcp://127.0.0.1:5571")
    add_rate(parser)
    parser.set_defaults(run=run)


async def _run(engine: Engine) -> int:
    stop = asyncio.Event()
    undo = stop_on_signals(stop)
    try:
        async with engine:
            a = engine.address
            print(f"broker   {a}\nstreams  {a.subscribe}", flush=True)
            while not stop.is_set():
                await engine.run(CHUNK)
    except (RuntimeFailure, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    finally:
        undo()
        engine.clock.close()
    print("stopped", flush=True)
    return 0


def run(args: argparse.Namespace) -> int:
    if not rate_ok(args.rate):
        return 2
    try:
        security = security_for(args.bind, args.curve_keys)
        engine = Engine([], RealTimeClock(args.rate), broker=args.bind, security=security)
    except (AddressError, CurveError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return asyncio.run(_run(engine))
