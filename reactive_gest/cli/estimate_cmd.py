"""``reactive-gest estimate``: when every description starts and how long it takes."""

from __future__ import annotations

import argparse
import json
from typing import Any

from ..score.model import Score
from .performing import add_performance_args, prepare_from


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "estimate",
        help="estimated start and duration of every description",
        description="The estimated start and duration (s) of every description FILE "
        "performs, from the motion model's timing fit, as a table or --json.",
    )
    add_performance_args(parser)
    parser.add_argument("--json", action="store_true", help="a JSON list instead of a table")
    parser.set_defaults(run=run)


def rows(score: Score) -> list[dict[str, Any]]:
    return [
        {
            "id": p.name or p.key,
            "key": p.key,
            "level": p.level,
            "arm": p.arm,
            "start": round(p.estimate.start, 4),
            "duration": round(p.estimate.duration, 4),
            "end": round(p.estimate.end, 4),
        }
        for p in score.parts
    ]


def run(args: argparse.Namespace) -> int:
    prepared = prepare_from(args)
    if prepared is None or prepared.score is None:
        return 1
    table = rows(prepared.score)
    if args.json:
        print(json.dumps(table, indent=2))
        return 0
    width = max(len(r["key"]) for r in table)
    print(f"{'description':<{width}}  {'level':<18} {'arm':<5} {'start':>7} {'duration':>8}")
    for r in table:
        print(
            f"{r['key']:<{width}}  {r['level']:<18} {r['arm']:<5} "
            f"{r['start']:>7.3f} {r['duration']:>8.3f}"
        )
    print(f"total {prepared.score.duration:.3f} s")
    return 0
