"""What the subcommands share: file arguments and printing diagnostics."""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

from ..qsl.loading import Loaded, load_files


def add_sources(parser: argparse.ArgumentParser, many: bool = True) -> None:
    parser.add_argument(
        "files",
        nargs="+" if many else None,
        metavar="FILE",
        help="QSL or SiGML source file" + ("s" if many else ""),
    )
    parser.add_argument(
        "--lexicon",
        action="append",
        default=[],
        metavar="DIR",
        help="a folder of QSL (and SiGML) files whose descriptions the files may name "
        "(may be given more than once)",
    )


def load(args: argparse.Namespace) -> Loaded:
    files = args.files if isinstance(args.files, list) else [args.files]
    return load_files(files, args.lexicon)


def report(loaded: Loaded, limit: int = 100) -> None:
    """Print diagnostics to stderr, errors and warnings alike, at most ``limit``."""
    shown = loaded.diagnostics[:limit]
    for diagnostic in shown:
        print(loaded.render(diagnostic), file=sys.stderr)
    hidden = len(loaded.diagnostics) - len(shown)
    if hidden > 0:
        print(f"... and {hidden} more", file=sys.stderr)


def write_atomically(path: Path, text: str) -> None:
    """Replace ``path`` only once the new text is safely on disk."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as handle:
            handle.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def has_display() -> bool:
    """Whether a window can be shown: an X or Wayland display is named."""
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
