"""BML blocks performed offline: each block realized and handed to the RTC at its time
on the virtual clock, as the live service would (docs/bml.md, "Composition"), and the
feedback the performance brings, on the motion file's clock.

APPEND queues a block behind what plays, REPLACE cuts what plays and what waits, MERGE
starts a block at once when nothing plays (and waits behind what plays otherwise: the
engine plays one block at a time, `warningFeedback` says so).
"""

from __future__ import annotations

import asyncio
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from ..avatar import Avatar
from ..bml import feedback
from ..bml.model import Block, BmlWarning
from ..bml.realize import Perform, Realized, Realizer
from ..motion import Motion, MotionEvent
from ..score.model import Score
from .assembly import Order, simulate, simulate_orders

#: The RTC's mode for each composition.
MODES = {"APPEND": "queue", "REPLACE": "now", "MERGE": "queue"}


def performer(avatar: Avatar, rate: float = 100.0, tempo: float = 1.0) -> Perform:
    """What a `Realizer` measures gestures with: the Score performed alone from rest on
    the virtual clock, on a thread of its own (the caller may be inside an event loop)."""

    def perform(score: Score) -> list[MotionEvent]:
        with ThreadPoolExecutor(1) as pool:
            job = simulate(score, avatar, rate, tempo=tempo)
            motion = pool.submit(asyncio.run, job).result()
        return list(motion.events)

    return perform


@dataclass(frozen=True)
class Performed:
    """The motion of the blocks, every feedback message in the order it came, and when
    each block started (None: it never did)."""

    motion: Motion
    feedback: list[str]
    realized: list[Realized]
    starts: list[float | None]

    def speech(self) -> tuple[np.ndarray, int] | None:
        """The blocks' synthesised speech as one sound track from the motion's start
        (16-bit mono samples and their rate), each speech where it was spoken; None when
        no speech was synthesised."""
        placed = [
            (start + s.start, s.spoken)
            for r, start in zip(self.realized, self.starts, strict=True)
            if start is not None
            for s in r.speeches
            if s.spoken.audio is not None and s.spoken.sample_rate > 0
        ]
        if not placed:
            return None
        rate = placed[0][1].sample_rate
        t0 = float(self.motion.t[0]) if len(self.motion.t) else 0.0
        length = max(
            round((self.motion.t[-1] - t0) * rate) + 1 if len(self.motion.t) else 0,
            *(round((t - t0) * rate) + len(sp.audio) for t, sp in placed),
        )  # type: ignore[arg-type]
        track = np.zeros(length, dtype=np.int32)
        for t, spoken in placed:
            if spoken.sample_rate != rate:
                continue  # one synthesiser, one rate
            at = max(0, round((t - t0) * rate))
            audio = spoken.audio
            assert audio is not None
            track[at : at + len(audio)] += audio
        return np.clip(track, -32768, 32767).astype(np.int16), rate


async def perform_blocks(
    blocks: list[tuple[float, Block]],
    realizer: Realizer,
    avatar: Avatar,
    rate: float = 100.0,
    tempo: float = 1.0,
) -> Performed:
    """Perform ``(time, block)`` pairs (times on the virtual clock, s)."""
    lines: list[tuple[float, str]] = []
    orders: list[Order] = []
    realized: list[Realized] = []
    busy_until = 0.0
    for i, (t, block) in enumerate(sorted(blocks, key=lambda b: b[0])):
        done = realizer.realize(block)
        start = max(t, busy_until) if block.composition != "REPLACE" else t
        if block.composition == "MERGE" and start > t + 1e-9:
            done.warnings.append(
                BmlWarning(
                    "IMPOSSIBLE_TO_SCHEDULE",
                    block.id,
                    f"MERGE while another block plays: it starts when that one ends "
                    f"(about {start:.3f} s), the engine plays one block at a time",
                )
            )
        lines += [(t, feedback.warning(w, block.character)) for w in done.warnings]
        lines.append((t, feedback.prediction(done, start)))
        orders.append(Order(t, done.score, MODES[block.composition], i + 1))
        realized.append(done)
        busy_until = start + done.duration
    motion = await simulate_orders(orders, avatar, rate, tempo=tempo)
    progress = [feedback.Progress(r) for r in realized]
    for event in sorted(motion.events, key=lambda e: e.t):
        for p in progress:
            said = p.event(event.kind, event.key or "", event.t, event.chain, event.index)
            lines += [(event.t, line) for line in said]
    # in the order they came: what a block's submission says at its time, the rest as
    # the performance goes (sorted stably, so each block's own order holds)
    lines.sort(key=lambda x: x[0])
    starts = [p.t0 for p in progress]
    return Performed(motion, [line for _, line in lines], realized, starts)
