"""``reactive-gest parse``: show the syntax tree of one QSL file."""

from __future__ import annotations

import argparse
import sys
from typing import Any

import msgspec

from ..qsl import ast
from ..qsl.ast_json import to_json
from ..qsl.formatter import format_id, format_item
from .common import add_sources, load, report


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "parse",
        help="print the syntax tree of a QSL file",
        description="Print the syntax tree of a QSL file: an outline, "
        "or with --json the tree as JSON.",
    )
    add_sources(parser, many=False)
    parser.add_argument("--json", action="store_true", help="print the tree as JSON")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    loaded = load(args)
    doc = loaded.documents.get(args.files)
    if not loaded.ok or doc is None:
        report(loaded)
        return 1
    if args.json:
        # msgspec's encoder and formatter: the same text as json.dump(indent=2), at C speed
        # (the pure-Python indenting encoder took most of the time on a large file)
        sys.stdout.write(msgspec.json.format(msgspec.json.encode(to_json(doc)), indent=2).decode())
        sys.stdout.write("\n")
    else:
        for desc in doc.descriptions:
            _outline(desc, 0)
    return 0


def _outline(node: ast.Description | ast.Reference, depth: int) -> None:
    pad = "  " * depth
    if isinstance(node, ast.Reference):
        print(f"{pad}-> {format_id(node.id)}" + (f" ({node.arm})" if node.arm else ""))
        return
    name = f" {format_id(node.id)}" if node.id else ""
    arm = f" ({node.arm})" if node.arm else ""
    print(f"{pad}{ast.LEVEL[type(node)]}{name}{arm}  [{node.span}]")
    if isinstance(node, ast.SeqGestem):
        for item in node.items:
            print(f"{pad}  {format_item(item)}")
        return
    for child in node.children:
        _outline(child, depth + 1)
