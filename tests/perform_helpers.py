"""Performing QSL through the full runtime once per test session (it takes seconds)."""

from __future__ import annotations

import asyncio
import tempfile
from functools import cache
from pathlib import Path

from reactive_gest.compiler.pipeline import Prepared, prepare
from reactive_gest.modules.assembly import simulate
from reactive_gest.motion import Motion


@cache
def prepared(text: str) -> Prepared:
    folder = Path(tempfile.mkdtemp(prefix="reactive-gest-test-"))
    path = folder / "performed.qsl"
    path.write_text(text)
    result = prepare([str(path)])
    assert result.score is not None, [result.render(d) for d in result.errors]
    return result


@cache
def performed(text: str, rate: float = 100.0) -> Motion:
    """The motion of what `text` performs, under the virtual clock at `rate`."""
    p = prepared(text)
    assert p.score is not None
    return asyncio.run(simulate(p.score, p.avatar, rate))
