"""The messages of protocol version 1, as msgspec Structs.

Every message is a msgpack map with a ``type`` tag and the protocol version ``v``. Arrays
travel outside the map: the map holds ``{"dtype": "<f8", "shape": [...]}`` in the array's
field and the raw little-endian bytes follow as the payload frame (see `codec`). A message
carries at most one array, so a frame triple ``[topic, header, payload]`` holds any message.
"""

from __future__ import annotations

from typing import Annotated, ClassVar, Literal

import msgspec
import numpy as np
from numpy.typing import NDArray

PROTOCOL_VERSION = 1

FloatArray = NDArray[np.float64]
Text = Annotated[str, msgspec.Meta(max_length=1 << 20)]
Name = Annotated[str, msgspec.Meta(max_length=256)]
RequestId = Annotated[int, msgspec.Meta(ge=0, le=2**53)]
Seconds = Annotated[float, msgspec.Meta(ge=0.0)]
Ref = Annotated[str, msgspec.Meta(max_length=128)]

Mode = Literal["queue", "now", "after"]
#: How a command's text is written: QSL, or gestural SiGML (HamNoSys; docs/sigml.md).
TextFormat = Literal["qsl", "sigml"]
Frame = Literal["relative", "absolute"]
#: The most targets one track message may hold.
MAX_TRACK_TARGETS = 10_000
#: The most ticks one state or pose block may hold.
MAX_BLOCK_TICKS = 1024
EventKind = Literal["started", "ended", "reached", "unreachable", "rest", "error", "module-died"]
TargetKind = Literal["position", "orientation", "configuration"]
#: The longest Score JSON a `play` order carries (the whole order fits a bus message).
MAX_SCORE_JSON = 3 << 20
SystemKind = Literal[
    "module-joined",
    "module-started",
    "module-stopped",
    "module-failed",
    "module-died",
    "overrun",
    "message-refused",
]


class Message(
    msgspec.Struct, frozen=True, kw_only=True, tag_field="type", forbid_unknown_fields=True
):
    """Base of every message: the protocol version travels in each one."""

    #: The name of the field that holds the message's array, if any (sent as the payload).
    array_field: ClassVar[str | None] = None
    v: int = PROTOCOL_VERSION


# ---- commands (client -> gateway, request/reply) ---------------------------------------


class Perform(Message, frozen=True, kw_only=True, tag="perform"):
    """Perform QSL text, or an id from the loaded lexicon (exactly one of the two); the
    text is SiGML where ``format`` says so."""

    ref: Ref = ""
    qsl: Text | None = None
    id: Name | None = None
    mode: Mode = "queue"
    after: RequestId | None = None
    format: TextFormat = "qsl"


class Interrupt(Message, frozen=True, kw_only=True, tag="interrupt"):
    """Stop what is playing and return smoothly to rest."""

    ref: Ref = ""


class EstimateRequest(Message, frozen=True, kw_only=True, tag="estimate"):
    """Timing only, no motion: the same source fields as `Perform`."""

    ref: Ref = ""
    qsl: Text | None = None
    id: Name | None = None
    format: TextFormat = "qsl"


class Load(Message, frozen=True, kw_only=True, tag="load"):
    """Add lexicon text (QSL, or SiGML where ``format`` says so); ``name`` is what
    diagnostics call the text."""

    ref: Ref = ""
    text: Text
    name: Name = "<load>"
    format: TextFormat = "qsl"


class Status(Message, frozen=True, kw_only=True, tag="status"):
    """Ask for the engine's state."""

    ref: Ref = ""


class Bml(Message, frozen=True, kw_only=True, tag="bml"):
    """Realize a BML 1.0 block (docs/bml.md): its gestures name descriptions of the
    loaded lexicon and of the co-speech lexicon; its feedback comes on the event stream
    (`feedback` messages) under the request id of the reply."""

    ref: Ref = ""
    xml: Text


class Place(Message, frozen=True, kw_only=True, tag="place"):
    """Put a named target in the scene for BML pointing to aim at: ``position`` in metres
    in the avatar's frame (x to the signer's right, y forward, z up); null removes it."""

    ref: Ref = ""
    name: Name
    position: Annotated[list[float], msgspec.Meta(min_length=3, max_length=3)] | None = None


Command = Perform | Interrupt | EstimateRequest | Load | Status | Bml | Place


# ---- replies (gateway -> client) -------------------------------------------------------


class Estimate(msgspec.Struct, frozen=True, kw_only=True, forbid_unknown_fields=True):
    """When one description starts and how long it lasts, on the engine's clock."""

    description_id: Name
    arm: Name | None = None
    start: Seconds
    duration: Seconds


class Diagnostic(msgspec.Struct, frozen=True, kw_only=True, forbid_unknown_fields=True):
    """One problem, positioned as ``check`` prints it (line and column from 1)."""

    severity: Literal["error", "warning"] = "error"
    message: Text
    source: Name = ""
    line: int = 0
    column: int = 0
    text: Text = ""


class Accepted(Message, frozen=True, kw_only=True, tag="accepted"):
    """The command was taken: its request id and the estimate of every description."""

    ref: Ref = ""
    request_id: RequestId
    #: The key of the performance's root part: its `ended` event ends the request.
    root: Name = ""
    estimates: list[Estimate] = msgspec.field(default_factory=list)
    loaded: list[Name] = msgspec.field(default_factory=list)


class ErrorReply(Message, frozen=True, kw_only=True, tag="error"):
    """The command was refused; nothing was started."""

    ref: Ref = ""
    reason: Literal["invalid", "qsl", "busy", "unknown-id", "protocol", "unavailable"] = "invalid"
    diagnostics: list[Diagnostic] = msgspec.field(default_factory=list)


