"""The SMS tasks: one module per arm (its position and wrist loops) and one per hand.

The arm and wrist loops of one side share the arm's seven joints and one forward
kinematics per step, so they live in one task (a wrist task of its own would see the
arm's posture a tick late, and the coupling would then depend on the rate); the fingers
need nothing from the arm and run in a task per hand. Each task steps on the clock and
publishes `reached` / `unreachable` events as they come, and its chain state at its first
tick and then whenever the angles change: one `ChainState` per tick, or, streaming in
blocks of `block` ticks under the virtual clock (`simulate`), one `StateBlock` at the end
of each block that saw a change (docs/modules.md). A chain that has settled (idle, and its last
step ended at rest: `control/settle.py`) is not stepped until new targets come; the loops
take their time from the tick, so a resting hand or arm costs next to nothing and wakes
with nothing to catch up.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..avatar import Avatar, Side, metacarpus_direction, palm_normal
from ..avatar.body import HandSolid
from ..control.avatar_sms import AvatarParams, hand_chain
from ..control.hand import Hands, HandSms
from ..control.limb import Limb
from ..protocols import topics
from ..protocols.messages import MAX_BLOCK_TICKS, ChainState, Event, StateBlock, TargetTrack
from ..runtime.clock import Tick
from ..runtime.module import UNTIL_MESSAGE, Module
from .feeder import Feeder, TrackEvent
from .tracks import REST_KEY, REST_STILL, loop_targets


class _SmsModule(Module):
    """What the arm and hand tasks share: taking tracks, publishing state and events."""

    def __init__(self, name: str, side: Side, chain: str, block: int = 1) -> None:
        super().__init__(name)
        if not 1 <= block <= MAX_BLOCK_TICKS:
            raise ValueError(f"a state block holds 1 to {MAX_BLOCK_TICKS} ticks, not {block}")
        self.side = side
        self.seq = 0
        #: The chain whose state this task publishes (on `state.<chain>`).
        self.state_chain = chain
        #: Ticks per state message under the virtual clock (1 under the real clock).
        self.block = block
        self._last: list[float] | None = None
        self._rows: list[list[float]] = []
        self._row_ticks: list[int] = []
        self._row_t: list[float] = []
        self._ticked = -1  # the last tick the loops went through
        #: per chain, the end of its rest track, reported once the chain is still
        self._held: dict[str, TrackEvent] = {}

    async def on_start(self) -> None:
        if not self.virtual:
            self.block = 1  # live subscribers see every tick's state as it happens

    def _next_t(self) -> float:
        """When the loops' next step starts: the tick being run (a message handed over at
        its start, under the virtual clock), else the one after the last they stepped."""
        tick = self.tick
        return max(tick.index, self._ticked + 1) / tick.rate_hz

    def _still(self, chain: str) -> bool:
        """Whether every joint of `chain` moves slower than `REST_STILL`."""
        raise NotImplementedError

    def _end_tick(self, settled: bool) -> None:
        """After a tick: a rest track's end once its chain is still, the block's end, and
        how long the task may sleep (at rest, until a track comes, or until the end of the
        block if it holds states to send)."""
        self._ticked = self.tick.index
        for chain, event in list(self._held.items()):
            if self._still(chain):
                del self._held[chain]
                self._publish_events(chain, [event], self.tick.t + self.tick.dt)
        if self.block > 1:
            self._end_block()
        if not settled or self._held:
            self.sleep_until = 0
        elif not self._rows:
            self.sleep_until = UNTIL_MESSAGE
        else:
            i = self.tick.index
            self.sleep_until = i + (self.block - 1 - i % self.block)

    def _take(self, message: Any, feeders: dict[str, Feeder]) -> None:
        if not isinstance(message, TargetTrack) or message.chain not in feeders:
            return
        try:
            targets = loop_targets(message)
        except ValueError as exc:  # the control loops' own checks (ControlError)
            last = max(len(message.accuracy) - 1, 0)  # ends the description: nothing to do
            self._report(
                "unreachable", message.key, message.chain, last, message.request_id, str(exc)
            )
            return
        self._held.pop(message.chain, None)  # a new track: the rest is over
        feeder = feeders[message.chain]
        feeder.take(targets, message.coarticulated, message.key, message.request_id, self._next_t())

    def _publish_events(self, chain: str, events: list[TrackEvent], t: float) -> None:
        for e in events:
            resting = e.key == REST_KEY and e.kind == "reached" and chain not in self._held
            if resting and not self._still(chain):  # in the rest posture, not yet still
                self._held[chain] = e
                continue
            self._report(e.kind, e.key, chain, e.index, e.request_id, "", t)

    def _report(
        self,
        kind: str,
        key: str,
        chain: str,
        index: int,
        request_id: int,
        detail: str,
        t: float | None = None,
    ) -> None:
        when = self.tick.t if t is None else t
        self.publish(
            topics.EVENT,
            Event(
                request_id=request_id,
                description_id=key,
                kind=kind,  # type: ignore[arg-type]
                t=max(when, 0.0),
                arm=self.side,
                detail=detail,
                chain=chain,
                index=index,
                key=key,
            ),
        )

    def _state(self, q: list[float], t: float) -> None:
        """Publish the chain's angles if they differ from the last ones published (or keep
        them for the block under way)."""
        if q == self._last:
            return
        self._last = list(q)
        if self.block > 1:
            self._rows.append(self._last)
            self._row_ticks.append(self.tick.index)
            self._row_t.append(t)
            return
        state = ChainState(chain=self.state_chain, t=t, seq=self.seq, q=np.array(q))
        self.publish(topics.state(self.state_chain), state)
        self.seq += 1

    def _end_block(self) -> None:
        """At the last tick of a block (ticks k B .. k B + B - 1), the states it kept."""
        if not self._rows or (self.tick.index + 1) % self.block:
            return
        block = StateBlock(
            chain=self.state_chain,
            seq=self.seq,
            ticks=self._row_ticks,
            t=self._row_t,
            q=np.array(self._rows),
        )
        self.publish(topics.state(self.state_chain), block)
        self.seq += 1
        self._rows, self._row_ticks, self._row_t = [], [], []


class FingerAngles:
    """One hand's finger angles as its task moves them, for the side's arm task in the same
    process: the arm reads those of the ticks before its own, whichever of the two tasks
    steps first in a tick (so the motion is the same under every driver)."""

    def __init__(self, rest: list[float]) -> None:
        self._latest: tuple[int, list[float]] = (-1, rest)
        self._before = rest

    def set(self, tick: int, q: list[float]) -> None:
        """The angles after the hand's step of tick `tick`."""
        last, angles = self._latest
        if tick > last:
            self._before = angles
        self._latest = (tick, q)

    def before(self, tick: int) -> list[float]:
        """The angles as the ticks before `tick` left them."""
        last, angles = self._latest
        return angles if last < tick else self._before


