"""Semantic checks over a whole lexicon: what the grammar alone cannot see.

References resolve to descriptions of the right level, ids are unique, a seq-gestem
holds one kind of item, palm and metacarpus are not parallel, counts are in bounds, arms
do not contradict each other; :mod:`.sync_checks` checks the synchronisation rules.
"""

from __future__ import annotations

from collections.abc import Iterator

from . import ast
from .diagnostics import Diagnostic, error
from .lexicon import CHILD_LEVEL, Lexicon
from .sync_checks import check_rules
from .vocabulary import MAX_PERIODS

_ITEM_KIND = {
    ast.Movement: "movement",
    ast.Configuration: "configuration",
    ast.Orientation: "orientation",
}


def check_lexicon(lexicon: Lexicon) -> list[Diagnostic]:
    """Every semantic diagnostic of every description in ``lexicon``."""
    out: list[Diagnostic] = []
    for doc in lexicon.documents:
        if not doc.descriptions:
            out.append(
                error(
                    "nothing to perform: the file holds no description",
                    ast.Span(doc.source, ast.Position(1, 1), ast.Position(1, 1)),
                )
            )
        for desc in doc.descriptions:
            out += _check_ids(desc)
            out += _check_tree(desc, lexicon)
    return out


def walk(desc: ast.Description) -> Iterator[ast.Description | ast.Reference]:
    """``desc`` and every description and reference written inside it (not followed)."""
    yield desc
    if isinstance(desc, ast.SeqGestem):
        return
    for child in desc.children:
        if isinstance(child, ast.Reference):
            yield child
        else:
            yield from walk(child)


def _check_ids(top: ast.Description) -> list[Diagnostic]:
    """Ids defined inside one top-level description are unique within it."""
    seen: dict[str, ast.Span] = {}
    out = []
    for node in walk(top):
        if isinstance(node, ast.Reference) or node.id is None or node is top:
            continue
        if node.id in seen or node.id == top.id:
            first = seen.get(node.id, top.span)
            out.append(
                error(
                    f"duplicate id '{node.id}' in this {ast.LEVEL[type(top)]}",
                    node.span,
                    related=(("first defined", first),),
                )
            )
        else:
            seen[node.id] = node.span
    return out


def _check_tree(desc: ast.Description, lexicon: Lexicon) -> list[Diagnostic]:
    out = check_rules(desc, lexicon)
    if isinstance(desc, ast.SeqGestem):
        return out + _check_seq_gestem(desc)
    level = CHILD_LEVEL[type(desc)]
    assert level is not None
    for child in desc.children:
        if isinstance(child, ast.Reference):
            _, problem = lexicon.resolve(child, level)
            out += [problem] if problem else []
        else:
            out += _check_tree(child, lexicon)
    if isinstance(desc, ast.ElementaryGesture):
        out += _check_arms(desc, lexicon)
    return out


def _check_seq_gestem(sg: ast.SeqGestem) -> list[Diagnostic]:
    out = []
    first = sg.items[0]
    kind = _ITEM_KIND[type(first)]
    for item in sg.items[1:]:
        other = _ITEM_KIND[type(item)]
        if other != kind:
            out.append(
                error(
                    f"this seq-gestem holds {kind}s; a {other} cannot follow them",
                    item.span,
                    hint=f"put the {other} in a seq-gestem of its own",
                    related=((f"first {kind}", first.span),),
                )
            )
    movements = [item for item in sg.items if isinstance(item, ast.Movement)]
    if movements:
        out += _check_first_here(movements[0])
    for item in sg.items:
        if isinstance(item, ast.Movement):
            out += _check_count(item)
        elif isinstance(item, ast.Orientation):
            out += _check_orientation(item)
    return out


def _check_first_here(m: ast.Movement) -> list[Diagnostic]:
    """`point(here)` is relative to where the previous movement of its seq-gestem left
    the hand; the first movement has no such place to start from."""
    return [
        error(
            "point(here) needs a movement before it in its seq-gestem",
            loc.span,
            hint="start the seq-gestem with a movement to a place: pointing(point(near, chest))",
        )
        for loc in m.locations
        if isinstance(loc, ast.RelativePoint)
    ]


def _check_count(m: ast.Movement) -> list[Diagnostic]:
    if m.count is None or 1 <= m.count <= MAX_PERIODS:
        return []
    return [
        error(f"{m.primitive} needs between 1 and {MAX_PERIODS} periods, not {m.count}", m.span)
    ]


def _check_orientation(o: ast.Orientation) -> list[Diagnostic]:
    dot = sum(a * b for a, b in zip(o.palm.vector, o.metacarpus.vector, strict=True))
    if abs(dot) < 0.999:
        return []
    return [
        error(
            f"palm '{o.palm.name}' and metacarpus '{o.metacarpus.name}' are parallel: "
            "they cannot give a hand orientation",
            o.span,
            hint="the metacarpus points along the hand, the palm out of it",
        )
    ]


def _explicit_arm(node: ast.SeqGestem | ast.Reference, lexicon: Lexicon) -> ast.Arm | None:
    if node.arm is not None or isinstance(node, ast.SeqGestem):
        return node.arm
    found = lexicon.get(node.id)
    return found.arm if isinstance(found, ast.SeqGestem) else None


def _check_arms(eg: ast.ElementaryGesture, lexicon: Lexicon) -> list[Diagnostic]:
    """An elementary gesture is one arm: its seq-gestems may not name another."""
    out = []
    arm, where = eg.arm, eg.span
    for child in eg.children:
        child_arm = _explicit_arm(child, lexicon)
        if child_arm is None:
            continue
        if arm is None:
            arm, where = child_arm, child.span
        elif child_arm != arm:
            out.append(
                error(
                    f"this seq-gestem is for {child_arm}, but its elementary gesture is for {arm}",
                    child.span,
                    related=((arm, where),),
                )
            )
    return out
