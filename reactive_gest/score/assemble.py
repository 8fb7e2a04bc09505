"""One part block's lines gathered into a Part: clause order is free, each clause once.

`children` lines add up (a long list may be spread over several lines); target lines
belong to the `track` line above them.
"""

from __future__ import annotations

from typing import Any, cast

from . import model as m
from .printer import quote
from .reading import Clause, TargetLine, TokenReader

#: Clauses a part may hold at most once.
_ONCE = ("name", "start", "repeat", "estimate", "origin", "track")


def assemble_part(
    tf: TokenReader, index: int, head: tuple[str, str, str], items: list[Any]
) -> m.Part:
    key, level, arm = head
    seen: dict[str, Clause] = {}
    children: list[str] = []
    targets: list[m.Target] = []
    for item in items:
        if isinstance(item, TargetLine):
            if "track" not in seen:
                tf.report(f"part {_quote(key)}: a target needs a 'track' line above it", item.span)
                continue
            _record_target(tf, index, len(targets), item)
            targets.append(item.target)
            continue
        clause = cast(Clause, item)
        if clause.aspect in _ONCE and clause.aspect in seen:
            first = seen[clause.aspect].span[0]
            tf.report(
                f"part {_quote(key)} has a second '{_word(clause.aspect)}' clause "
                f"(the first is at line {first.line})",
                clause.span,
            )
            continue
        seen[clause.aspect] = clause
        if clause.aspect == "children":
            base = len(children)
            tf.state.table.add(index, "children", clause.span)
            for aspect, i, span in clause.spans:
                tf.state.table.add(index, aspect, span, base + i)
            children += clause.value
            continue
        tf.state.table.add(index, clause.aspect, clause.span)
        for aspect, i, span in clause.spans:
            tf.state.table.add(index, aspect, span, i)
    return _build(key, level, arm, seen, tuple(children), tuple(targets))


def _build(
    key: str,
    level: str,
    arm: str,
    seen: dict[str, Clause],
    children: tuple[str, ...],
    targets: tuple[m.Target, ...],
) -> m.Part:
    def value(aspect: str, default: Any) -> Any:
        return seen[aspect].value if aspect in seen else default

    track = None
    if "track" in seen:
        chain, coarticulated = seen["track"].value
        track = m.Track(chain, targets, coarticulated)
    return m.Part(
        key=key,
        level=cast(m.Level, level),
        arm=cast(m.Side, arm),
        start=value("start", m.WithParent()),
        children=children,
        track=track,
        repeat=value("repeat", 1),
        name=value("name", None),
        estimate=value("estimate", m.Estimate(0.0, 0.0)),
        origin=value("origin", None),
    )


def _record_target(tf: TokenReader, index: int, number: int, line: Any) -> None:
    tf.state.table.add(index, "target", line.span, number)
    for aspect, span in line.spans:
        tf.state.table.add(index, aspect, span, number)


def _word(aspect: str) -> str:
    return "from" if aspect == "origin" else aspect


def _quote(key: str) -> str:
    return quote(key)
