"""``reactive-gest check``: read QSL files and report every error and warning."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from .common import add_sources, load, report


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "check",
        help="check QSL files",
        description="Check QSL files: exit 0 when all are valid, 1 on "
        "errors (printed as path:line:col: error: ...).",
    )
    add_sources(parser)
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    loaded = load(args)
    report(loaded)
    n_err = len(loaded.errors)
    n_warn = len(loaded.diagnostics) - n_err
    n_desc = sum(len(d.descriptions) for d in loaded.documents.values())
    files = len(loaded.texts)
    summary = f"{files} file{'s' * (files != 1)}, {n_desc} descriptions"
    if n_err:
        print(
            f"failed: {n_err} error{'s' * (n_err != 1)}, {n_warn} warnings in {summary}",
            file=sys.stderr,
        )
        return 1
    print(f"ok: {summary}" + (f", {n_warn} warnings" if n_warn else ""))
    return 0