class ArmModule(_SmsModule):
    """`{side}-arm`: the arm's position loop and the wrist's orientation loop (a `Limb`),
    feeling the body with the hand (`control/guard.py`). The fingers' angles come from
    `fingers`, shared with the side's hand task where both run in one process (the arm
    reads those of the ticks before its own); otherwise the task follows the hand's
    `state.<side>-hand` stream."""

    def __init__(
        self,
        avatar: Avatar,
        side: Side,
        params: AvatarParams | None = None,
        *,
        block: int = 1,
        fingers: FingerAngles | None = None,
    ) -> None:
        super().__init__(f"{side}-arm", side, f"{side}-arm", block)
        p = params or AvatarParams()
        q0 = np.asarray(avatar.rest_q)[list(avatar.arm_indices(side))]
        self.fingers = fingers
        self.shape = HandSolid(avatar, side)
        self.limb = Limb(
            avatar.arm(side),
            palm_normal,
            metacarpus_direction,
            p.arm,
            p.wrist,
            q0,
            avatar.body,
            self.shape,
        )
        self._arm_name, self._wrist_name = f"{side}-arm", f"{side}-wrist"
        self._arm_feeder = Feeder(self.limb.set_arm_targets)
        self._wrist_feeder = Feeder(self.limb.set_wrist_targets)
        self.feeders = {self._arm_name: self._arm_feeder, self._wrist_name: self._wrist_feeder}

    def topics(self) -> tuple[str, ...]:
        own = (topics.target(f"{self.side}-arm"), topics.target(f"{self.side}-wrist"))
        return own if self.fingers is not None else (*own, topics.state(f"{self.side}-hand"))

    def _still(self, chain: str) -> bool:
        v = self.limb.arm.v if chain == self._arm_name else self.limb.wrist.v
        return max(map(abs, v)) < REST_STILL

    async def on_message(self, topic: str, message: Any) -> None:
        if isinstance(message, ChainState | StateBlock):  # the hand's, when followed
            if message.chain == f"{self.side}-hand" and len(message.q):
                last = message.q if isinstance(message, ChainState) else message.q[-1]
                if len(last) == len(self.shape.angles):
                    self.shape.angles = [float(a) for a in last]
            return
        self._take(message, self.feeders)

    async def on_tick(self, tick: Tick) -> None:
        limb = self.limb
        if not limb.settled:
            if self.fingers is not None:
                self.shape.angles = self.fingers.before(tick.index)
            t, dt = tick.t, tick.dt
            arm_events, wrist_events = limb.step(t, dt)
            end = t + dt
            if arm_events:
                events = self._arm_feeder.events(arm_events, end)
                self._publish_events(self._arm_name, events, end)
            if wrist_events:
                events = self._wrist_feeder.events(wrist_events, end)
                self._publish_events(self._wrist_name, events, end)
            self._state(limb.q, end)
        self._end_tick(limb.settled)


class HandModule(_SmsModule):
    """`{side}-hand`: the five finger loops of one hand (20 angles)."""

    def __init__(
        self,
        avatar: Avatar,
        side: Side,
        params: AvatarParams | None = None,
        *,
        block: int = 1,
        fingers: FingerAngles | None = None,
    ) -> None:
        super().__init__(f"{side}-hand", side, f"{side}-hand", block)
        p = params or AvatarParams()
        chain = hand_chain(avatar, side)
        q0 = np.asarray(avatar.rest_q)[list(avatar.hand_indices(side))]
        self.hand = HandSms(chain, p.hand, q0)
        #: the fingers' angles shared with the side's arm task, set as they move
        self.fingers = fingers
        self._hands = Hands([self.hand])
        self.feeder = Feeder(self.hand.set_targets)

    def topics(self) -> tuple[str, ...]:
        return (topics.target(f"{self.side}-hand"),)

    def _still(self, chain: str) -> bool:
        return float(np.max(np.abs(self.hand.x[1]))) < REST_STILL

    async def on_message(self, topic: str, message: Any) -> None:
        self._take(message, {f"{self.side}-hand": self.feeder})

    async def on_tick(self, tick: Tick) -> None:
        if not self.hand.settled:
            t, dt = tick.t, tick.dt
            (events,) = self._hands.step(t, dt)
            end = t + dt
            self._publish_events(self.state_chain, self.feeder.events(events, end), end)
            q = self.hand.q.tolist()
            if self.fingers is not None:
                self.fingers.set(tick.index, q)
            self._state(q, end)
        self._end_tick(self.hand.settled)
