"""``reactive-gest verify``: perform descriptions and check the motion against the QSL."""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

from ..qsl.diagnostics import render
from ..runtime.clock import MAX_RATE_HZ, MIN_RATE_HZ
from .performing import SHOWN, add_performance_args


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "verify",
        help="check that descriptions are performed as written",
        description="Perform each description of the files (or --play ID) and check the "
        "motion against its QSL: contacts, near places, places of the sign space, hand "
        "shapes, orientations, synchronisation rules, the solid body and human speed "
        "profiles (docs/verify.md). Prints a table per description with the measured "
        "figure beside each requirement; exits 1 when one fails.",
    )
    add_performance_args(parser)
    parser.add_argument("--rate", type=float, default=100.0, metavar="HZ", help="ticks per second")
    parser.add_argument("--json", action="store_true", help="print the results as JSON")
    parser.add_argument(
        "--failed", action="store_true", help="list only the requirements that fail"
    )
    parser.set_defaults(run=run)


def _figure(value: float) -> str:
    return "-" if math.isinf(value) else f"{value:.2f}"


def run(args: argparse.Namespace) -> int:
    if not MIN_RATE_HZ <= args.rate <= MAX_RATE_HZ:
        print(f"error: --rate must be {MIN_RATE_HZ:g} to {MAX_RATE_HZ:g} Hz", file=sys.stderr)
        return 2
    if not 1.0 <= args.height <= 2.5:
        print(f"error: --height {args.height} is outside 1.0 to 2.5 m", file=sys.stderr)
        return 2
    from ..verify.run import verify_files

    done = verify_files(args.files, args.lexicon, args.play, args.height, args.dominant, args.rate)
    for d in done.diagnostics[:SHOWN]:
        print(render(d, done.texts.get(d.span.source)), file=sys.stderr)
    if any(d.is_error for d in done.diagnostics):
        print("failed: the files have errors", file=sys.stderr)
        return 1
    if not done.results:
        what = f"no description named '{args.play}'" if args.play else "nothing to verify"
        print(f"error: {what}", file=sys.stderr)
        return 1
    if args.json:
        print(json.dumps([r.to_json() for r in done.results], indent=1))
    else:
        for result in done.results:
            _table(result, args.failed)
    failed = sum(not r.ok for r in done.results)
    n = len(done.results)
    summary = f"{n - failed} of {n} description{'s' * (n != 1)} performed as written"
    print(summary, file=sys.stderr if args.json else sys.stdout)
    return 1 if failed else 0


def _table(result: Any, only_failed: bool) -> None:
    state = "ok" if result.ok else "FAILED"
    print(f"{result.description}: {state}")
    if result.error:
        print(f"  error: {result.error}")
        return
    rows = [c for c in result.checks if not (only_failed and c.ok)]
    for c in rows:
        mark = "ok  " if c.ok else "FAIL"
        unit = f" {c.unit}" if c.unit else ""
        line = f"  {mark} {c.what:<11} {c.label:<44} {_figure(c.measured):>8}{unit:<4} {c.limit}"
        extra = ", ".join(x for x in (c.detail, c.where) if x)
        print(line + (f"  ({extra})" if extra else ""))