class StatusReply(Message, frozen=True, kw_only=True, tag="status-reply"):
    """The engine's clock, what is playing and queued, and the messages it dropped."""

    ref: Ref = ""
    t: Seconds
    playing: list[RequestId] = msgspec.field(default_factory=list)
    queued: list[RequestId] = msgspec.field(default_factory=list)
    dropped: int = 0
    modules: list[Name] = msgspec.field(default_factory=list)
    #: Where to subscribe to the event, pose and system streams (the broker's XPUB).
    streams: Name = ""
    #: The clock's rate, and how late its ticks started lately (seconds: median, 99th
    #: percentile, largest over the last few thousand ticks) and how many it missed.
    rate_hz: float = 0.0
    late_p50: float = 0.0
    late_p99: float = 0.0
    late_max: float = 0.0
    missed: int = 0
    #: The pose stream's joints, in the order of a pose's ``q``.
    joints: list[Name] = msgspec.field(default_factory=list)


Reply = Accepted | ErrorReply | StatusReply


# ---- streams (published on topics) -----------------------------------------------------


class Event(Message, frozen=True, kw_only=True, tag="event"):
    """Something happened to a description, at time ``t`` on the engine's clock."""

    request_id: RequestId
    description_id: Name
    kind: EventKind
    t: Seconds
    arm: Name | None = None
    detail: Text = ""
    #: For target events (reached, unreachable): the chain and the target's index in
    #: the description's track; `key` is the part's key in the Score (ids may repeat).
    chain: Name | None = None
    index: int | None = None
    key: Name = ""


class Feedback(Message, frozen=True, kw_only=True, tag="feedback"):
    """One BML feedback message of a `bml` request (an XML element: predictionFeedback,
    blockProgress, syncPointProgress, warningFeedback), at ``t`` on the engine's clock,
    on the event topic."""

    request_id: RequestId
    t: Seconds
    xml: Text


class PoseFrame(Message, frozen=True, kw_only=True, tag="pose"):
    """The whole body's joint angles (radians) at one tick."""

    array_field: ClassVar[str | None] = "q"
    t: Seconds
    seq: int
    q: FloatArray


class PoseBlock(Message, frozen=True, kw_only=True, tag="poses"):
    """Consecutive pose frames in one message (a virtual-clock engine streaming in blocks,
    as `simulate` does): row i of ``q`` (K, J) is frame ``seq + i``, at time ``t[i]``."""

    array_field: ClassVar[str | None] = "q"
    seq: int
    t: Annotated[list[Seconds], msgspec.Meta(max_length=MAX_BLOCK_TICKS)]
    q: FloatArray


class Target(Message, frozen=True, kw_only=True, tag="target"):
    """A target for one chain: a point (3), an orientation (palm 3 + metacarpus 3) or
    joint angles (n), with the accuracy that says when it is reached."""

    array_field: ClassVar[str | None] = "values"
    chain: Name
    kind: TargetKind
    values: FloatArray
    accuracy: float
    t: Seconds
    request_id: RequestId = 0
    description_id: Name = ""
    index: int = 0


class TargetTrack(Message, frozen=True, kw_only=True, tag="track"):
    """A description's targets for one chain, taken in order: ``values`` is (K, n) with a
    point (3), a palm + metacarpus pair (6) or the 20 finger angles per row, and each
    target has its accuracy (m or rad) and coarticulation window (s; 0 = settle)."""

    array_field: ClassVar[str | None] = "values"
    chain: Name
    kind: TargetKind
    values: FloatArray
    accuracy: Annotated[list[float], msgspec.Meta(max_length=MAX_TRACK_TARGETS)]
    window: Annotated[list[float], msgspec.Meta(max_length=MAX_TRACK_TARGETS)]
    frame: Annotated[list[Frame], msgspec.Meta(max_length=MAX_TRACK_TARGETS)] = msgspec.field(
        default_factory=list
    )
    coarticulated: bool = False
    key: Name = ""
    request_id: RequestId = 0
    t: Seconds = 0.0


class ChainState(Message, frozen=True, kw_only=True, tag="state"):
    """One chain's joint angles at one tick."""

    array_field: ClassVar[str | None] = "q"
    chain: Name
    t: Seconds
    seq: int
    q: FloatArray


class StateBlock(Message, frozen=True, kw_only=True, tag="states"):
    """One chain's states of several ticks in one message (streaming in blocks): row i of
    ``q`` (K, n) is the state it would have sent alone during tick ``ticks[i]``, with
    time ``t[i]``."""

    array_field: ClassVar[str | None] = "q"
    chain: Name
    seq: int
    ticks: Annotated[list[int], msgspec.Meta(max_length=MAX_BLOCK_TICKS)]
    t: Annotated[list[Seconds], msgspec.Meta(max_length=MAX_BLOCK_TICKS)]
    q: FloatArray


class SystemEvent(Message, frozen=True, kw_only=True, tag="system"):
    """The runtime's own news: modules joining, stopping, failing or going silent."""

    kind: SystemKind
    module: Name
    t: Seconds = 0.0
    detail: Text = ""


class Play(Message, frozen=True, kw_only=True, tag="play"):
    """The gateway's order to the RTC, on the ``command`` topic: play a compiled Score
    (its JSON form, protocols/score.schema.json) as request ``request_id``."""

    request_id: RequestId
    mode: Mode = "queue"
    after: RequestId | None = None
    score: Annotated[str, msgspec.Meta(max_length=MAX_SCORE_JSON)]


Stream = (
    Event
    | Feedback
    | PoseFrame
    | PoseBlock
    | Target
    | TargetTrack
    | ChainState
    | StateBlock
    | SystemEvent
    | Play
)
