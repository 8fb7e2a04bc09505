"""What is being signed when: captions and key frames from the motion's events.

A caption is the chain of descriptions running at a time, outermost first
(``Thank you for listening to me > Thank you``), from the ``started``/``ended`` events.
Parts without a QSL id (their id is their key) are left out: a viewer reads sign names.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray
from PIL import Image, ImageDraw, ImageFont

from .motion_file import Motion, MotionEvent

MAX_CAPTION = 80  # characters; longer chains are cut in the middle
SEPARATOR = " > "


def _named(e: MotionEvent) -> bool:
    return bool(e.id) and e.id != e.key


def active_ids(events: Sequence[MotionEvent], t: float) -> list[str]:
    """Ids of the named parts started at or before ``t`` and not yet ended, in start order."""
    running: list[str] = []
    for e in sorted(events, key=lambda e: e.t):
        if e.t > t + 1e-9 or not _named(e):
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


def key_times(motion: Motion, count: int) -> list[float]:
    """Up to ``count`` times worth a still: mid-points of named parts, else evenly spaced.

    A part's middle is where its sign is most formed; when there are more parts than
    stills, the parts are sampled evenly in start order.
    """
    count = max(1, count)
    t0, t1 = float(motion.t[0]), float(motion.t[-1])
    starts: dict[str, float] = {}
    mids: list[float] = []
    for e in sorted(motion.events, key=lambda e: e.t):
        if not _named(e):
            continue
        if e.kind == "started":
            starts.setdefault(e.id, e.t)
        elif e.kind == "ended" and e.id in starts:
            mids.append((starts.pop(e.id) + e.t) / 2)
    mids = sorted({round(m, 6) for m in mids if t0 <= m <= t1})
    if len(mids) >= 2:
        pick = np.linspace(0, len(mids) - 1, min(count, len(mids))).round().astype(int)
        return [mids[i] for i in sorted(set(pick.tolist()))]
    return [float(x) for x in np.linspace(t0, t1, count)]


def font(size: int) -> ImageFont.FreeTypeFont | ImageFont.ImageFont:
    return ImageFont.load_default(size=size)


def draw_caption(image: NDArray[np.uint8], text: str, bottom: bool = True) -> NDArray[np.uint8]:
    """The image with ``text`` on a light band at its bottom (or top)."""
    if not text:
        return image
    h, w = image.shape[:2]
    size = max(10, h // 24)
    pil = Image.fromarray(image)
    draw = ImageDraw.Draw(pil)
    f = font(size)
    box = draw.textbbox((0, 0), text, font=f)
    tw, th = box[2] - box[0], box[3] - box[1]
    y = h - th - size if bottom else size // 2
    draw.rectangle((0, y - size // 3, w, y + th + size // 2), fill=(255, 255, 255))
    draw.text(((w - tw) // 2, y - box[1]), text, fill=(20, 20, 20), font=f)
    return np.asarray(pil)
