"""The real-time controller (paper section 5.2): plays Scores on the clock.

Each tick it fires the triggers that are due (`Scheduler.advance`) and publishes the
tracks they start on `target.<chain>`, and `started` / `ended` events for every part; the
chains' `reached` / `unreachable` events end the parts they finish. Scores queue up and
play one after the other; when none is left the avatar goes back to rest (arms down,
hands relaxed) and `rest` is published.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import Any

from ..protocols import topics
from ..protocols.messages import Event
from ..runtime.clock import Tick
from ..runtime.module import Module
from ..score.model import Chain, Score, Track
from ..score.schedule import Action, Dispatch, PartEvent, Scheduler
from .tracks import track_message

REST_KEY = "rest"


@dataclass
class _Playing:
    request_id: int
    scheduler: Scheduler


class RtcModule(Module):
    """Plays queued Scores; `rest` holds the track that takes each chain back to rest."""

    subscriptions = (topics.EVENT,)

    def __init__(self, rest: dict[Chain, Track], name: str = "rtc") -> None:
        super().__init__(name)
        self.rest = rest
        self.queue: deque[tuple[int, Score]] = deque()
        self.playing: _Playing | None = None
        self.resting: set[str] = set()
        self.at_rest = True
        self.performed: list[int] = []

    def perform(self, score: Score, request_id: int = 0) -> None:
        """Queue `score`: it starts when what is playing ends."""
        self.queue.append((request_id, score))
        self.at_rest = False

    @property
    def idle(self) -> bool:
        """Nothing queued, nothing playing, the avatar back at rest."""
        return self.playing is None and not self.queue and self.at_rest

    async def on_tick(self, tick: Tick) -> None:
        t = tick.t
        if self.playing is None and self.queue:
            request_id, score = self.queue.popleft()
            self.resting.clear()
            self.playing = _Playing(request_id, Scheduler(score, t0=t))
        if self.playing is not None:
            self._send(self.playing.scheduler.advance(t), t)
            self._after(t)

    async def on_message(self, topic: str, message: Any) -> None:
        if not isinstance(message, Event) or message.chain is None or message.index is None:
            return
        if message.kind not in ("reached", "unreachable"):
            return
        t = self.tick.t
        if message.key == REST_KEY:
            self.resting.discard(message.chain)
            if not self.resting and self.playing is None and not self.at_rest:
                self.at_rest = True
                self._event("rest", REST_KEY, None, t)
            return
        if self.playing is not None and message.request_id == self.playing.request_id:
            done = self.playing.scheduler.target_done(
                message.chain,  # type: ignore[arg-type]
                message.key,
                message.index,
                t,
            )
            self._send(done, t)
            self._after(t)

    def _after(self, t: float) -> None:
        """When a Score has ended: the next one, or back to rest."""
        if self.playing is None or not self.playing.scheduler.done:
            return
        self.performed.append(self.playing.request_id)
        self.playing = None
        if self.queue:
            return
        self.resting = set(self.rest)
        for chain, track in self.rest.items():
            self.publish(topics.target(chain), track_message(track, REST_KEY, t))

    def _send(self, actions: list[Action], t: float) -> None:
        assert self.playing is not None
        rid = self.playing.request_id
        for action in actions:
            if isinstance(action, Dispatch):
                track = Track(action.chain, action.targets, action.coarticulated)
                self.publish(topics.target(action.chain), track_message(track, action.leaf, t, rid))
            elif isinstance(action, PartEvent):
                self._event(action.kind, action.key, action.name, action.t, action.arm)

    def _event(
        self, kind: str, key: str, name: str | None, t: float, arm: str | None = None
    ) -> None:
        rid = self.playing.request_id if self.playing is not None else 0
        message = Event(
            request_id=rid,
            description_id=name or key,
            kind=kind,  # type: ignore[arg-type]
            t=max(t, 0.0),
            arm=arm,
            key=key,
        )
        self.publish(topics.EVENT, message)
