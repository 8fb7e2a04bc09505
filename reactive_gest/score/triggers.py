"""Checks of the timing relations: every trigger names a part that can fire it.

Events are the start and the end of each part. A part's start waits for its trigger's
event (its parent's start, another part's start or end); its end waits for its own start
and for the ends of its children. A cycle in these waits would never fire: the controller
would hang, so it is refused here. Runs only on a well-formed tree (validate.py).
"""

from __future__ import annotations

from collections.abc import Iterator

from ..qsl.diagnostics import Diagnostic, error
from . import model as m
from .locate import Locator
from .printer import quote

#: Steps of a cycle spelled out in its message.
_SHOWN_STEPS = 6


def _ref(trigger: m.Trigger) -> str | None:
    return trigger.ref if isinstance(trigger, m.AfterEnd | m.AfterStart | m.AtProgress) else None


def check_triggers(score: m.Score, at: Locator) -> Iterator[Diagnostic]:
    index = {p.key: i for i, p in enumerate(score.parts)}
    parent = {index[c]: i for i, p in enumerate(score.parts) for c in p.children}
    bad = False
    for i, part in enumerate(score.parts):
        ref = _ref(part.start)
        if ref is None:
            continue
        where = at.locate(i, "start.ref")
        name = quote(part.key)
        if ref not in index:
            yield error(f"part {name} starts from {quote(ref)}, which is not a part", where)
            bad = True
        elif ref == part.key:
            yield error(f"part {name} cannot start from itself", where)
            bad = True
        elif _is_ancestor(index[ref], i, parent):
            yield error(f"part {name} cannot start from its ancestor {quote(ref)}", where)
            bad = True
    if not bad:
        yield from _cycles(score, index, parent, at)


def _is_ancestor(a: int, i: int, parent: dict[int, int]) -> bool:
    while i in parent:
        i = parent[i]
        if i == a:
            return True
    return False


def _waits(score: m.Score, index: dict[str, int], parent: dict[int, int]) -> list[list[int]]:
    """For each event (2i: start of part i, 2i+1: its end), the events it waits for."""
    waits: list[list[int]] = [[] for _ in range(2 * len(score.parts))]
    for i, part in enumerate(score.parts):
        waits[2 * i + 1].append(2 * i)
        waits[2 * i + 1] += [2 * index[c] + 1 for c in part.children]
        start = part.start
        if isinstance(start, m.WithParent) and i in parent:
            waits[2 * i].append(2 * parent[i])
        elif isinstance(start, m.AfterEnd):
            waits[2 * i].append(2 * index[start.ref] + 1)
        elif isinstance(start, m.AfterStart | m.AtProgress):
            waits[2 * i].append(2 * index[start.ref])
    return waits


def _cycles(
    score: m.Score, index: dict[str, int], parent: dict[int, int], at: Locator
) -> Iterator[Diagnostic]:
    waits = _waits(score, index, parent)
    pending = [len(w) for w in waits]
    unblocks: list[list[int]] = [[] for _ in waits]
    for event, before in enumerate(waits):
        for b in before:
            unblocks[b].append(event)
    ready = [e for e, n in enumerate(pending) if n == 0]
    while ready:
        event = ready.pop()
        for nxt in unblocks[event]:
            pending[nxt] -= 1
            if pending[nxt] == 0:
                ready.append(nxt)
    seen: set[int] = set()
    for event in range(0, len(waits), 2):
        if pending[event] == 0 or event in seen:
            continue
        cycle = _find_cycle(event, waits, pending, seen)
        if cycle is not None:
            first = min(e // 2 for e in cycle if e % 2 == 0)
            turn = cycle.index(2 * first)
            cycle = cycle[turn:] + cycle[:turn]
            yield error(
                f"part {quote(score.parts[first].key)} can never start: " + _spell(score, cycle),
                at.locate(first, "start"),
            )


def _find_cycle(
    event: int, waits: list[list[int]], pending: list[int], seen: set[int]
) -> list[int] | None:
    """Walk back through blocked events until one repeats; None if the walk meets old ground."""
    path: list[int] = []
    position: dict[int, int] = {}
    while event not in position:
        if event in seen:
            seen.update(path)
            return None
        position[event] = len(path)
        path.append(event)
        event = next(b for b in waits[event] if pending[b] > 0)
    seen.update(path)
    return path[position[event] :]


def _spell(score: m.Score, cycle: list[int]) -> str:
    def name(event: int) -> str:
        kind = "start" if event % 2 == 0 else "end"
        return f"the {kind} of {quote(score.parts[event // 2].key)}"

    steps = [name(e) for e in cycle[:_SHOWN_STEPS]]
    more = ", ..." if len(cycle) > _SHOWN_STEPS else ""
    return "it waits for " + ", which waits for ".join(steps[1:] + steps[:1]) + more
