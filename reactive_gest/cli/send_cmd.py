"""``reactive-gest send``: one command to a running service, its reply, and its events."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import msgspec

from ..modules.client import Client
from ..modules.curve import Curve, CurveError
from ..modules.service import DEFAULT_BIND, plan
from ..protocols.codec import ProtocolError
from ..protocols.messages import (
    Accepted,
    Bml,
    Command,
    ErrorReply,
    EstimateRequest,
    Event,
    Feedback,
    Interrupt,
    Load,
    Perform,
    Place,
    Status,
    StatusReply,
)
from ..runtime.address import AddressError
from .live_args import add_curve, show_event, show_reply

#: Longest ``--wait`` without any message before giving up (s).
SILENCE = 30.0


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "send",
        help="send a command to a running service",
        description="Send FILE's QSL (or --qsl TEXT, --id ID) to 'reactive-gest serve' and "
        "print the reply; --wait also prints the events until the command has ended.",
    )
    parser.add_argument("file", nargs="?", metavar="FILE", help="QSL to perform")
    what = parser.add_mutually_exclusive_group()
    what.add_argument("--qsl", metavar="TEXT", help="QSL text to perform")
    what.add_argument("--id", metavar="ID", help="a description of the loaded lexicon")
    what.add_argument("--interrupt", action="store_true", help="stop, back to rest")
    what.add_argument("--status", action="store_true", help="the engine's state")
    what.add_argument("--load", action="store_true", help="add FILE to the lexicon")
    what.add_argument("--bml", action="store_true", help="FILE is a BML block to realize")
    what.add_argument(
        "--place",
        metavar="NAME=X,Y,Z",
        help="put a target in the scene for BML pointing (m; NAME= removes it)",
    )
    parser.add_argument("--estimate", action="store_true", help="timing only, no motion")
    parser.add_argument("--mode", choices=("queue", "now", "after"), default="queue")
    parser.add_argument("--after", type=int, metavar="ID", help="the request to follow")
    parser.add_argument("--to", default=DEFAULT_BIND, metavar="ADDR", help="the service")
    parser.add_argument("--streams", metavar="ADDR", help="its streams (default: from --to)")
    parser.add_argument("--wait", action="store_true", help="print events until it ends")
    parser.add_argument("--json", action="store_true", help="print the reply as JSON")
    parser.add_argument("--timeout", type=float, default=5.0, metavar="S")
    add_curve(parser)
    parser.set_defaults(run=run)


def command_of(args: argparse.Namespace) -> Command | str:
    """The command of the arguments, or what is wrong with them."""
    if args.interrupt:
        return Interrupt()
    if args.status:
        return Status()
    text = args.qsl
    if args.file is not None:
        if args.qsl is not None or args.id is not None:
            return "give FILE, --qsl or --id, not two of them"
        try:
            text = Path(args.file).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            return f"{args.file}: cannot read: {exc}"
    if args.place is not None:
        from .bml_args import parse_place

        if args.place.endswith("="):
            return Place(name=args.place[:-1])
        placed = parse_place(args.place)
        if isinstance(placed, str):
            return placed
        return Place(name=placed[0], position=list(placed[1]))
    if args.bml:
        if args.file is None or text is None:
            return "--bml needs FILE"
        return Bml(xml=text)
    if args.load:
        if text is None:
            return "--load needs FILE"
        return Load(text=text, name=args.file)
    if text is None and args.id is None:
        return "give FILE, --qsl TEXT or --id ID"
    if args.estimate:
        return EstimateRequest(qsl=text, id=args.id)
    if args.mode == "after" and args.after is None:
        return "--mode after needs --after ID"
    return Perform(qsl=text, id=args.id, mode=args.mode, after=args.after)


def _streams(client: Client) -> str:
    """The service's stream address, as its `status` gives it."""
    reply = client.request(Status())
    if not isinstance(reply, StatusReply) or not reply.streams:
        raise ValueError("the service did not say where its streams are: give --streams")
    return reply.streams


def run(args: argparse.Namespace) -> int:
    command = command_of(args)
    if isinstance(command, str):
        print(f"error: {command}", file=sys.stderr)
        return 2
    try:
        if not args.to.endswith(".cmd"):
            plan(args.to)
        curve = Curve.from_folder(args.curve_keys, serving=False) if args.curve_keys else None
        with Client(args.to, curve=curve, timeout=args.timeout) as client:
            if args.wait:
                client.subscribe(args.streams or _streams(client))
                client.wait_connected()
            reply = client.request(command)
            if args.json:
                print(json.dumps(msgspec.to_builtins(reply)))
            else:
                print(show_reply(reply), flush=True)
            if args.wait and isinstance(reply, Accepted) and reply.request_id:
                _follow(client, reply, isinstance(command, Bml))
    except (AddressError, CurveError, ValueError, ProtocolError, TimeoutError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 1 if isinstance(reply, ErrorReply) else 0


def _follow(client: Client, reply: Accepted, bml: bool = False) -> None:
    """Print the request's events until its root ends (a BML block's: until its
    ``blockProgress`` end, which follows that)."""
    for msg in client.events(SILENCE):
        if isinstance(msg, Event | Feedback) and msg.request_id not in (reply.request_id, 0):
            continue
        print(show_event(msg), flush=True)
        if bml:
            if isinstance(msg, Feedback) and f'id="{reply.root}:end"' in msg.xml:
                return
            continue
        ours = isinstance(msg, Event) and msg.request_id == reply.request_id
        if ours and msg.key == reply.root and msg.kind in ("ended", "error"):  # type: ignore[union-attr]
            return
