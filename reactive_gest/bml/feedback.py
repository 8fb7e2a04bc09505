"""BML 1.0 feedback: the messages a realizer sends back, and following a block's
performance to send them as its sync points happen.

Each message is one XML element on one line, in the BML 1.0 namespace:
``predictionFeedback`` when a block is scheduled, ``blockProgress`` (``bml1:start``,
``bml1:end``), ``syncPointProgress`` (``bml1:g1:stroke``, ``time`` from the block's start,
``globalTime`` on the engine's clock) and ``warningFeedback``. Times are in seconds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from xml.sax.saxutils import escape, quoteattr

from .model import BmlWarning
from .phases import SyncEvent
from .realize import Realized

BML_NAMESPACE = "http://www.bml-initiative.org/bml/bml-1.0"
#: The namespace of this realizer's own attributes in feedback (the speech timing).
OWN_NAMESPACE = "urn:reactive-gest:bml"


def _attrs(pairs: list[tuple[str, str]]) -> str:
    return "".join(f" {k}={quoteattr(v)}" for k, v in pairs)


def _seconds(t: float) -> str:
    return f"{t:.3f}"


def prediction(realized: Realized, start: float) -> str:
    """The ``predictionFeedback`` of a block that starts at ``start`` (engine clock): each
    performed behaviour with its predicted sync point times (engine clock)."""
    block = realized.block
    inner = []
    for bid, times in realized.times.items():
        kind = realized.kinds[bid]
        pairs = [("id", bid)] + [(p, _seconds(start + t)) for p, t in times.items()]
        inner.append(f"<{kind}{_attrs(pairs)}/>")
    pairs = [
        ("id", block.id),
        ("globalStart", _seconds(start)),
        ("globalEnd", _seconds(start + realized.duration)),
    ]
    if realized.speech_timing is not None:
        pairs.append(("rg:speechTiming", realized.speech_timing))
    body = f"<bml{_attrs(pairs)}>{''.join(inner)}</bml>"
    head = _attrs(
        [("xmlns", BML_NAMESPACE), ("xmlns:rg", OWN_NAMESPACE), ("characterId", block.character)]
    )
    return f"<predictionFeedback{head}>{body}</predictionFeedback>"


def block_progress(block_id: str, which: str, t: float, character: str) -> str:
    pairs = [("xmlns", BML_NAMESPACE), ("id", f"{block_id}:{which}"), ("globalTime", _seconds(t))]
    return f"<blockProgress{_attrs([*pairs, ('characterId', character)])}/>"


def sync_progress(
    block_id: str, behaviour: str, sync: str, time: float, t: float, character: str
) -> str:
    pairs = [
        ("xmlns", BML_NAMESPACE),
        ("id", f"{block_id}:{behaviour}:{sync}"),
        ("time", _seconds(time)),
        ("globalTime", _seconds(t)),
        ("characterId", character),
    ]
    return f"<syncPointProgress{_attrs(pairs)}/>"


def warning(w: BmlWarning, character: str) -> str:
    pairs = [("xmlns", BML_NAMESPACE), ("id", w.id), ("type", w.type)]
    text = " ".join(w.description.split())
    if w.span.source != "<generated>":
        text = f"{w.span}: {text}"
    head = _attrs([*pairs, ("characterId", character)])
    return f"<warningFeedback{head}>{escape(text)}</warningFeedback>"


@dataclass
class _Pending:
    behaviour: str
    points: list[tuple[str, SyncEvent | None, float]]
    next: int = 0


class Progress:
    """Follows one block's performance: give it the performance's events (and the time,
    for the sync points the block's clock marks); it gives the feedback, in order, each
    message once."""

    def __init__(self, realized: Realized) -> None:
        self.realized = realized
        self.block_id = realized.block.id
        self.character = realized.block.character
        self.t0: float | None = None
        self.ended = False
        self._pending = [
            _Pending(bid, [(p, realized.events[bid].get(p), t) for p, t in times.items()])
            for bid, times in realized.times.items()
        ]

    def event(
        self, kind: str, key: str, t: float, chain: str | None = None, index: int | None = None
    ) -> list[str]:
        """The feedback an event of the performance brings (engine clock ``t``)."""
        out: list[str] = []
        if self.ended:
            return out
        if key == self.block_id and kind == "started" and self.t0 is None:
            self.t0 = t
            out.append(block_progress(self.block_id, "start", t, self.character))
        if self.t0 is None:
            if key == self.block_id and kind == "ended":  # dropped before it started
                self.ended = True
                out.append(block_progress(self.block_id, "end", t, self.character))
            return out
        out += self.time(t)
        for pending in self._pending:
            for i in range(pending.next, len(pending.points)):
                mark = pending.points[i][1]
                if mark is not None and _matches(mark, kind, key, chain, index):
                    last = i  # the points after it that this event marks too
                    while last + 1 < len(pending.points) and pending.points[last + 1][1] == mark:
                        last += 1
                    out += self._through(pending, last, t)
                    break
        if key == self.block_id and kind == "ended":
            self.ended = True
            out.append(block_progress(self.block_id, "end", t, self.character))
        return out

    def time(self, t: float) -> list[str]:
        """The sync points the block's clock marks that are due at ``t``."""
        if self.t0 is None or self.ended:
            return []
        out: list[str] = []
        for pending in self._pending:
            while pending.next < len(pending.points):
                _, mark, at = pending.points[pending.next]
                if mark is not None or self.t0 + at > t + 1e-9:
                    break
                out += self._through(pending, pending.next, self.t0 + at)
        return out

    def _through(self, pending: _Pending, last: int, t: float) -> list[str]:
        """Every point of a behaviour up to ``last`` that has not been said, at ``t``: a
        behaviour's points come in their order even when one event marks several."""
        assert self.t0 is not None
        out = []
        for name, _, _ in pending.points[pending.next : last + 1]:
            out.append(
                sync_progress(
                    self.block_id, pending.behaviour, name, t - self.t0, t, self.character
                )
            )
        pending.next = last + 1
        return out

    @property
    def next_due(self) -> float:
        """When the next sync point the clock marks is due (engine clock; inf: none)."""
        if self.t0 is None:
            return math.inf
        due = [
            self.t0 + p.points[p.next][2]
            for p in self._pending
            if p.next < len(p.points) and p.points[p.next][1] is None
        ]
        return min(due, default=math.inf)


def _matches(mark: SyncEvent, kind: str, key: str, chain: str | None, index: int | None) -> bool:
    if mark.kind != kind or mark.key != key:
        return False
    return mark.index is None or (mark.chain == chain and mark.index == index)
