"""BML files on the command lines that perform (`simulate`, `render`): the blocks, when
each is submitted, the lexicon their gestures name, and the feedback file."""

from __future__ import annotations

import argparse
import asyncio
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..modules.bml_offline import Performed

BML_SUFFIX = ".bml"


def add_bml_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--at",
        metavar="T1,T2,...",
        help="BML files only: when each block is submitted (s on the virtual clock; all at "
        "0 by default)",
    )
    parser.add_argument(
        "--feedback",
        type=Path,
        metavar="OUT.xml",
        help="BML files only: write every feedback message, one XML element per line",
    )
    parser.add_argument(
        "--place",
        action="append",
        default=[],
        metavar="NAME=X,Y,Z",
        help="BML files only: a target in the scene that pointing may aim at (m, the "
        "avatar's frame: x right, y forward, z up; repeatable)",
    )
    parser.add_argument(
        "--no-synthesis",
        action="store_true",
        help="BML files only: time speech by the speaking-rate model even where espeak-ng "
        "is installed",
    )


def parse_place(text: str) -> tuple[str, tuple[float, float, float]] | str:
    """``NAME=X,Y,Z`` as a name and a position, or what is wrong with it."""
    name, _, where = text.partition("=")
    try:
        x, y, z = (float(v) for v in where.split(","))
    except ValueError:
        return f"--place {text!r}: give NAME=X,Y,Z (metres)"
    if not name.strip() or not all(math.isfinite(v) and abs(v) <= 100 for v in (x, y, z)):
        return f"--place {text!r}: a name, and 3 numbers within 100 m"
    return name.strip(), (x, y, z)


def is_bml(files: list[str]) -> bool:
    return any(Path(f).suffix == BML_SUFFIX for f in files)


def _times(text: str | None, n: int) -> list[float] | str:
    if text is None:
        return [0.0] * n
    try:
        times = [float(x) for x in text.split(",")]
    except ValueError:
        return f"--at {text!r}: give seconds separated by commas"
    if len(times) != n:
        return f"--at gives {len(times)} times for {n} BML files"
    if not all(math.isfinite(t) and 0 <= t <= 3600 for t in times):
        return "--at: every time must be from 0 to 3600 s"
    return times


def perform_bml_files(args: argparse.Namespace) -> Performed | None:
    """The performance of the command line's BML files; prints what went wrong (None)."""
    files = list(args.files)
    if not all(Path(f).suffix == BML_SUFFIX for f in files):
        print("error: BML files (.bml) are performed alone, not with QSL files", file=sys.stderr)
        return None
    if args.play is not None:
        print(
            "error: --play names a QSL description; BML files perform their blocks", file=sys.stderr
        )
        return None
    times = _times(args.at, len(files))
    if isinstance(times, str):
        print(f"error: {times}", file=sys.stderr)
        return None
    scene = {}
    for text in args.place:
        placed = parse_place(text)
        if isinstance(placed, str):
            print(f"error: {placed}", file=sys.stderr)
            return None
        scene[placed[0]] = placed[1]
    if not 1.0 <= args.height <= 2.5:
        print(f"error: --height {args.height} is outside 1.0 to 2.5 m", file=sys.stderr)
        return None
    from ..avatar import load_avatar
    from ..bml import feedback
    from ..bml.lexicon import with_cospeech
    from ..bml.reader import read_bml
    from ..bml.realize import Realizer
    from ..compiler.pipeline import planning_models
    from ..modules.bml_offline import perform_blocks, performer
    from ..qsl.loading import load_files

    given = load_files([], list(args.lexicon))
    for d in given.errors[:20]:
        print(given.render(d), file=sys.stderr)
    if given.errors:
        return None
    loaded = with_cospeech(given)
    avatar = load_avatar(args.height, args.dominant)
    models = planning_models(avatar)
    realizer = Realizer(avatar, loaded, models, not args.no_synthesis, performer(avatar))
    realizer.scene = scene
    blocks = []
    refused: list[str] = []
    for t, name in zip(times, files, strict=True):
        read = read_bml(name)
        for w in read.warnings:
            print(f"{name}: warning: {w.type}: {w.description}", file=sys.stderr)
            refused.append(feedback.warning(w, ""))
        if read.block is not None:
            blocks.append((t, read.block))
    ids = [b.id for _, b in blocks]
    twice = sorted({i for i in ids if ids.count(i) > 1})
    if twice:
        print(f"error: block id {twice[0]!r} is used twice", file=sys.stderr)
        return None
    if not blocks:
        _write_feedback(args.feedback, refused)
        print("error: no BML block to perform", file=sys.stderr)
        return None
    performed = asyncio.run(perform_blocks(blocks, realizer, avatar, args.rate))
    for r in performed.realized:
        for w in r.warnings:
            print(f"{r.block.id}: warning: {w.type} {w.id}: {w.description}", file=sys.stderr)
    performed.feedback[:0] = refused
    if not _write_feedback(args.feedback, performed.feedback):
        return None
    return performed


def _write_feedback(path: Path | None, lines: list[str]) -> bool:
    if path is None:
        return True
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text("".join(line + "\n" for line in lines))
    except OSError as exc:
        print(f"error: {path}: {exc}", file=sys.stderr)
        return False
    return True
