"""The Score, the quantitative command (paper section 4.3): numeric targets per chain, and
timing kept as relations between parts so that the controller fires them from live events.

A Score is a tree of parts. Inner parts are the QSL descriptions (phrase, gesture,
elementary gesture); leaves are seq-gestems, each holding one `Track` of targets for one
chain. A part starts by its `start` trigger, runs `repeat` times in a row, and ends when
all of its children have ended (a leaf: when its last target is reached or found out of
reach). Every part also carries the compiler's estimate of its start and duration.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Final, Literal, TypeAlias

Side: TypeAlias = Literal["left", "right"]
Chain: TypeAlias = Literal[
    "left-arm", "right-arm", "left-wrist", "right-wrist", "left-hand", "right-hand"
]
CHAINS: Final[tuple[Chain, ...]] = (
    "left-arm",
    "right-arm",
    "left-wrist",
    "right-wrist",
    "left-hand",
    "right-hand",
)
Level: TypeAlias = Literal["phrase", "gesture", "elementary-gesture", "seq-gestem"]
LEVELS: Final[tuple[Level, ...]] = ("phrase", "gesture", "elementary-gesture", "seq-gestem")
Frame: TypeAlias = Literal["relative", "absolute"]
Vec3: TypeAlias = tuple[float, float, float]

#: Angles of one hand: 5 fingers (thumb, index, middle, ring, little) x 4 joints.
HAND_ANGLES: Final = 20


@dataclass(frozen=True)
class Origin:
    """Where a part or target came from in QSL (or in a quantitative file)."""

    path: str
    line: int
    column: int

    def __str__(self) -> str:
        return f"{self.path}:{self.line}:{self.column}"


@dataclass(frozen=True)
class SpatialTarget:
    """A sphere for the hand: reached when the palm centre enters it.

    `window` is the coarticulation time constant tau (s) of eq. (2); 0 means the hand
    settles on the target before the next one is taken.
    """

    position: Vec3
    accuracy: float
    window: float = 0.0
    origin: Origin | None = field(default=None, compare=False)


@dataclass(frozen=True)
class OrientationTarget:
    """Palm and metacarpus directions (unit vectors, body frame) and how they are held."""

    palm: Vec3
    metacarpus: Vec3
    frame: Frame = "relative"
    accuracy: float = 0.1
    window: float = 0.0
    origin: Origin | None = field(default=None, compare=False)


@dataclass(frozen=True)
class ConfigurationTarget:
    """The 20 finger angles of one hand (radians, mimic joints at their coupled values)."""

    angles: tuple[float, ...]
    accuracy: float = 0.05
    window: float = 0.0
    origin: Origin | None = field(default=None, compare=False)


Target: TypeAlias = SpatialTarget | OrientationTarget | ConfigurationTarget

#: The chain kind each target type drives (arm, wrist or hand).
TARGET_KIND: Final[dict[type, str]] = {
    SpatialTarget: "arm",
    OrientationTarget: "wrist",
    ConfigurationTarget: "hand",
}


@dataclass(frozen=True)
class Track:
    """The targets of one seq-gestem, taken in order by one chain's SMS."""

    chain: Chain
    targets: tuple[Target, ...]
    coarticulated: bool = False


@dataclass(frozen=True)
class WithParent:
    """Starts when its parent starts (or when the performance starts, for the root)."""


@dataclass(frozen=True)
class AfterEnd:
    """Starts when the part `ref` ends (sequential composition)."""

    ref: str


@dataclass(frozen=True)
class AfterStart:
    """Starts `delay` seconds after the part `ref` starts (synchro2)."""

    ref: str
    delay: float


@dataclass(frozen=True)
class AtProgress:
    """Starts when the part `ref` is `fraction` through its estimated duration (synchro1)."""

    ref: str
    fraction: float


@dataclass(frozen=True)
class AtTime:
    """Starts `seconds` after the performance starts (synchro-abs)."""

    seconds: float


Trigger: TypeAlias = WithParent | AfterEnd | AfterStart | AtProgress | AtTime


@dataclass(frozen=True)
class Estimate:
    """Expected start (from the performance start) and duration of one run, in seconds."""

    start: float
    duration: float

    @property
    def end(self) -> float:
        return self.start + self.duration


@dataclass(frozen=True)
class Part:
    """A node of the timing tree: a QSL description, or a seq-gestem with its track.

    `key` is unique in the score (generated for descriptions without an id); `name` is the
    QSL id, carried by `started` / `ended` events. `estimate` covers all `repeat` runs.
    """

    key: str
    level: Level
    arm: Side
    start: Trigger = field(default_factory=WithParent)
    children: tuple[str, ...] = ()
    track: Track | None = None
    repeat: int = 1
    name: str | None = None
    estimate: Estimate = field(default_factory=lambda: Estimate(0.0, 0.0))
    origin: Origin | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Score:
    """A whole quantitative command; `parts` lists parents before their children."""

    root: str
    parts: tuple[Part, ...]

    def part(self, key: str) -> Part:
        for part in self.parts:
            if part.key == key:
                return part
        raise KeyError(key)

    def by_key(self) -> dict[str, Part]:
        return {part.key: part for part in self.parts}

    @property
    def duration(self) -> float:
        """The estimated length of the whole performance."""
        return max((p.estimate.end for p in self.parts), default=0.0)
