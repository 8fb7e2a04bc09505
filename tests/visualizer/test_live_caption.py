"""The live caption, kept from events one at a time, says what a motion file's caption says."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from reactive_gest.motion import MotionEvent
from reactive_gest.protocols.messages import Event
from reactive_gest.visualizer.captions import caption_at
from reactive_gest.visualizer.live_caption import MAX_OPEN, LiveCaption

NAMES = ["Thanks", "Thank you", "You", "Thanks/Thank you/1", "Hello"]


@st.composite
def nested_events(draw: st.DrawFn) -> list[Event]:
    """Started/ended events of properly nested parts, 10 ms apart."""
    events: list[Event] = []
    open_: list[str] = []
    for _ in range(draw(st.integers(0, 40))):
        if open_ and draw(st.booleans()):
            name, kind = open_.pop(), "ended"
        else:
            name, kind = draw(st.sampled_from(NAMES)), "started"
            open_.append(name)
        key = name if "/" in name else f"Thanks/{name}"
        events.append(Event(request_id=1, description_id=name, kind=kind, t=len(events) / 100,
                            key=key))  # fmt: skip
    return events


@given(nested_events())
def test_live_caption_agrees_with_the_motion_file_caption_after_every_event(
    events: list[Event],
) -> None:
    live = LiveCaption()
    recorded: list[MotionEvent] = []
    for e in events:
        live.hear(e)
        recorded.append(MotionEvent(e.t, e.kind, e.description_id, key=e.key))
        assert live.text == caption_at(recorded, e.t + 0.005)


def test_live_caption_forgets_everything_on_reset_and_stays_bounded() -> None:
    live = LiveCaption()
    for k in range(3 * MAX_OPEN):
        live.hear(Event(request_id=1, description_id=f"S{k}", kind="started", t=k, key="S"))
    assert live.text.endswith(f"S{3 * MAX_OPEN - 1}") and len(live._running) == MAX_OPEN
    live.reset()
    assert live.text == ""
