"""The closed word lists of QSL (paper section 4.2), in one place.

The grammar file spells the same words as terminals; a test keeps the two in step.
Other stages (suggestions, formatter, compiler) read the lists from here.
"""

from __future__ import annotations

from typing import Final

LATERAL: Final = ("left", "right")
SAGITTAL: Final = ("forward", "backward")
VERTICAL: Final = ("up", "down")
DIRECTION_AXES: Final = (LATERAL, SAGITTAL, VERTICAL)
DIRECTION_WORDS: Final = LATERAL + SAGITTAL + VERTICAL

DISTANCES: Final = ("proximal", "medial", "distal", "extended")
DEFAULT_DISTANCE: Final = "medial"

PROXIMITIES: Final = ("near", "contact")

#: ``point(here[, direction[, size]])``: a place relative to where the hand is when its
#: movement starts; sizes are steps of that length (fractions of the arm's reach).
HERE: Final = "here"
SIZES: Final = ("small", "medium", "large")
DEFAULT_SIZE: Final = "medium"

BODY_LOCATIONS: Final = (
    "head", "ear", "eye", "nose", "mouth", "chin", "forehead", "temple", "top-head",
    "cheek", "shoulder", "chest", "arm", "elbow", "forearm", "wrist", "hand",
)  # fmt: skip
#: Body locations that exist on both sides; they default to the acting arm's side.
PAIRED_BODY_LOCATIONS: Final = ("ear", "eye", "temple", "cheek", "shoulder")
#: Body locations on the other arm (the acting hand cannot touch its own wrist).
OTHER_ARM_LOCATIONS: Final = ("arm", "elbow", "forearm", "wrist", "hand")

BASIC_CONFIGURATIONS: Final = ("angle", "hook", "spread", "fist", "stretched")
MODIFIERS: Final = (
    "f-spread", "f-clenched", "f-angle", "f-hook", "f-round", "f-contact", "f-crossing",
    "f-foldup",
)  # fmt: skip
FINGERS: Final = ("thumb", "index", "middle", "ring", "little")

ORIENTATION_KINDS: Final = ("relative", "absolute")
DEFAULT_ORIENTATION_KIND: Final = "relative"

#: Movement primitive -> number of locations; primitives marked True take a count last.
MOVEMENT_ARITY: Final[dict[str, tuple[int, bool]]] = {
    "pointing": (1, False),
    "straight-line": (2, False),
    "curve": (3, False),
    "ellipse": (4, False),
    "wave": (3, True),
    "zigzag": (3, True),
    "spiral": (3, True),
}
MOVEMENT_SIGNATURES: Final[dict[str, str]] = {
    "pointing": "pointing(target)",
    "straight-line": "straight-line(start, end)",
    "curve": "curve(start, intermediate, end)",
    "ellipse": "ellipse(start, first-intermediate, second-intermediate, end)",
    "wave": "wave(start, intermediate, end, number-of-waves)",
    "zigzag": "zigzag(start, intermediate, end, number-of-zigzags)",
    "spiral": "spiral(start, centre, end, number-of-turns)",
}

TIME_UNITS: Final = ("ms", "sec")
ARMS: Final = ("left-arm", "right-arm")

#: Words that end an id on a header line: they start an ident-body or a synchro rule.
DIRECTIVE_WORDS: Final = ("left-arm", "right-arm", "synchro1", "synchro2", "synchro-abs", "repeat")

#: Bounds on the numbers a file may hold (see docs/qsl.md).
MAX_REPEAT: Final = 100
MAX_PERIODS: Final = 100
MAX_DELAY_SECONDS: Final = 3600.0

#: Every keyword of the language; an id that contains one is printed quoted.
KEYWORDS: Final = frozenset(
    {
        "begin", "end", "parbegin", "parend", "parent", "phrase", "gesture",
        "elementary-gesture", "seq-gestem", "point", "configuration", "orientation",
        "synchro1", "synchro2", "synchro-abs", "repeat", "at", "from", "after", "ms", "sec",
        "left-arm", "right-arm", *MOVEMENT_ARITY, *DIRECTION_WORDS, *DISTANCES, *PROXIMITIES,
        HERE, *SIZES,
        *BODY_LOCATIONS, *BASIC_CONFIGURATIONS, *MODIFIERS, *(m[2:] for m in MODIFIERS),
        *FINGERS, *ORIENTATION_KINDS,
    }
)  # fmt: skip
