"""The typed QSL syntax tree: frozen dataclasses that keep their source spans.

Spans take no part in equality, so a tree parsed from a reformatted file equals the
tree parsed from the original. Defaults the paper gives (medial distance, relative
orientation) are left as ``None`` when the text omits them: the tree says what was
written, and the compiler applies the defaults.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal, TypeAlias


@dataclass(frozen=True, order=True)
class Position:
    """A place in a source text: 1-based line and column."""

    line: int
    column: int


@dataclass(frozen=True)
class Span:
    """Where a node stands in its source, ``end`` being just past its last character."""

    source: str
    start: Position
    end: Position

    def __str__(self) -> str:
        return f"{self.source}:{self.start.line}:{self.start.column}"


NO_SPAN = Span("<generated>", Position(1, 1), Position(1, 1))


# ---- space ----------------------------------------------------------------------------


@dataclass(frozen=True)
class Direction:
    """A direction as at most one word per axis (lateral, sagittal, vertical)."""

    lateral: Literal["left", "right"] | None = None
    sagittal: Literal["forward", "backward"] | None = None
    vertical: Literal["up", "down"] | None = None
    span: Span = field(default=NO_SPAN, compare=False, repr=False)

    @property
    def words(self) -> tuple[str, ...]:
        return tuple(w for w in (self.lateral, self.sagittal, self.vertical) if w is not None)

    @property
    def name(self) -> str:
        """The canonical spelling, lateral-sagittal-vertical (``right-forward-up``)."""
        return "-".join(self.words)

    @property
    def vector(self) -> tuple[float, float, float]:
        """Unit vector in the body frame: x to the signer's right, y forward, z up."""
        x = {"left": -1.0, "right": 1.0, None: 0.0}[self.lateral]
        y = {"backward": -1.0, "forward": 1.0, None: 0.0}[self.sagittal]
        z = {"down": -1.0, "up": 1.0, None: 0.0}[self.vertical]
        norm = (x * x + y * y + z * z) ** 0.5
        return (x / norm, y / norm, z / norm)


Distance: TypeAlias = Literal["proximal", "medial", "distal", "extended"]
Proximity: TypeAlias = Literal["near", "contact"]
Arm: TypeAlias = Literal["left-arm", "right-arm"]


@dataclass(frozen=True)
class SpacePoint:
    """``point(direction[, distance])``: a place in the sign space."""

    direction: Direction
    distance: Distance | None = None
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True)
class BodyPoint:
    """``point(near|contact, body-location[, direction])``: a place at the body."""

    proximity: Proximity
    body_location: str
    direction: Direction | None = None
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


Size: TypeAlias = Literal["small", "medium", "large"]


@dataclass(frozen=True)
class RelativePoint:
    """``point(here[, direction[, size]])``: where the hand is when its movement starts,
    or one step of ``size`` from there in ``direction``."""

    direction: Direction | None = None
    size: Size | None = None
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


Location: TypeAlias = SpacePoint | BodyPoint | RelativePoint


# ---- gestems --------------------------------------------------------------------------


@dataclass(frozen=True)
class Movement:
    """A movement primitive: its locations and, for wave/zigzag/spiral, a count."""

    primitive: str
    locations: tuple[Location, ...]
    count: int | None = None
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True)
class Modifier:
    """A finger modifier such as ``f-spread(index, middle)``; ``kind`` keeps the ``f-``."""

    kind: str
    fingers: tuple[str, ...]
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True)
class Configuration:
    """``configuration(basic[, modifiers])``: a hand shape."""

    basic: str
    modifiers: tuple[Modifier, ...] = ()
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True)
class Orientation:
    """``orientation(palm, metacarpus[, relative|absolute])``."""

    palm: Direction
    metacarpus: Direction
    kind: Literal["relative", "absolute"] | None = None
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


Item: TypeAlias = Movement | Configuration | Orientation


# ---- synchronisation ------------------------------------------------------------------


@dataclass(frozen=True)
class Duration:
    """A delay as written: a number and its unit."""

    value: float
    unit: Literal["ms", "sec"]

    @property
    def seconds(self) -> float:
        return self.value / 1000.0 if self.unit == "ms" else self.value


@dataclass(frozen=True)
class Synchro1:
    """``synchro1 at (p) % from A B``: A starts when B is p% through."""

    percent: float
    target: str
    reference: str
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True)
class Synchro2:
    """``synchro2 at (d) ms|sec from A B``: A starts d after B starts."""

    delay: Duration
    target: str
    reference: str
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True)
class SynchroAbs:
    """``synchro-abs after (d) ms|sec A``: A starts d after the performance starts."""

    delay: Duration
    target: str
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True)
class Repeat:
    """``repeat(n) A [B ...]``: the listed descriptions run n times in sequence."""

    count: int
    ids: tuple[str, ...]
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


Rule: TypeAlias = Synchro1 | Synchro2 | SynchroAbs | Repeat


# ---- hierarchy ------------------------------------------------------------------------


@dataclass(frozen=True)
class Reference:
    """A line naming a description defined elsewhere, e.g. ``Thank you right-arm``."""

    id: str
    arm: Arm | None = None
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True)
class SeqGestem:
    """A sequence of items of one kind: movements, configurations or orientations."""

    id: str | None
    items: tuple[Item, ...]
    arm: Arm | None = None
    rules: tuple[Rule, ...] = ()
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True)
class ElementaryGesture:
    """What one arm does: its seq-gestems run in parallel."""

    id: str | None
    children: tuple[SeqGestem | Reference, ...]
    arm: Arm | None = None
    rules: tuple[Rule, ...] = ()
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True)
class Gesture:
    """Elementary gestures: parallel across arms, in sequence on one arm."""

    id: str | None
    children: tuple[ElementaryGesture | Reference, ...]
    arm: Arm | None = None
    rules: tuple[Rule, ...] = ()
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True)
class Phrase:
    """Gestures in sequence."""

    id: str | None
    children: tuple[Gesture | Reference, ...]
    arm: Arm | None = None
    rules: tuple[Rule, ...] = ()
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


Description: TypeAlias = Phrase | Gesture | ElementaryGesture | SeqGestem

#: The level names used in messages and in the JSON form.
LEVEL: dict[type, str] = {
    Phrase: "phrase",
    Gesture: "gesture",
    ElementaryGesture: "elementary-gesture",
    SeqGestem: "seq-gestem",
}


@dataclass(frozen=True)
class Comment:
    """A ``#`` comment, kept so that the formatter never drops one."""

    text: str
    line: int
    trailing: bool
    blank_after: bool = False


@dataclass(frozen=True)
class Document:
    """One QSL source: its top-level descriptions in order."""

    descriptions: tuple[Description, ...]
    source: str = field(default="<string>", compare=False)
    comments: tuple[Comment, ...] = field(default=(), compare=False, repr=False)
