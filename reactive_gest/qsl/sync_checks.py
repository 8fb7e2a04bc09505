"""Checks of the synchronisation rules written in a description's header.

A rule names parts of the description it stands in: any named description or reference
inside it (references followed), plus, for ``repeat``, descriptions of the next level
down taken from the lexicon (the crowd example's ``repeat(3) config-crowd``).
``synchro-abs`` may also name the description itself.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass

from . import ast
from .diagnostics import Diagnostic, did_you_mean, error
from .lexicon import CHILD_LEVEL, Lexicon
from .vocabulary import MAX_DELAY_SECONDS, MAX_REPEAT

_SELF = -1


@dataclass(frozen=True)
class Part:
    """A named part of a description, with the parts that enclose it."""

    name: str
    level: type
    span: ast.Span
    ancestors: frozenset[int]


class _Scope:
    def __init__(self, desc: ast.Description, lexicon: Lexicon) -> None:
        self.desc, self.lexicon = desc, lexicon
        self.parts: list[Part] = []
        self.by_name: dict[str, list[int]] = defaultdict(list)
        self._add_children(desc, frozenset())

    def _add(self, name: str, level: type, span: ast.Span, ancestors: frozenset[int]) -> int:
        self.parts.append(Part(name, level, span, ancestors))
        self.by_name[name].append(len(self.parts) - 1)
        return len(self.parts) - 1

    def _add_children(self, desc: ast.Description, ancestors: frozenset[int]) -> None:
        if isinstance(desc, ast.SeqGestem):
            return
        level = CHILD_LEVEL[type(desc)]
        assert level is not None
        for child in desc.children:
            if isinstance(child, ast.Reference):
                found = self.lexicon.get(child.id)
                if found is None or not isinstance(found, level):
                    continue
                self.add_tree(found, child.id, child.span, ancestors)
            elif child.id is not None:
                self.add_tree(child, child.id, child.span, ancestors)
            else:
                self._add_children(child, ancestors)

    def add_tree(
        self, desc: ast.Description, name: str, span: ast.Span, ancestors: frozenset[int]
    ) -> None:
        index = self._add(name, type(desc), span, ancestors)
        self._add_children(desc, ancestors | {index})


def check_rules(desc: ast.Description, lexicon: Lexicon) -> list[Diagnostic]:
    """Bounds, scope, ambiguity, nesting and cycles of ``desc``'s rules."""
    if not desc.rules:
        return []
    scope = _Scope(desc, lexicon)
    out: list[Diagnostic] = []
    for rule in desc.rules:
        if isinstance(rule, ast.Repeat):
            out += _check_repeat(rule, scope)
    starts: dict[int, ast.Span] = {}
    after: dict[int, int] = {}
    for rule in desc.rules:
        if isinstance(rule, ast.Repeat):
            continue
        out += _check_bounds(rule)
        target = _resolve(rule.target, rule.span, scope, out, allow_self=True)
        if target is None:
            continue
        if target in starts:
            out.append(
                error(
                    f"the start of '{rule.target}' is already set",
                    rule.span,
                    related=(("set", starts[target]),),
                )
            )
        starts[target] = rule.span
        if isinstance(rule, ast.Synchro1 | ast.Synchro2):
            reference = _resolve(rule.reference, rule.span, scope, out, allow_self=False)
            if reference is not None and _related(target, reference, scope, rule, out):
                after[target] = reference
    out += _check_cycles(after, scope, starts)
    return out


def _check_bounds(rule: ast.Synchro1 | ast.Synchro2 | ast.SynchroAbs) -> list[Diagnostic]:
    if isinstance(rule, ast.Synchro1):
        if not 0 <= rule.percent <= 100:
            return [
                error(f"synchro1 takes a percentage from 0 to 100, not {rule.percent:g}", rule.span)
            ]
        return []
    seconds = rule.delay.seconds
    if not 0 <= seconds <= MAX_DELAY_SECONDS:
        return [
            error(
                f"a delay must be from 0 to {MAX_DELAY_SECONDS:g} sec, not "
                f"{rule.delay.value:g} {rule.delay.unit}",
                rule.span,
            )
        ]
    return []


def _check_repeat(rule: ast.Repeat, scope: _Scope) -> list[Diagnostic]:
    out = []
    if not 1 <= rule.count <= MAX_REPEAT:
        out.append(
            error(f"repeat takes a count from 1 to {MAX_REPEAT}, not {rule.count}", rule.span)
        )
    level = CHILD_LEVEL[type(scope.desc)]
    for name in rule.ids:
        if name in scope.by_name:
            _resolve(name, rule.span, scope, out, allow_self=False)
            continue
        found = scope.lexicon.get(name)
        if found is not None and level is not None and isinstance(found, level):
            scope.add_tree(found, name, rule.span, frozenset())
        elif name == scope.desc.id:
            out.append(error(f"'{name}' cannot repeat itself from its own header", rule.span))
        else:
            _resolve(name, rule.span, scope, out, allow_self=False)
    return out


def _resolve(
    name: str, span: ast.Span, scope: _Scope, out: list[Diagnostic], allow_self: bool
) -> int | None:
    found = scope.by_name.get(name, [])
    if len(found) == 1:
        return found[0]
    if allow_self and name == scope.desc.id:
        return _SELF
    where = ast.LEVEL[type(scope.desc)]
    if found:
        related = tuple(("one is", scope.parts[i].span) for i in found)
        out.append(
            error(
                f"'{name}' names {len(found)} parts of this {where}",
                span,
                hint="give the parts ids of their own",
                related=related,
            )
        )
        return None
    hint = did_you_mean(name, list(scope.by_name))
    longer = [n for n in scope.by_name if n.startswith(name + " ")]
    if longer:
        hint = f'an id of several words is quoted in a rule: "{longer[0]}"'
    if hint is None and scope.lexicon.get(name) is not None:
        hint = f"a rule names parts of the {where} it stands in"
    out.append(error(f"'{name}' is not a part of this {where}", span, hint=hint))
    return None


def _related(
    target: int, reference: int, scope: _Scope, rule: ast.Rule, out: list[Diagnostic]
) -> bool:
    """A rule cannot tie a part to itself or to a part that holds it."""
    if target == _SELF:
        out.append(error("only synchro-abs may name the description it stands in", rule.span))
        return False
    if target == reference:
        out.append(error("a rule cannot synchronise a part with itself", rule.span))
        return False
    if reference in scope.parts[target].ancestors or target in scope.parts[reference].ancestors:
        out.append(error("a rule cannot synchronise a part with a part that holds it", rule.span))
        return False
    return True


def _check_cycles(
    after: dict[int, int], scope: _Scope, starts: dict[int, ast.Span]
) -> list[Diagnostic]:
    out = []
    reported: set[int] = set()
    for start in after:
        seen = [start]
        node = after.get(start)
        while node is not None and node not in seen:
            seen.append(node)
            node = after.get(node)
        if node == start and start not in reported:
            reported.update(seen)
            names = " -> ".join(scope.parts[i].name for i in [*seen, start])
            out.append(error(f"these rules wait on each other: {names}", starts[start]))
    return out
