"""A description's mirror image: every ``left`` and ``right`` swapped, in its places,
orientations, movements and arms. What a description written for one hand becomes on
the other (the BML realizer performs its lexicon's right-handed gestures with the left
hand this way)."""

from __future__ import annotations

from dataclasses import fields, is_dataclass, replace
from typing import Any, TypeVar

from . import ast

_N = TypeVar("_N")
_ARMS = {"left-arm": "right-arm", "right-arm": "left-arm"}


def mirrored(node: _N) -> _N:
    """``node`` (any AST node, document or tuple of them) with left and right swapped."""
    return _mirror(node)  # type: ignore[no-any-return]


def _mirror(node: Any) -> Any:
    if isinstance(node, ast.Direction):
        if node.lateral is None:
            return node
        return replace(node, lateral="right" if node.lateral == "left" else "left")
    if isinstance(node, tuple):
        return tuple(_mirror(x) for x in node)
    if is_dataclass(node) and not isinstance(node, type):
        changes: dict[str, Any] = {}
        for f in fields(node):
            if not f.init or f.name == "span":
                continue
            value = getattr(node, f.name)
            if f.name == "arm" and value in _ARMS:
                changes[f.name] = _ARMS[value]
            elif is_dataclass(value) or isinstance(value, tuple):
                changes[f.name] = _mirror(value)
        return replace(node, **changes) if changes else node
    return node
