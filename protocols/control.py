"""The runtime's own messages: joining, the clock's ticks and the tick barrier.

A module in another language speaks these to take part in an engine (PROTOCOL.md,
"Writing a module"). They travel on the ``_rt.*`` topics, framed like every message.
"""

from __future__ import annotations

from typing import Annotated, Literal

import msgspec

from .messages import Message, Name

Counts = Annotated[dict[str, Annotated[int, msgspec.Meta(ge=0)]], msgspec.Meta(max_length=4096)]
Subscriptions = Annotated[
    list[Annotated[str, msgspec.Meta(max_length=128)]], msgspec.Meta(max_length=256)
]


class Probe(Message, frozen=True, kw_only=True, tag="probe"):
    """Sent by a module to itself until it comes back: its sockets are then wired."""

    src: Name
    n: int


class Join(Message, frozen=True, kw_only=True, tag="join"):
    """A wired module asks to take part; repeated until welcomed."""

    src: Name
    subscriptions: Subscriptions
    pid: int = 0


class Welcome(Message, frozen=True, kw_only=True, tag="welcome"):
    """The engine's answer to a join, on the module's control topic."""

    src: Name
    accepted: bool = True
    clock: Literal["virtual", "real"] = "virtual"
    rate_hz: float
    stall_timeout: float
    started: bool = False
    reason: str = ""


class Start(Message, frozen=True, kw_only=True, tag="start"):
    """Every member is wired: run ``on_start`` (its messages belong to tick -1)."""


class Tick(Message, frozen=True, kw_only=True, tag="tick"):
    """Run tick ``index`` at time ``t``. ``counts`` holds, under the virtual clock, how
    many messages each topic carried during tick ``index - 1`` (all publishers)."""

    index: int
    t: float
    counts: Counts = msgspec.field(default_factory=dict)


class TickEnd(Message, frozen=True, kw_only=True, tag="tick-end"):
    """A module finished tick ``index`` after publishing ``counts`` messages per topic."""

    src: Name
    index: int
    counts: Counts = msgspec.field(default_factory=dict)


class Stop(Message, frozen=True, kw_only=True, tag="stop"):
    """Run ``on_stop`` and leave."""

    reason: str = ""


class Left(Message, frozen=True, kw_only=True, tag="left"):
    """A module has run ``on_stop`` and closed its sockets."""

    src: Name
    error: str = ""


Control = Probe | Join | Welcome | Start | Tick | TickEnd | Stop | Left
