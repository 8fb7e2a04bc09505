"""Playing a Score: which part starts and ends when, from the clock and the SMS's events.

Pure and deterministic: the RTC module feeds it the time and the chains' `reached` /
`unreachable` reports, and publishes what it returns. A part's trigger is armed when its
parent starts; a leaf hands its track to its chain one *segment* at a time (a run of
targets that flow into each other, ending at one the chain settles on); a part ends when
all its children have ended, and runs `repeat` times. A leaf that takes a chain another
leaf still holds pre-empts it: the older one ends there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

from .model import (
    AfterEnd,
    AfterStart,
    AtProgress,
    AtTime,
    Chain,
    Part,
    Score,
    Side,
    Target,
)


@dataclass(frozen=True)
class Dispatch:
    """A leaf's track for one chain: `targets` are `track.targets[first:]`."""

    chain: Chain
    leaf: str
    first: int
    targets: tuple[Target, ...]
    coarticulated: bool


@dataclass(frozen=True)
class PartEvent:
    kind: Literal["started", "ended"]
    key: str
    name: str | None
    arm: Side
    t: float


Action = Dispatch | PartEvent


@dataclass
class _State:
    started: float | None = None
    ended: float | None = None
    run: int = 0


@dataclass
class Scheduler:
    """The state of one performance of `score`, started at `t0` on the engine's clock."""

    score: Score
    t0: float = 0.0
    parts: dict[str, Part] = field(init=False)
    parent: dict[str, str] = field(init=False)
    state: dict[str, _State] = field(init=False)
    holder: dict[Chain, str] = field(init=False, default_factory=dict)
    #: Bumped whenever a part starts, ends or is reset: the parts that may start (not
    #: started, parent running) change only then, so `advance` need not look at all.
    _changes: int = field(init=False, default=0)
    _waiting_at: int = field(init=False, default=-1)
    _waiting_list: list[tuple[int, str, Part]] = field(init=False, default_factory=list)
    #: The parts started and not ended: the parents whose children may start.
    _running: set[str] = field(init=False, default_factory=set)
    #: After a pass that started nothing, no trigger can fire before `_quiet_until` unless
    #: a part starts or ends (`_changes` moves on from `_quiet_at`): most ticks, nothing.
    _quiet_at: int = field(init=False, default=-1)
    _quiet_until: float = field(init=False, default=-math.inf)

    def __post_init__(self) -> None:
        self.parts = self.score.by_key()
        self.parent = {c: p.key for p in self.score.parts for c in p.children}
        self.state = {key: _State() for key in self.parts}
        self._order = {key: i for i, key in enumerate(self.parts)}
        self._roots = [key for key in self.parts if key not in self.parent]

    @property
    def done(self) -> bool:
        return self.state[self.score.root].ended is not None

    def advance(self, t: float) -> list[Action]:
        """Fire every trigger due at `t` (call once per tick).

        Passes over the parts in score order until none starts, as if looking at every
        part, but only at those that may start (`_waiting`); after a start, the pass goes
        on from the part that started, over the parts that may start now."""
        if self._quiet_at == self._changes and t < self._quiet_until:
            return []
        out: list[Action] = []
        progress = True
        while progress:
            progress = False
            reached, again = -1, True
            while again:
                again = False
                waiting, seen = self._waiting(), self._changes
                for index, key, part in waiting:
                    if index <= reached:
                        continue
                    reached = index
                    st = self.state[key]
                    if st.started is None and self._armed(key) and self._fired(part, t):
                        out += self._start(part, t)
                        progress = True
                        if self._changes != seen:
                            again = True
                            break
        self._quiet_at, self._quiet_until = self._changes, self._next_fire()
        return out

    def quiet_until(self) -> float:
        """A time before which `advance` fires nothing, unless a report (`target_done`)
        comes first: after a pass that started nothing, when its next trigger can fire
        (inf: none before a report); otherwise -inf (call `advance` at the next tick)."""
        return self._quiet_until if self._quiet_at == self._changes else -math.inf

    def _next_fire(self) -> float:
        """The earliest time a trigger of a part that may start can fire, the parts'
        states as they are."""
        return min((self._fire_time(part) for _, _, part in self._waiting()), default=math.inf)

    def _waiting(self) -> list[tuple[int, str, Part]]:
        """The parts not started whose parent runs, in score order (kept until a change):
        the roots and the running parts' children, not every part."""
        if self._waiting_at != self._changes:
            state, parts = self.state, self.parts
            keys = [k for k in self._roots if state[k].started is None]
            for running in self._running:
                keys += [c for c in parts[running].children if state[c].started is None]
            order = self._order
            self._waiting_list = sorted((order[k], k, parts[k]) for k in keys)
            self._waiting_at = self._changes
        return self._waiting_list

    def target_done(self, chain: Chain, leaf: str, index: int, t: float) -> list[Action]:
        """A chain reports target `index` of `leaf` reached (or out of reach)."""
        part, st = self.parts.get(leaf), self.state.get(leaf)
        if part is None or st is None or part.track is None or st.ended is not None:
            return []
        if self.holder.get(chain) != leaf or index != len(part.track.targets) - 1:
            return []
        return self._finish_run(part, t) + self.advance(t)

    def cut(self, t: float) -> list[Action]:
        """End the performance now: every part still running ends at `t` (an interrupt)."""
        return self._end(self.parts[self.score.root], t) if not self.done else []

    # ---- internals --------------------------------------------------------------------

    def _armed(self, key: str) -> bool:
        parent = self.parent.get(key)
        if parent is None:
            return True
        ps = self.state[parent]
        return ps.started is not None and ps.ended is None

    def _fired(self, part: Part, t: float) -> bool:
        return t >= self._fire_time(part)

    def _fire_time(self, part: Part) -> float:
        """From when `part`'s trigger fires, the parts' states as they are (-inf: now;
        inf: not until a part starts or ends)."""
        trigger = part.start
        if isinstance(trigger, AfterEnd):
            return -math.inf if self.state[trigger.ref].ended is not None else math.inf
        if isinstance(trigger, AfterStart | AtProgress):
            started = self.state[trigger.ref].started
            if started is None:
                return math.inf
            if isinstance(trigger, AfterStart):
                return started + trigger.delay - 1e-9
            duration = self.parts[trigger.ref].estimate.duration
            return started + trigger.fraction * duration - 1e-9
        if isinstance(trigger, AtTime):
            return self.t0 + trigger.seconds - 1e-9
        return -math.inf

    def _start(self, part: Part, t: float) -> list[Action]:
        st = self.state[part.key]
        st.started, st.ended, st.run = t, None, 0
        self._running.add(part.key)
        self._changes += 1
        out: list[Action] = [PartEvent("started", part.key, part.name, part.arm, t)]
        return out + self._begin_run(part, t)

    def _begin_run(self, part: Part, t: float) -> list[Action]:
        if part.track is None:
            return self._finish_run(part, t) if not part.children else []
        if not part.track.targets:
            return self._finish_run(part, t)
        out: list[Action] = []
        previous = self.holder.get(part.track.chain)
        if previous is not None and previous != part.key:
            out += self._end(self.parts[previous], t)
        self.holder[part.track.chain] = part.key
        track = part.track
        return [*out, Dispatch(track.chain, part.key, 0, track.targets, track.coarticulated)]

    def _finish_run(self, part: Part, t: float) -> list[Action]:
        st = self.state[part.key]
        st.run += 1
        if st.run < part.repeat:
            self._reset_children(part)
            return self._begin_run(part, t) if part.track is not None else self.advance(t)
        return self._end(part, t)

    def _end(self, part: Part, t: float) -> list[Action]:
        st = self.state[part.key]
        if st.ended is not None:
            return []
        st.ended = t
        self._running.discard(part.key)
        self._changes += 1
        out: list[Action] = []
        for child in part.children:  # a part cut short ends what it still runs
            if self.state[child].started is not None:
                out += self._end(self.parts[child], t)
        if part.track is not None and self.holder.get(part.track.chain) == part.key:
            del self.holder[part.track.chain]
        out.append(PartEvent("ended", part.key, part.name, part.arm, t))
        parent = self.parent.get(part.key)
        if parent is not None and self._children_done(parent):
            out += self._finish_run(self.parts[parent], t)
        return out

    def _children_done(self, key: str) -> bool:
        st = self.state[key]
        if st.ended is not None or st.started is None:
            return False
        return all(self.state[c].ended is not None for c in self.parts[key].children)

    def _reset_children(self, part: Part) -> None:
        self._changes += 1
        stack = list(part.children)
        while stack:
            key = stack.pop()
            self.state[key] = _State()
            self._running.discard(key)
            stack += self.parts[key].children
