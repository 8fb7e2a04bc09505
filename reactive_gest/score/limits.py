"""The bounds a Score must keep, whoever wrote it (docs/quantitative.md lists them)."""

from __future__ import annotations

from typing import Final

#: Parts in one score (a phrase of signs has tens; a long generated piece, thousands).
MAX_PARTS: Final = 100_000
#: Targets in one score, all tracks together.
MAX_TARGETS: Final = 1_000_000
#: Characters of a key or a name, and of an origin's path.
MAX_KEY_CHARS: Final = 1000
MAX_PATH_CHARS: Final = 4096
#: Largest origin line or column.
MAX_LINE: Final = 2**31 - 1
#: A part runs 1 to MAX_REPEAT times.
MAX_REPEAT: Final = 100
#: Longest delay (after-start) and absolute start time (at), in seconds.
MAX_DELAY: Final = 3600.0
#: Shortest direction vector (palm, metacarpus) that can be normalised.
MIN_NORM: Final = 1e-9
#: Palm and metacarpus closer to parallel than this (sine of their angle) are refused.
MIN_SINE: Final = 0.01
