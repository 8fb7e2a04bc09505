"""``reactive-gest keys DIR``: make the CURVE keys a non-loopback service needs."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ..modules.curve import CurveError, make_keys


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "keys",
        help="make ZeroMQ CURVE keys for serving off loopback",
        description="Write a server and a client key pair into DIR and authorise the client "
        "(DIR/authorized/ holds the public keys of every client allowed in). Give the "
        "folder to 'serve --curve-keys DIR'; a client needs client.key_secret and server.key.",
    )
    parser.add_argument("folder", metavar="DIR")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    try:
        written = make_keys(args.folder)
    except (CurveError, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    for path in written:
        print(path)
    return 0
