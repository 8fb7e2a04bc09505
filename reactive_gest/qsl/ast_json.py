"""The AST as plain JSON data, for tools and golden files.

Each node is an object with ``"node"`` (its kind) and ``"span"``; directions are their
canonical names. The form is stable: golden tests hold it.
"""

from __future__ import annotations

import dataclasses
import re
from typing import Any

from . import ast

JsonValue = Any


def _kind(obj: object) -> str:
    return re.sub(r"(?<!^)(?=[A-Z])", "_", type(obj).__name__).lower()


def _span(span: ast.Span) -> dict[str, int]:
    return {
        "line": span.start.line,
        "column": span.start.column,
        "end_line": span.end.line,
        "end_column": span.end.column,
    }


def to_json(node: object) -> JsonValue:
    """Plain data for an AST node (or a tuple of them)."""
    if isinstance(node, tuple | list):
        return [to_json(n) for n in node]
    if isinstance(node, ast.Direction):
        return node.name
    if isinstance(node, ast.Duration):
        return {"value": node.value, "unit": node.unit}
    if isinstance(node, ast.Document):
        return {
            "source": node.source,
            "descriptions": to_json(node.descriptions),
            "comments": [dataclasses.asdict(c) for c in node.comments],
        }
    if dataclasses.is_dataclass(node) and not isinstance(node, type):
        out: dict[str, JsonValue] = {"node": _kind(node)}
        for f in dataclasses.fields(node):
            value = getattr(node, f.name)
            out[f.name] = _span(value) if f.name == "span" else to_json(value)
        return out
    return node
