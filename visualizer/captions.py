"""What is being signed when: captions and key frames from the motion's events.

A caption is the chain of descriptions running at a time, outermost first
(``Thank you for listening to me > Thank you``), from the ``started``/``ended`` events.
Parts without a QSL id are left out (a viewer reads sign names): their id is their key, a
path such as ``Thanks/Thank you/1``; a top-level part's key is its id, and it is kept.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray
from PIL import Image, ImageDraw, ImageFont

from ..motion import Motion, MotionEvent

MAX_CAPTION = 80  # characters; longer chains are cut in the middle
SEPARATOR = " > "


def is_named(e: MotionEvent) -> bool:
    """Whether the event's part has a QSL id (not only a generated key)."""
    return bool(e.id) and (e.id != e.key or "/" not in e.id)


def active_ids(events: Sequence[MotionEvent], t: float) -> list[str]:
    """Ids of the named parts started at or before ``t`` and not yet ended, in start order."""
    running: list[str] = []
    for e in events:  # in the order they happened (the file keeps it)
        if e.t > t + 1e-9 or not is_named(e):
            continue
        if e.kind == "started":
            running.append(e.id)
        elif e.kind == "ended" and e.id in running and e.t < t - 1e-9:
            running.reverse()
            running.remove(e.id)
            running.reverse()
    out: list[str] = []
    for name in running:
        if not out or out[-1] != name:
            out.append(name)
    return out


def caption_at(events: Sequence[MotionEvent], t: float) -> str:
    """The caption shown at time ``t`` ('' when nothing named is running)."""
    text = SEPARATOR.join(active_ids(events, t))
    if len(text) > MAX_CAPTION:
        keep = (MAX_CAPTION - 3) // 2
        text = text[:keep] + "..." + text[-keep:]
    return text


def named_spans(events: Sequence[MotionEvent], end: float) -> list[tuple[str, float, float, int]]:
    """(id, start, end, depth) of each named part; depth counts the parts it sits inside.

    A part still running at the last event ends at ``end``.
    """
    open_: list[tuple[str, float]] = []
    spans: list[tuple[str, float, float, int]] = []
    for e in events:  # in the order they happened: times may tie or differ by rounding
        if not is_named(e):
            continue
        if e.kind == "started":
            open_.append((e.id, e.t))
        elif e.kind == "ended":
            for k in range(len(open_) - 1, -1, -1):
                if open_[k][0] == e.id:
                    spans.append((e.id, open_[k][1], e.t, k))
                    del open_[k]
                    break
    spans += [(name, start, end, k) for k, (name, start) in enumerate(open_)]
    return sorted(spans, key=lambda b: (b[1], b[3]))


def key_times(motion: Motion, count: int) -> list[float]:
    """Up to ``count`` times worth a still: the middles of the innermost named parts (the
    signs), sampled evenly in time order when there are more; else evenly spaced times.
    """
    count = max(1, count)
    t0, t1 = float(motion.t[0]), float(motion.t[-1])
    spans = named_spans(motion.events, t1)
    inner = [
        (a, b) for _, a, b, _ in spans
        if not any(a <= c and d <= b and (c, d) != (a, b) for _, c, d, _ in spans)
    ]  # fmt: skip
    mids = sorted({round((a + b) / 2, 6) for a, b in inner if t0 <= (a + b) / 2 <= t1})
    if len(mids) >= 2:
        pick = np.linspace(0, len(mids) - 1, min(count, len(mids))).round().astype(int)
        return [mids[i] for i in sorted(set(pick.tolist()))]
    return [float(x) for x in np.linspace(t0, t1, count)]


def font(size: int) -> ImageFont.FreeTypeFont | ImageFont.ImageFont:
    return ImageFont.load_default(size=size)


def caption_band(height: int) -> int:
    """Pixels of an image ``height`` high that a caption's band covers at its foot: the
    same for every caption (from the font's ascent and descent, not the text's letters)."""
    size = max(10, height // 24)
    ascent, descent = _metrics(font(size))
    return ascent + descent + size // 2


def draw_caption(image: NDArray[np.uint8], text: str) -> NDArray[np.uint8]:
    """The image with ``text`` centred on a light band at its foot, `caption_band` high."""
    if not text:
        return image
    h, w = image.shape[:2]
    size = max(10, h // 24)
    pil = Image.fromarray(image)
    draw = ImageDraw.Draw(pil)
    f = font(size)
    _, descent = _metrics(f)
    top = h - caption_band(h)
    draw.rectangle((0, top, w, h), fill=(255, 255, 255))
    baseline = h - size // 4 - descent
    draw.text((w / 2, baseline), text, fill=(20, 20, 20), font=f, anchor="ms")
    return np.asarray(pil)


def _metrics(f: ImageFont.FreeTypeFont | ImageFont.ImageFont) -> tuple[int, int]:
    if isinstance(f, ImageFont.FreeTypeFont):
        ascent, descent = f.getmetrics()
        return int(ascent), int(descent)
    box = f.getbbox("Ag")
    return int(box[3]), 0
