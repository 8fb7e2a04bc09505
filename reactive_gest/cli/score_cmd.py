"""``reactive-gest score check|fmt``: check and format quantitative (.score) files.

``check`` also reads the JSON form (files ending in .json), reporting by JSON path.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..qsl.diagnostics import render
from ..score import model as m
from ..score.comments import Comments
from ..score.json_form import ScoreJsonError, score_from_json, score_to_json
from ..score.loading import read_score_file, read_score_text
from ..score.printer import format_score
from .common import write_atomically

#: Diagnostics printed per run; the rest are counted.
_SHOWN = 100


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "score",
        help="check or format quantitative (.score) files",
        description="Work on quantitative commands written by hand: the .score text form "
        "(or its JSON form).",
    )
    actions = parser.add_subparsers(dest="action", metavar="ACTION", required=True)
    check = actions.add_parser(
        "check",
        help="check .score files",
        description="Check .score (or .json) files: exit 0 when all are valid, 1 on errors "
        "(printed as path:line:col: error: ...).",
    )
    check.add_argument("files", nargs="+", metavar="FILE", help=".score or .json files")
    check.set_defaults(run=run_check)
    fmt = actions.add_parser(
        "fmt",
        help="print a .score file in canonical form",
        description="Print a .score file in canonical form; --check exits 1 if it is not "
        "canonical, --write rewrites it, --json prints its JSON form.",
    )
    fmt.add_argument("file", metavar="FILE", help="a .score file")
    mode = fmt.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true", help="exit 1 if the file is not canonical")
    mode.add_argument("--write", action="store_true", help="rewrite the file in place")
    mode.add_argument("--json", action="store_true", help="print the JSON form instead")
    fmt.set_defaults(run=run_fmt)


@dataclass
class _Read:
    score: m.Score | None
    text: str | None
    errors: int
    comments: Comments | None = None


def _read(name: str) -> _Read:
    """Read one file, printing its diagnostics to stderr."""
    if name.endswith(".json"):
        return _read_json(name)
    src, parsed = read_score_file(name)
    shown = parsed.diagnostics[:_SHOWN]
    for diagnostic in shown:
        print(render(diagnostic, src.text), file=sys.stderr)
    if len(parsed.diagnostics) > len(shown):
        print(f"... and {len(parsed.diagnostics) - len(shown)} more", file=sys.stderr)
    errors = sum(d.is_error for d in parsed.diagnostics)
    return _Read(parsed.score if parsed.ok else None, src.text, errors, parsed.comments)


def _read_json(name: str) -> _Read:
    src = read_score_text(name)
    if src.text is None:
        for diagnostic in src.diagnostics:
            print(render(diagnostic, None), file=sys.stderr)
        return _Read(None, None, len(src.diagnostics))
    try:
        score = score_from_json(json.loads(src.text))
    except json.JSONDecodeError as exc:
        print(f"{name}:{exc.lineno}:{exc.colno}: error: not JSON: {exc.msg}", file=sys.stderr)
        return _Read(None, src.text, 1)
    except RecursionError:
        print(f"{name}:1:1: error: the JSON is nested too deeply", file=sys.stderr)
        return _Read(None, src.text, 1)
    except ScoreJsonError as exc:
        for path, message in exc.problems[:_SHOWN]:
            print(f"{name}: error: {path}: {message}", file=sys.stderr)
        return _Read(None, src.text, len(exc.problems))
    except ValueError as exc:  # e.g. an integer of thousands of digits
        print(f"{name}:1:1: error: not readable JSON: {exc}", file=sys.stderr)
        return _Read(None, src.text, 1)
    return _Read(score, src.text, 0)


def run_check(args: argparse.Namespace) -> int:
    parts = targets = errors = 0
    for name in args.files:
        read = _read(name)
        errors += read.errors
        if read.score is not None:
            parts += len(read.score.parts)
            targets += sum(len(p.track.targets) for p in read.score.parts if p.track)
    files = len(args.files)
    summary = f"{files} file{'s' * (files != 1)}"
    if errors:
        print(f"failed: {errors} error{'s' * (errors != 1)} in {summary}", file=sys.stderr)
        return 1
    print(f"ok: {summary}, {parts} parts, {targets} targets")
    return 0


def run_fmt(args: argparse.Namespace) -> int:
    read = _read(args.file)
    if read.score is None:
        print("score fmt: nothing formatted; fix the errors first", file=sys.stderr)
        return 1
    if args.json:
        json.dump(score_to_json(read.score), sys.stdout, indent=2)
        sys.stdout.write("\n")
        return 0
    text = format_score(read.score, read.comments)
    if args.check:
        if text != read.text:
            print(f"would reformat {args.file}")
            return 1
    elif args.write:
        if text != read.text:
            write_atomically(Path(args.file), text)
            print(f"reformatted {args.file}")
    else:
        sys.stdout.write(text)
    return 0
