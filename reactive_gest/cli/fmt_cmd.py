"""``reactive-gest fmt``: print, check or rewrite QSL files in canonical form."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from ..qsl.formatter import format_document
from .common import add_sources, load, report, write_atomically


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "fmt",
        help="format QSL files canonically",
        description="Print QSL files in canonical form; --check lists "
        "files that would change, --write rewrites them.",
    )
    add_sources(parser)
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true", help="exit 1 if a file is not canonical")
    mode.add_argument("--write", action="store_true", help="rewrite the files in place")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    loaded = load(args)
    if not loaded.ok:
        report(loaded)
        print("fmt: nothing formatted; fix the errors first", file=sys.stderr)
        return 1
    status = 0
    for name in args.files:
        doc = loaded.documents.get(name)
        if doc is None:
            continue
        text = format_document(doc)
        if args.check:
            if text != loaded.texts[name]:
                print(f"would reformat {name}")
                status = 1
        elif args.write:
            if text != loaded.texts[name]:
                write_atomically(Path(name), text)
                print(f"reformatted {name}")
        else:
            sys.stdout.write(text)
    return status
