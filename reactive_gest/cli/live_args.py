"""Arguments and helpers shared by the live commands: serve, play, send, broker, run."""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import signal
import sys
from collections.abc import Callable

from ..modules.service import DEFAULT_BIND
from ..protocols.messages import (
    Accepted,
    ErrorReply,
    Event,
    Feedback,
    Reply,
    StatusReply,
    SystemEvent,
)
from ..runtime.clock import MAX_RATE_HZ, MIN_RATE_HZ


def add_bind(parser: argparse.ArgumentParser, default: str = DEFAULT_BIND) -> None:
    parser.add_argument(
        "--bind",
        default=default,
        metavar="ADDR",
        help=f"tcp://HOST:PORT (port 0: any free ports) or ipc://PATH (default {default})",
    )
    add_curve(parser)


#: Where `--web` serves the page when given no address.
DEFAULT_WEB = "127.0.0.1:8765"


def add_web(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--web",
        nargs="?",
        const=DEFAULT_WEB,
        metavar="HOST:PORT",
        help=f"also serve the web viewer, a page and its WebSocket (default {DEFAULT_WEB}; "
        "port 0: a free one; off loopback the page's address carries a token)",
    )


def add_curve(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--curve-keys",
        metavar="DIR",
        help="ZeroMQ CURVE keys ('reactive-gest keys DIR'); required off loopback",
    )


def add_rate(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--rate", type=float, default=100.0, metavar="HZ", help="ticks per second")


def rate_ok(rate: float) -> bool:
    if MIN_RATE_HZ <= rate <= MAX_RATE_HZ:
        return True
    print(f"error: --rate must be {MIN_RATE_HZ:g} to {MAX_RATE_HZ:g} Hz", file=sys.stderr)
    return False


def stop_on_signals(stop: asyncio.Event) -> Callable[[], None]:
    """Set ``stop`` on SIGINT / SIGTERM; the returned function undoes it."""
    loop = asyncio.get_running_loop()
    for sig in (signal.SIGINT, signal.SIGTERM):
        loop.add_signal_handler(sig, stop.set)

    def undo() -> None:
        for sig in (signal.SIGINT, signal.SIGTERM):
            with contextlib.suppress(Exception):
                loop.remove_signal_handler(sig)

    return undo


def show_reply(reply: Reply) -> str:
    """A reply as a person reads it."""
    if isinstance(reply, ErrorReply):
        lines = [f"error ({reply.reason})"]
        lines += [d.text or d.message for d in reply.diagnostics]
        return "\n".join(lines)
    if isinstance(reply, StatusReply):
        return (
            f"t {reply.t:.2f} s; playing {reply.playing or '-'}; queued {reply.queued or '-'}; "
            f"dropped {reply.dropped}; modules {', '.join(reply.modules) or '-'}"
        )
    assert isinstance(reply, Accepted)
    lines = [f"accepted: request {reply.request_id}" if reply.request_id else "accepted"]
    if reply.loaded:
        lines.append("loaded: " + ", ".join(reply.loaded))
    for e in reply.estimates:
        arm = f" {e.arm}" if e.arm else ""
        lines.append(f"  {e.description_id}{arm}: start {e.start:.3f} s, {e.duration:.3f} s")
    return "\n".join(lines)


def show_event(msg: Event | SystemEvent | Feedback) -> str:
    if isinstance(msg, Feedback):
        return f"{msg.t:9.3f}  #{msg.request_id} feedback {msg.xml}"
    if isinstance(msg, SystemEvent):
        return f"{msg.t:9.3f}  system {msg.kind} {msg.module} {msg.detail}".rstrip()
    where = f" {msg.chain}[{msg.index}]" if msg.chain else ""
    detail = f" ({msg.detail})" if msg.detail else ""
    return f"{msg.t:9.3f}  #{msg.request_id} {msg.kind} {msg.description_id}{where}{detail}"
