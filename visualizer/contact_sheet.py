"""A contact sheet: key frames in a grid, each labelled with its time and what is signed."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray
from PIL import Image, ImageDraw

from .captions import font

COLUMNS = 4
GAP = 6


def contact_sheet(
    images: Sequence[NDArray[np.uint8]], labels: Sequence[str], columns: int = COLUMNS
) -> NDArray[np.uint8]:
    """The images (all one size) in rows of ``columns``, each with its label above it."""
    if not images:
        raise ValueError("a contact sheet needs at least one image")
    if len(labels) != len(images):
        raise ValueError(f"{len(images)} images but {len(labels)} labels")
    h, w = images[0].shape[:2]
    cols = min(columns, len(images))
    rows = -(-len(images) // cols)
    size = max(11, h // 26)
    band = size + GAP * 2
    sheet = Image.new("RGB", (cols * w + (cols + 1) * GAP, rows * (h + band) + (rows + 1) * GAP),
                      (255, 255, 255))  # fmt: skip
    draw = ImageDraw.Draw(sheet)
    f = font(size)
    for k, (image, label) in enumerate(zip(images, labels, strict=True)):
        r, c = divmod(k, cols)
        x = GAP + c * (w + GAP)
        y = GAP + r * (h + band + GAP)
        draw.text((x + GAP, y + GAP // 2), label, fill=(30, 30, 30), font=f)
        sheet.paste(Image.fromarray(image), (x, y + band))
    return np.asarray(sheet)
