"""Feeding one control loop a track, segment by segment, and naming its events.

A loop takes a sequence with one coarticulation switch; a track mixes settled targets
and runs of via points, so the feeder cuts it into segments and loads the next one the
moment the loop reports the last target of the current one (no round trip between).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from ..control.targets import SmsEvent
from .tracks import LoopTarget, segments

#: Hands a segment to the loop: its targets, whether coarticulated, and the time it starts.
Load = Callable[[Sequence[LoopTarget], bool, float], None]


@dataclass(frozen=True)
class TrackEvent:
    """A loop event in the track's own numbering."""

    kind: str
    key: str
    index: int
    request_id: int


class Feeder:
    """The track a loop is working through; `load` hands a segment to the loop."""

    def __init__(self, load: Load) -> None:
        self._load = load
        self._targets: list[LoopTarget] = []
        self._segments: list[tuple[int, int]] = []
        self._current = 0
        self._coarticulated = False
        self.key = ""
        self.request_id = 0

    @property
    def busy(self) -> bool:
        return self._current < len(self._segments)

    def take(
        self,
        targets: list[LoopTarget],
        coarticulated: bool,
        key: str,
        request_id: int,
        t: float,
    ) -> None:
        """A new track replaces whatever was under way at time t (the loop moves on from
        its state)."""
        self._targets, self.key, self.request_id = targets, key, request_id
        self._segments = segments([target.window for target in targets])
        self._coarticulated, self._current = coarticulated, 0
        self._start_segment(t)

    def events(self, raw: Sequence[SmsEvent], t: float) -> list[TrackEvent]:
        """Loop events to track events; loads the next segment after the last target, to
        start at time t (the end of the step that reported it)."""
        out = []
        for event in raw:
            if not self.busy:
                break
            begin, stop = self._segments[self._current]
            index = begin + event.index
            out.append(TrackEvent(event.kind, self.key, index, self.request_id))
            if index == stop - 1:
                self._current += 1
                self._start_segment(t)
        return out

    def _start_segment(self, t: float) -> None:
        if not self.busy:
            return
        begin, stop = self._segments[self._current]
        part = self._targets[begin:stop]
        self._load(part, self._coarticulated and len(part) > 1, t)
