"""The live caption: which named parts are running now, kept from the event stream.

The same rule as a motion file's captions (`captions.caption_at`), but incremental: the
viewer hears events one at a time and cannot keep them all, so it keeps only the parts
that have started and not yet ended, bounded in number.
"""

from __future__ import annotations

from reactive_gest.protocols.messages import Event

from ..motion import MotionEvent
from .captions import MAX_CAPTION, SEPARATOR, is_named

#: Parts kept open at most; a stream that never ends its parts cannot grow the list.
MAX_OPEN = 64
WAITING = "waiting for the engine"


class LiveCaption:
    """``hear`` each `started` / `ended` event; ``text`` is the caption to show now."""

    def __init__(self) -> None:
        self._running: list[str] = []

    def hear(self, event: Event) -> None:
        named = is_named(MotionEvent(event.t, event.kind, event.description_id, key=event.key))
        if not named:
            return
        if event.kind == "started":
            self._running.append(event.description_id)
            del self._running[:-MAX_OPEN]
        elif event.kind == "ended" and event.description_id in self._running:
            k = len(self._running) - 1 - self._running[::-1].index(event.description_id)
            del self._running[k]

    def reset(self) -> None:
        """Forget every part (the engine restarted: nothing of its old run is running)."""
        self._running.clear()

    @property
    def text(self) -> str:
        ids: list[str] = []
        for name in self._running:
            if not ids or ids[-1] != name:
                ids.append(name)
        text = SEPARATOR.join(ids)
        if len(text) > MAX_CAPTION:
            keep = (MAX_CAPTION - 3) // 2
            text = text[:keep] + "..." + text[-keep:]
        return text
