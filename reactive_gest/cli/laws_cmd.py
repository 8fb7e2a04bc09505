"""`reactive-gest laws --out DIR`: the laws of human movement, measured on the SMS."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any


def register(sub: Any) -> None:
    p = sub.add_parser(
        "laws",
        help="measure Fitts' law, speed profiles, the 2/3 power law and coarticulation",
        description="Run the laws experiments on the control loops under a virtual clock; "
        "write DIR/laws.json (raw samples, fits, verdicts against human figures) and plots.",
    )
    p.add_argument("--out", required=True, type=Path, metavar="DIR", help="output folder")
    p.add_argument("--quiet", action="store_true", help="print only the summary")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..laws.report import run_laws

    out: Path = args.out
    if out.exists() and not out.is_dir():
        print(f"error: {out} exists and is not a folder", file=sys.stderr)
        return 2

    def progress(what: str) -> None:
        if not args.quiet:
            print(f"... {what}", file=sys.stderr)

    try:
        results = run_laws(out, progress)
    except OSError as exc:
        print(f"error: cannot write to {out}: {exc.strerror or exc}", file=sys.stderr)
        return 1
    for v in results["verdicts"].values():
        mark = "ok  " if v["met"] else "MISS"
        low, high = v["goal"]
        goal = f">= {low}" if high is None else f"{low} .. {high}"
        extra = "" if v["met"] else f"  (off by {v['missed_by']:.3g})"
        print(f"{mark} {v['what']}: {v['value']:.4g}  goal {goal}{extra}")
    print(f"wrote {out / 'laws.json'} and {len(list(out.glob('*.png')))} plots")
    return 0
