"""The canonical QSL text of a tree: two-space indents, one item or rule per line.

Canonical means: ``parend elementary-gesture``; ``pointing(point(...))`` for a bare
point; ``f-`` on every modifier; directions lateral-sagittal-vertical; ids quoted only
when a word of theirs would read as a keyword. Comments are kept, each beside the line
it was written next to.
"""

from __future__ import annotations

import re

from . import ast

_INDENT = "  "
_BARE_WORD = re.compile(r'[^\s(),"#%]+')
#: Words that end an id (an ident-body or a rule follows) or open a line as a keyword.
_STOP_WORDS = frozenset(
    {
        "begin",
        "end",
        "parbegin",
        "parend",
        "parent",
        "left-arm",
        "right-arm",
        "synchro1",
        "synchro2",
        "synchro-abs",
        "repeat",
    }
)
#: Words that, first on a seq-gestem's header, would start its items.
_ITEM_WORDS = frozenset(
    {
        "pointing",
        "straight-line",
        "curve",
        "ellipse",
        "wave",
        "zigzag",
        "spiral",
        "point",
        "configuration",
        "orientation",
    }
)

_Line = tuple[str, int | None]  # text, the source line it stands for


def format_document(document: ast.Document) -> str:
    """The canonical text of ``document``, comments included, ending in a newline."""
    lines: list[_Line] = []
    for i, desc in enumerate(document.descriptions):
        if i:
            lines.append(("", None))
        lines += _description(desc, 0)
    return _with_comments(lines, document.comments)


# ---- words ------------------------------------------------------------------------------


def format_id(name: str) -> str:
    """An id as a header or reference line writes it."""
    words = name.split(" ")
    bare = all(_BARE_WORD.fullmatch(w) and w not in _STOP_WORDS for w in words)
    if bare and words[0] not in _ITEM_WORDS:
        return name
    return f'"{name}"'


def format_rule_id(name: str) -> str:
    """An id inside a rule: one bare word, else quoted."""
    return name if " " not in name and format_id(name) == name else f'"{name}"'


def format_number(value: float) -> str:
    if value == int(value) and abs(value) < 1e15:
        return str(int(value))
    return repr(value)


# ---- items ------------------------------------------------------------------------------


def format_location(loc: ast.Location) -> str:
    if isinstance(loc, ast.SpacePoint):
        parts = [loc.direction.name] + ([loc.distance] if loc.distance else [])
    elif isinstance(loc, ast.RelativePoint):
        parts = ["here"] + ([loc.direction.name] if loc.direction else [])
        parts += [loc.size] if loc.size else []
    else:
        parts = [loc.proximity, loc.body_location]
        parts += [loc.direction.name] if loc.direction else []
    return f"point({', '.join(parts)})"


def format_item(item: ast.Item) -> str:
    if isinstance(item, ast.Movement):
        args = [format_location(loc) for loc in item.locations]
        args += [str(item.count)] if item.count is not None else []
        return f"{item.primitive}({', '.join(args)})"
    if isinstance(item, ast.Configuration):
        mods = [f"{m.kind}({', '.join(m.fingers)})" for m in item.modifiers]
        return f"configuration({', '.join([item.basic, *mods])})"
    args = [item.palm.name, item.metacarpus.name] + ([item.kind] if item.kind else [])
    return f"orientation({', '.join(args)})"


def format_rule(rule: ast.Rule) -> str:
    if isinstance(rule, ast.Synchro1):
        ids = f"{format_rule_id(rule.target)} {format_rule_id(rule.reference)}"
        return f"synchro1 at ({format_number(rule.percent)}) % from {ids}"
    if isinstance(rule, ast.Synchro2):
        ids = f"{format_rule_id(rule.target)} {format_rule_id(rule.reference)}"
        return f"synchro2 at ({_delay(rule.delay)} from {ids}"
    if isinstance(rule, ast.SynchroAbs):
        return f"synchro-abs after ({_delay(rule.delay)} {format_rule_id(rule.target)}"
    ids = " ".join(format_rule_id(i) for i in rule.ids)
    return f"repeat({rule.count}) {ids}"


def _delay(d: ast.Duration) -> str:
    return f"{format_number(d.value)}) {d.unit}"


# ---- blocks -----------------------------------------------------------------------------


def _line(desc: ast.Description | ast.Reference | ast.Item | ast.Rule) -> int | None:
    span = desc.span
    return None if span is ast.NO_SPAN else span.start.line


def _end_line(desc: ast.Description) -> int | None:
    return None if desc.span is ast.NO_SPAN else desc.span.end.line


def _description(desc: ast.Description, depth: int) -> list[_Line]:
    pad, inner = _INDENT * depth, _INDENT * (depth + 1)
    level = ast.LEVEL[type(desc)]
    opener = "parbegin" if isinstance(desc, ast.ElementaryGesture) else "begin"
    closer = "parend" if isinstance(desc, ast.ElementaryGesture) else "end"
    head = " ".join(
        w for w in (opener, level, format_id(desc.id) if desc.id else "", desc.arm or "") if w
    )
    lines: list[_Line] = [(pad + head, _line(desc))]
    lines += [(inner + format_rule(r), _line(r)) for r in desc.rules]
    if isinstance(desc, ast.SeqGestem):
        lines += [(inner + format_item(item), _line(item)) for item in desc.items]
    else:
        for child in desc.children:
            if isinstance(child, ast.Reference):
                text = format_id(child.id) + (f" {child.arm}" if child.arm else "")
                lines.append((inner + text, _line(child)))
            else:
                lines += _description(child, depth + 1)
    lines.append((f"{pad}{closer} {level}", _end_line(desc)))
    return lines


def _with_comments(lines: list[_Line], comments: tuple[ast.Comment, ...]) -> str:
    """Put every comment back: own-line ones before the line that followed them, trailing
    ones at the end of the line they ended."""
    out: list[str] = []
    pending = sorted(comments, key=lambda c: c.line)
    k = 0
    for index, (text, source_line) in enumerate(lines):
        if source_line is not None:
            indent = text[: len(text) - len(text.lstrip())]
            while k < len(pending) and pending[k].line < source_line:
                out.append(indent + pending[k].text)
                if pending[k].blank_after and not pending[k].trailing:
                    out.append("")
                k += 1
            while k < len(pending) and pending[k].line == source_line and pending[k].trailing:
                if not _later_line_on(lines, index, source_line):
                    text = f"{text}  {pending[k].text}"
                    k += 1
                else:
                    break
        out.append(text)
    out += [c.text for c in pending[k:]]
    return "\n".join(out).rstrip("\n") + "\n" if out else ""


def _later_line_on(lines: list[_Line], index: int, source_line: int) -> bool:
    """Whether a later output line stands for the same source line (one-line blocks)."""
    return any(line == source_line for _, line in lines[index + 1 :])
