"""``reactive-gest compile``: the quantitative command (Score) of what a file performs."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from ..score.json_form import score_to_json
from ..score.printer import format_score
from .common import write_atomically
from .performing import add_performance_args, prepare_from


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "compile",
        help="compile QSL to the quantitative command",
        description="Print (or write) the Score of what FILE performs: the .score text "
        "form, or its JSON form with --json.",
    )
    add_performance_args(parser)
    parser.add_argument("-o", "--output", metavar="OUT", help="write here instead of stdout")
    parser.add_argument("--json", action="store_true", help="the JSON form")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    prepared = prepare_from(args)
    if prepared is None or prepared.score is None:
        return 1
    if args.json:
        text = json.dumps(score_to_json(prepared.score), indent=2) + "\n"
    else:
        text = format_score(prepared.score)
    if args.output:
        write_atomically(Path(args.output), text)
    else:
        print(text, end="")
    return 0
