"""A BML block as read: behaviours, their sync attributes, constraints and warnings.

Plain frozen data with the place of every element, so that a warning points into the
block the agent sent (docs/bml.md).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal, TypeAlias

from ..qsl.ast import NO_SPAN, Span

Composition: TypeAlias = Literal["MERGE", "APPEND", "REPLACE"]
Kind: TypeAlias = Literal["gesture", "pointing", "speech", "wait", "unsupported"]

#: The sync points of a gesture (and of pointing), in the order they happen.
GESTURE_SYNCS: tuple[str, ...] = (
    "start",
    "ready",
    "strokeStart",
    "stroke",
    "strokeEnd",
    "relax",
    "end",
)

#: BML 1.0's warning types (``warningFeedback`` ``type``) that this realizer sends.
WarningType: TypeAlias = Literal[
    "PARSING_FAILURE",
    "IMPOSSIBLE_TO_SCHEDULE",
    "BEHAVIOR_TYPE_NOT_SUPPORTED",
    "ATTRIBUTE_NOT_SUPPORTED",
    "NO_SUCH_TARGET",
    "CANNOT_REALIZE",
]


@dataclass(frozen=True)
class BmlWarning:
    """One ``warningFeedback``: its type, the id it is about (``block:behaviour``), why."""

    type: WarningType
    id: str
    description: str
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class SyncRef:
    """A time in a block: ``behaviour:sync+offset``, or ``offset`` seconds from the block's
    start when ``behaviour`` is None."""

    behaviour: str | None
    sync: str
    offset: float = 0.0

    def __str__(self) -> str:
        if self.behaviour is None:
            return f"{self.offset:g}"
        sign = f"{self.offset:+g}" if self.offset else ""
        return f"{self.behaviour}:{self.sync}{sign}"


@dataclass(frozen=True)
class SpeechText:
    """A speech's words, cut at its sync markers: ``pieces[i]`` is the text before marker
    ``markers[i]``, the last piece the text after the last marker."""

    pieces: tuple[str, ...]
    markers: tuple[str, ...]

    @property
    def plain(self) -> str:
        return " ".join(" ".join(p.split()) for p in self.pieces if p.split())


@dataclass(frozen=True)
class Behaviour:
    """One behaviour of a block: what it is, and the times its attributes set."""

    kind: Kind
    id: str
    tag: str
    #: sync point name (canonical, e.g. ``strokeStart``) -> the time it must have
    syncs: tuple[tuple[str, SyncRef], ...] = ()
    lexeme: str | None = None
    mode: Literal["LEFT_HAND", "RIGHT_HAND", "BOTH_HANDS"] | None = None
    target: str | None = None
    speech: SpeechText | None = None
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Constraint:
    """``synchronize`` (all at one time), ``before`` or ``after`` (each listed time before
    or after ``ref``) from a ``<constraint>``."""

    kind: Literal["synchronize", "before", "after"]
    ref: SyncRef | None
    syncs: tuple[SyncRef, ...]
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Block:
    """A ``<bml>`` block."""

    id: str
    character: str
    composition: Composition
    behaviours: tuple[Behaviour, ...]
    constraints: tuple[Constraint, ...]
    warnings: tuple[BmlWarning, ...] = ()
    span: Span = field(default=NO_SPAN, compare=False)
