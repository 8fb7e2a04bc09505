"""``reactive-gest play FILE...``: serve, perform the files, show them when a viewer exists."""

from __future__ import annotations

import argparse
import asyncio
import importlib.util
import sys
from typing import Any

from ..modules.service import Service
from ..protocols.messages import Accepted, Event, Feedback, SystemEvent
from ..runtime.errors import RuntimeFailure
from .common import has_display
from .live_args import add_bind, add_rate, add_web, show_event, show_reply, stop_on_signals
from .performing import add_performance_args, prepare_from
from .serve_cmd import build, print_addresses
from .viewer_process import ViewerProcess

#: The viewer's module; `play` starts it when it is installed and a display exists.
VIEWER = "reactive_gest.visualizer.viewer"


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "play",
        help="serve, perform files and show them",
        description="Start the live engine, perform what FILE performs, print the events and "
        "stop once the avatar is back at rest (or on Ctrl-C). Starts the viewer when "
        "there is one and a display.",
    )
    add_performance_args(parser)
    add_bind(parser, default="tcp://127.0.0.1:0")
    add_rate(parser)
    add_web(parser)
    parser.add_argument("--no-view", action="store_true", help="do not start the viewer")
    parser.set_defaults(run=run)


def viewer(args: argparse.Namespace, streams: str) -> ViewerProcess | None:
    """The viewer process, or None (saying why)."""
    if args.no_view:
        return None
    if importlib.util.find_spec(VIEWER) is None:
        print("no viewer in this installation: playing without one", flush=True)
        return None
    if not has_display():
        print("no display: playing without the viewer", flush=True)
        return None
    command = ["--broker", streams, "--height", str(args.height)]
    command += ["--dominant", args.dominant]
    if args.curve_keys:
        command += ["--curve-keys", args.curve_keys]
    return ViewerProcess(command)


async def _play(service: Service, args: argparse.Namespace, score: Any) -> int:
    stop = asyncio.Event()
    undo = stop_on_signals(stop)
    done = asyncio.Event()
    view: ViewerProcess | None = None
    try:
        async with service:
            print_addresses(service)
            runner = asyncio.create_task(service.serve(stop))
            view = viewer(args, service.addresses.streams)
            if view is not None and not await asyncio.to_thread(view.wait_ready):
                print("the viewer is slow to start: playing without waiting for it", flush=True)
            reply = service.gateway.play(score)  # the clock runs: the viewer shows rest first
            print(show_reply(reply), flush=True)
            assert isinstance(reply, Accepted)

            def hear(msg: Event | SystemEvent | Feedback) -> None:
                print(show_event(msg), flush=True)
                if isinstance(msg, Event) and msg.kind == "rest":
                    done.set()

            service.gateway.listeners.append(hear)
            waiter = asyncio.create_task(done.wait())
            await asyncio.wait({runner, waiter}, return_when="FIRST_COMPLETED")
            stop.set()
            waiter.cancel()
            await runner
    except (RuntimeFailure, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    finally:
        undo()
        if view is not None:
            view.stop()
    return 0


def run(args: argparse.Namespace) -> int:
    prepared = prepare_from(args)
    if prepared is None or prepared.score is None:
        return 1
    service = build(args)
    if service is None:
        return 2
    return asyncio.run(_play(service, args, prepared.score))
