"""``reactive-gest import``: gestural SiGML (HamNoSys) signs to canonical QSL files."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from ..qsl.diagnostics import render


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "import",
        help="import SiGML signs as QSL",
        description="Import gestural SiGML files (or folders of them) as one canonical "
        "QSL file per sign in DIR; what QSL cannot say is warned about at its element. "
        "Exit 0 when every sign was imported, 1 when a file or a sign was refused.",
    )
    parser.add_argument("sources", nargs="+", metavar="FILE.sigml|DIR")
    parser.add_argument("-o", "--output", required=True, type=Path, metavar="DIR")
    parser.add_argument("--report", type=Path, metavar="FILE.json", help="write a JSON report")
    parser.add_argument(
        "--quiet", action="store_true", help="print the summary only, not every warning"
    )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..sigml.importing import import_files, write_report

    missing = [s for s in args.sources if not Path(s).exists()]
    if missing:
        print(f"error: no such file or folder: {missing[0]}", file=sys.stderr)
        return 2
    if args.output.exists() and not args.output.is_dir():
        print(f"error: {args.output} is not a folder", file=sys.stderr)
        return 2
    report, diagnostics, texts = import_files(args.sources, args.output)
    if not args.quiet:
        for d in diagnostics:
            print(render(d, texts.get(d.span.source)), file=sys.stderr)
    if args.report is not None:
        write_report(report, args.report)
    summary = report.as_json()
    print(
        f"read {summary['read']} signs: {summary['imported']} imported "
        f"({summary['exact']} exact, {summary['approximated']} approximated), "
        f"{summary['refused']} refused; QSL in {args.output}"
    )
    return 1 if summary["refused"] else 0
