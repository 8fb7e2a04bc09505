"""The real-time controller (paper section 5.2): plays Scores on the clock.

Each tick it fires the triggers that are due (`Scheduler.advance`) and publishes the
tracks they start on `target.<chain>`, and `started` / `ended` events for every part; the
chains' `reached` / `unreachable` events end the parts they finish. Scores queue up and
play one after the other; when none is left the avatar goes back to rest (arms down,
hands relaxed) and `rest` is published.

Live commands arrive on the `command` topic (`Play`, `Interrupt`, from the gateway).

A module that dies, fails or stops (on `system`) takes its chains out of play until it
joins again: what plays on them ends (`error` with the reason, then `ended`, detail
``interrupted``), queued Scores that need them are dropped the same way, and a return to
rest does not wait for them.
`now` and `interrupt` cut what plays short: its running parts end at once (`ended`, detail
``interrupted``), queued Scores are dropped (their root gets `ended`, detail
``cancelled``) and the chains it held take new targets from where they are, so nothing
jumps: the SMS loops start every new track from their current state.
"""

from __future__ import annotations

import json
import math
from collections import deque
from dataclasses import dataclass
from typing import Any

from ..protocols import topics
from ..protocols.messages import Event, Interrupt, Play, SystemEvent
from ..runtime.clock import Tick
from ..runtime.module import UNTIL_MESSAGE, Module
from ..score.json_form import ScoreJsonError, score_from_json
from ..score.model import Chain, Score, Track
from ..score.schedule import Action, Dispatch, PartEvent, Scheduler
from .tracks import REST_KEY, note_availability, score_chains, track_message

#: Scores waiting behind the one that plays; a `Play` past this is refused with `error`.
MAX_QUEUED = 256


@dataclass
class _Playing:
    request_id: int
    scheduler: Scheduler


