"""``reactive-gest serve``: the live engine, its command gateway and its streams."""

from __future__ import annotations

import argparse
import asyncio
import sys
from pathlib import Path
from typing import Any

from ..avatar import load_avatar
from ..modules.curve import CurveError
from ..modules.service import Service
from ..protocols.messages import ErrorReply, Load
from ..qsl.diagnostics import render
from ..qsl.loading import lexicon_files
from ..qsl.sources import read_source
from ..runtime.address import AddressError
from ..runtime.clock import RealTimeClock
from ..runtime.errors import RuntimeFailure
from .live_args import add_bind, add_rate, add_web, rate_ok, show_reply, stop_on_signals


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "serve",
        help="run the live engine and take commands",
        description="Run the engine under the real-time clock with a command gateway and "
        "the event and pose streams (protocols/PROTOCOL.md). Prints its addresses; "
        "Ctrl-C or SIGTERM stops it.",
    )
    add_bind(parser)
    add_rate(parser)
    add_web(parser)
    parser.add_argument(
        "--lexicon", action="append", default=[], metavar="DIR", help="load these QSL files"
    )
    parser.add_argument("--height", type=float, default=1.75, metavar="M")
    parser.add_argument("--dominant", choices=("right", "left"), default="right")
    parser.set_defaults(run=run)


def build(args: argparse.Namespace) -> Service | None:
    """The service of the command line, or None after printing why not."""
    if not rate_ok(args.rate):
        return None
    try:
        return Service(
            load_avatar(args.height, args.dominant),
            args.bind,
            clock=RealTimeClock(args.rate),
            curve_keys=args.curve_keys,
            web=args.web,
        )
    except (AddressError, CurveError, OSError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return None
    except ImportError as exc:  # --web without the [web] extra
        print(f"error: the web viewer needs {exc.name}: pip install 'reactive-gest[web]'",
              file=sys.stderr)  # fmt: skip
        return None


def preload(service: Service, folders: list[str]) -> bool:
    for folder in folders:
        paths = lexicon_files(folder) if Path(folder).is_dir() else [Path(folder)]
        for path in paths:
            src = read_source(path)  # a regular file, bounded, UTF-8 (else where it is not)
            if src.text is None:
                for diagnostic in src.diagnostics:
                    print(render(diagnostic, None), file=sys.stderr)
                return False
            reply = service.gateway.submit(Load(text=src.text, name=str(path)))
            if isinstance(reply, ErrorReply):
                print(show_reply(reply), file=sys.stderr)
                return False
    return True


def print_addresses(service: Service) -> None:
    a = service.addresses
    print(f"commands {a.commands}\nstreams  {a.streams}\nbroker   {a.broker}", flush=True)
    if a.web:
        print(f"web {a.web}", flush=True)


async def _serve(service: Service, folders: list[str]) -> int:
    stop = asyncio.Event()
    undo = stop_on_signals(stop)
    try:
        async with service:
            if not preload(service, folders):
                return 1
            print_addresses(service)
            print(f"serving at {service.clock.rate_hz:g} Hz; Ctrl-C stops", flush=True)
            await service.serve(stop)
    except (RuntimeFailure, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    finally:
        undo()
    print("stopped", flush=True)
    return 0


def run(args: argparse.Namespace) -> int:
    service = build(args)
    if service is None:
        return 2
    return asyncio.run(_serve(service, args.lexicon))