class RtcModule(Module):
    """Plays queued Scores; `rest` holds the track that takes each chain back to rest."""

    subscriptions = (topics.EVENT, topics.COMMAND, topics.SYSTEM)

    def __init__(self, rest: dict[Chain, Track], name: str = "rtc") -> None:
        super().__init__(name)
        self.rest = rest
        self.queue: deque[tuple[int, Score]] = deque()
        self.playing: _Playing | None = None
        self.resting: set[str] = set()
        self.at_rest = True
        self.performed: list[int] = []
        #: Chains whose module died, failed or left (until it joins again), and why.
        self.lost: dict[str, str] = {}

    def perform(
        self, score: Score, request_id: int = 0, mode: str = "queue", after: int | None = None
    ) -> None:
        """Queue `score` (``queue``), put it right behind request ``after`` (``after``), or
        cut everything short and play it at once (``now``)."""
        self.sleep_until = 0
        if mode == "now":
            self._cut(self.tick.t, keep_chains=True)
            self.queue.append((request_id, score))
        elif mode == "after" and after is not None:
            self.queue.insert(self._behind(after), (request_id, score))
        else:
            self.queue.append((request_id, score))
        self.at_rest = False

    def interrupt(self) -> None:
        """End everything and go back to rest."""
        self.sleep_until = 0
        if self.playing is None and not self.queue:
            if not self.at_rest and not self.resting:
                self._go_to_rest(self.tick.t)
            return
        self._cut(self.tick.t, keep_chains=False)
        self._go_to_rest(self.tick.t)

    @property
    def idle(self) -> bool:
        """Nothing queued, nothing playing, the avatar back at rest."""
        return self.playing is None and not self.queue and self.at_rest

    async def on_tick(self, tick: Tick) -> None:
        self._play(tick.t)
        self._sleep(tick)

    def _sleep(self, tick: Tick) -> None:
        """Under the virtual clock, leave out the ticks at which nothing can happen: until
        the Score's next trigger can fire, or a message comes (an event, a command)."""
        if self.playing is None:
            self.sleep_until = 0 if self.queue else UNTIL_MESSAGE
            return
        quiet = self.playing.scheduler.quiet_until()
        if quiet == math.inf:
            self.sleep_until = UNTIL_MESSAGE
        elif quiet > tick.t:  # a tick early at worst (the product may round either way)
            self.sleep_until = max(tick.index + 1, math.floor(quiet * tick.rate_hz) - 1)
        else:
            self.sleep_until = 0

    def _play(self, t: float) -> None:
        if self.playing is None and self.queue:
            request_id, score = self.queue.popleft()
            self.resting.clear()
            self.playing = _Playing(request_id, Scheduler(score, t0=t))
        if self.playing is not None:
            self._send(self.playing.scheduler.advance(t), t)
            self._after(t)

    async def on_message(self, topic: str, message: Any) -> None:
        if isinstance(message, Play):
            self._take_play(message)
            self._play(max(self.tick.t, 0.0))
            return
        if isinstance(message, Interrupt):
            self.interrupt()
            return
        if isinstance(message, SystemEvent):
            self._system(message)
            return
        if not isinstance(message, Event) or message.chain is None or message.index is None:
            return
        if message.kind not in ("reached", "unreachable"):
            return
        # the chain reached it during its step, by the end of it: never earlier than now,
        # so what ends with the target never precedes it (under the real clock the report
        # can arrive within the tick it was stamped for)
        t = max(self.tick.t, message.t)
        if message.key == REST_KEY:
            self.resting.discard(message.chain)
            if not self.resting and self.playing is None and not self.at_rest:
                self.at_rest = True
                self._event("rest", REST_KEY, None, t, rid=0)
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

    def _system(self, news: SystemEvent) -> None:
        if note_availability(news, self.lost) & set(self.rest):
            self._drop_lost(max(self.tick.t, 0.0))

    def _drop_lost(self, t: float) -> None:
        """End what plays, and drop what is queued, on a lost chain; rest without them."""
        self.sleep_until = 0
        if self.playing is not None:
            score = self.playing.scheduler.score
            why = self._why_lost(score)
            if why:
                self._event("error", score.root, _root_name(score), t, self.playing.request_id,
                            detail=why)  # fmt: skip
                self._send(self.playing.scheduler.cut(t), t, detail="interrupted")
                self.playing = None
        for rid, score in list(self.queue):
            why = self._why_lost(score)
            if why:
                self.queue.remove((rid, score))
                self._event("error", score.root, _root_name(score), t, rid, detail=why)
                self._event("ended", score.root, _root_name(score), t, rid, detail="cancelled")
        self.resting -= set(self.lost)
        if self.playing is None and self.queue:
            self._play(t)
        elif self.playing is None and not self.at_rest:
            if self.resting:
                return
            self._go_to_rest(t)

    def _why_lost(self, score: Score) -> str:
        lost = sorted(score_chains(score) & set(self.lost))
        return f"{self.lost[lost[0]]}: {', '.join(lost)} cannot move" if lost else ""

    def _take_play(self, message: Play) -> None:
        """A gateway's order; a Score that does not read back is reported, not played."""
        try:
            score = score_from_json(json.loads(message.score))
        except RecursionError:
            detail = "the Score's JSON is nested too deep"
            self._event("error", "", "", self.tick.t, rid=message.request_id, detail=detail)
            return
        except (ScoreJsonError, ValueError) as exc:
            self._event("error", "", "", self.tick.t, rid=message.request_id, detail=str(exc))
            return
        if len(self.queue) >= MAX_QUEUED and message.mode != "now":
            detail = f"more than {MAX_QUEUED} Scores queued"
            self._event(
                "error",
                score.root,
                _root_name(score),
                self.tick.t,
                message.request_id,
                detail=detail,
            )
            return
        why = self._why_lost(score)
        if why:
            t, rid = self.tick.t, message.request_id
            self._event("error", score.root, _root_name(score), t, rid, detail=why)
            self._event("ended", score.root, _root_name(score), t, rid, detail="cancelled")
            return
        self.perform(score, message.request_id, message.mode, message.after)

    def _behind(self, after: int) -> int:
        """Where in the queue a Score that follows request `after` goes."""
        if self.playing is not None and self.playing.request_id == after:
            return 0
        for i, (rid, _) in enumerate(self.queue):
            if rid == after:
                return i + 1
        return len(self.queue)

    def _cut(self, t: float, keep_chains: bool) -> None:
        """End what plays (chains it held head for rest unless a new Score follows) and
        drop what is queued."""
        if self.playing is not None:
            held = set(self.playing.scheduler.holder)
            actions = self.playing.scheduler.cut(t)
            self._send(actions, t, detail="interrupted")
            self.playing = None
            if keep_chains:
                for chain in sorted(held):
                    track = self.rest[chain]  # type: ignore[index]
                    self.publish(topics.target(chain), track_message(track, REST_KEY, t))
        while self.queue:
            rid, score = self.queue.popleft()
            self._event("ended", score.root, _root_name(score), t, rid, detail="cancelled")

    def _after(self, t: float) -> None:
        """When a Score has ended: the next one, or back to rest."""
        if self.playing is None or not self.playing.scheduler.done:
            return
        self.performed.append(self.playing.request_id)
        self.playing = None
        if self.queue:
            self._play(t)
            return
        self._go_to_rest(t)

    def _go_to_rest(self, t: float) -> None:
        self.resting = set(self.rest) - set(self.lost)
        self.at_rest = False
        for chain in sorted(self.resting):
            self.publish(topics.target(chain), track_message(self.rest[chain], REST_KEY, t))  # type: ignore[index]
        if not self.resting:
            self.at_rest = True
            self._event("rest", REST_KEY, None, t, rid=0)

    def _send(self, actions: list[Action], t: float, detail: str = "") -> None:
        assert self.playing is not None
        rid = self.playing.request_id
        for action in actions:
            if isinstance(action, Dispatch):
                track = Track(action.chain, action.targets, action.coarticulated)
                self.publish(topics.target(action.chain), track_message(track, action.leaf, t, rid))
            elif isinstance(action, PartEvent):
                self._event(action.kind, action.key, action.name, action.t, rid, action.arm, detail)

    def _event(
        self,
        kind: str,
        key: str,
        name: str | None,
        t: float,
        rid: int,
        arm: str | None = None,
        detail: str = "",
    ) -> None:
        message = Event(
            request_id=rid,
            description_id=name or key,
            kind=kind,  # type: ignore[arg-type]
            t=max(t, 0.0),
            arm=arm,
            key=key,
            detail=detail[:4000],
        )
        self.publish(topics.EVENT, message)


def _root_name(score: Score) -> str:
    root = score.part(score.root)
    return root.name or root.key
