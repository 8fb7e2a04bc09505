"""HamNoSys hand shapes and hand orientations as QSL configurations and orientations.

The tables are docs/sigml.md's, element by element. Every attribute the tables cannot
say is named by the caller's ``lost`` list, so the import can warn at its element.
"""

from __future__ import annotations

import functools
import itertools
import math
from dataclasses import dataclass

import numpy as np

from ..qsl import ast

DIGITS = {"1": "thumb", "2": "index", "3": "middle", "4": "ring", "5": "little"}
LONG_FINGERS = ("index", "middle", "ring", "little")


@dataclass(frozen=True)
class Shape:
    """A hand shape under construction: a basic configuration and its modifiers."""

    basic: str
    modifiers: tuple[tuple[str, tuple[str, ...]], ...]
    extended: tuple[str, ...]  # the fingers a bend (mainbend) applies to

    def configuration(self, span: ast.Span) -> ast.Configuration:
        mods = tuple(ast.Modifier(kind, fingers, span) for kind, fingers in self.modifiers)
        return ast.Configuration(self.basic, mods, span)

    def plus(self, kind: str, fingers: tuple[str, ...]) -> Shape:
        if not fingers:
            return self
        return Shape(self.basic, (*self.modifiers, (kind, fingers)), self.extended)


def _selected(default: tuple[str, ...], special: str | None) -> tuple[str, ...]:
    if not special:
        return default
    picked = tuple(DIGITS[d] for d in special if d in DIGITS and d != "1")
    return picked or default


#: Shapes whose fingers are stretched out of a fist; the others are whole-hand shapes.
_FROM_FIST = {
    "finger2": (("index",), True),
    "finger23": (("index", "middle"), True),
    "finger23spread": (("index", "middle"), False),
}

#: Whole-hand shapes: (basic, modifiers, extended fingers).
_WHOLE: dict[str, tuple[str, tuple[tuple[str, tuple[str, ...]], ...], tuple[str, ...]]] = {
    "flat": ("stretched", (), LONG_FINGERS),
    "fist": ("fist", (), ()),
    "finger2345": ("spread", (), LONG_FINGERS),
    "pinch12": ("stretched", (("f-contact", ("thumb", "index")),), ("middle", "ring", "little")),
    "pinchall": ("stretched", (("f-contact", ("thumb", *LONG_FINGERS)),), ()),
    "pinch12open": ("stretched", (("f-round", ("thumb", "index")),), ("middle", "ring", "little")),
    "cee12": ("fist", (("f-round", ("thumb", "index")),), ()),
    "cee12open": ("fist", (("f-round", ("thumb", "index")),), ()),
    "ceeall": ("stretched", (("f-round", ("thumb", *LONG_FINGERS)),), ()),
}
HANDSHAPES = frozenset(_WHOLE) | frozenset(_FROM_FIST)

#: Thumb positions: the modifier they add (None: the shape's own thumb).
_THUMB = {"out": "f-spread", "across": "f-foldup", "opposed": "f-round"}
#: What each shape's thumb already is, so that naming it adds nothing.
_OWN_THUMB = {"fist": "across", "finger2": "across", "finger23": "across",
              "finger23spread": "across", "flat": None, "finger2345": "out"}  # fmt: skip

#: Finger bends: (modifier, exact); double bends are the nearest single one.
BENDS = {
    "bent": ("f-angle", True),
    "round": ("f-round", True),
    "hooked": ("f-hook", True),
    "dblbent": ("f-angle", False),
    "dblhooked": ("f-hook", False),
}


def handshape(attrs: dict[str, str], lost: list[str]) -> Shape | None:
    """The shape a ``handconfig`` names (None when it names none)."""
    name = attrs.get("handshape")
    if name is None:
        return None
    special = attrs.get("specialfingers")
    if name in _FROM_FIST:
        default, together = _FROM_FIST[name]
        fingers = _selected(default, special)
        shape = Shape("fist", (("f-spread", fingers),), fingers)
        if together:
            shape = shape.plus("f-clenched", fingers)
    elif name in _WHOLE:
        basic, mods, extended = _WHOLE[name]
        shape = Shape(basic, mods, extended)
        if special:
            lost.append("specialfingers")
        if name == "cee12open":
            lost.append("handshape=cee12open (drawn as cee12)")
    else:
        lost.append(f"handshape={name}")
        return None
    thumb = attrs.get("thumbpos")
    if thumb is not None:
        if thumb not in _THUMB:
            lost.append(f"thumbpos={thumb}")
        elif _OWN_THUMB.get(name) != thumb and not name.startswith(("pinch", "cee")):
            shape = shape.plus(_THUMB[thumb], ("thumb",))
        elif name.startswith(("pinch", "cee")):
            lost.append(f"thumbpos={thumb} on {name}")
    bend = attrs.get("mainbend")
    if bend is not None:
        if bend in BENDS and shape.extended:
            kind, exact = BENDS[bend]
            shape = shape.plus(kind, shape.extended)
            if not exact:
                lost.append(f"mainbend={bend} (drawn as {kind})")
        else:
            lost.append(f"mainbend={bend}")
    for digit, finger in DIGITS.items():
        bend = attrs.get(f"bend{digit}")
        if bend is None:
            continue
        if bend in BENDS:
            kind, exact = BENDS[bend]
            shape = shape.plus(kind, (finger,))
            if not exact:
                lost.append(f"bend{digit}={bend} (drawn as {kind})")
        else:
            lost.append(f"bend{digit}={bend}")
    for other in ("ceeopening", "contactpair", "contactkind", "exempteddigits",
                  "opposedfinger", "thumbenclosed", "successivefingers"):  # fmt: skip
        if other in attrs:
            lost.append(other)
    return shape


# ---- orientation ----------------------------------------------------------------------

#: HamNoSys direction letters in the body frame (x right, y forward, z up).
LETTERS = {
    "u": (0.0, 0.0, 1.0),
    "d": (0.0, 0.0, -1.0),
    "l": (-1.0, 0.0, 0.0),
    "r": (1.0, 0.0, 0.0),
    "o": (0.0, 1.0, 0.0),
    "i": (0.0, -1.0, 0.0),
}
_WORDS = {(0, 0, 1): "up", (0, 0, -1): "down", (-1, 0, 0): "left", (1, 0, 0): "right",
          (0, 1, 0): "forward", (0, -1, 0): "backward"}  # fmt: skip


def letters_vector(value: str, mirror: bool) -> np.ndarray | None:
    """A HamNoSys direction (``uo``, ``dl``, ``uuo``...) as a unit vector; None if bad."""
    if not value or any(c not in LETTERS for c in value):
        return None
    v = np.sum([LETTERS[c] for c in value], axis=0)
    if mirror:
        v[0] = -v[0]
    norm = float(np.linalg.norm(v))
    return None if norm < 1e-9 else v / norm


def direction_word(v: np.ndarray) -> ast.Direction | None:
    """The QSL direction of a vector whose nonzero components are equal in size."""
    nonzero = [abs(c) for c in v if abs(c) > 1e-9]
    if not nonzero or max(nonzero) - min(nonzero) > 1e-9:
        return None
    lateral = "right" if v[0] > 1e-9 else "left" if v[0] < -1e-9 else None
    sagittal = "forward" if v[1] > 1e-9 else "backward" if v[1] < -1e-9 else None
    vertical = "up" if v[2] > 1e-9 else "down" if v[2] < -1e-9 else None
    return ast.Direction(lateral, sagittal, vertical)  # type: ignore[arg-type]


#: The 26 QSL directions as unit vectors.
ALL_DIRECTIONS = [
    np.array(c, dtype=np.float64) / np.linalg.norm(c)
    for c in itertools.product((-1, 0, 1), repeat=3)
    if any(c)
]


def nearest_direction(v: np.ndarray) -> ast.Direction:
    best = max(ALL_DIRECTIONS, key=lambda d: float(d @ v))
    found = direction_word(best)
    assert found is not None
    return found


def palm_vector(extfidir: np.ndarray, palmor: np.ndarray) -> np.ndarray:
    """The palm normal that HamNoSys's palm orientation means for a finger direction.

    The palm dial (u, ur, r, ... ul) is read with the fingers pointing out (forward):
    its directions are then the body's. For another finger direction the dial turns
    with the hand, by the smallest rotation taking "out" to that direction; pointing
    back (in) turns it half round about the vertical.
    """
    out = np.array([0.0, 1.0, 0.0])
    axis = np.cross(out, extfidir)
    s, c = float(np.linalg.norm(axis)), float(out @ extfidir)
    if s < 1e-9:
        rotation = np.eye(3) if c > 0 else np.diag([-1.0, -1.0, 1.0])
    else:
        k = axis / s
        kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
        rotation = np.eye(3) + s * kx + (1 - c) * (kx @ kx)
    palm = rotation @ palmor
    palm = palm - (palm @ extfidir) * extfidir
    norm = float(np.linalg.norm(palm))
    out_palm: np.ndarray = palm / norm if norm > 1e-9 else palm
    return out_palm


def orientation_words(
    extfidir: np.ndarray, palm: np.ndarray
) -> tuple[ast.Direction, ast.Direction, float]:
    """QSL words for a hand frame, and the angle (degrees) between what they give and it.

    QSL keeps the palm direction and turns the metacarpus square to it, so the palm word
    is the one nearest the palm, and the metacarpus word the one whose squared-up
    direction is nearest the finger direction.
    """
    palm_word = nearest_direction(palm)
    p = np.array(palm_word.vector)

    def squared_up(d: np.ndarray) -> float:
        m = d - (d @ p) * p
        norm = float(np.linalg.norm(m))
        return -2.0 if norm < 1e-6 else float(m @ extfidir) / norm

    # among words that square up equally well, the finger direction's own, else the
    # shortest: the file then reads as HamNoSys wrote it
    own = direction_word(extfidir)
    candidates = ([np.array(own.vector)] if own is not None else []) + sorted(
        ALL_DIRECTIONS, key=lambda d: int(np.count_nonzero(np.abs(d) > 1e-9))
    )
    top = max(squared_up(d) for d in candidates)
    chosen = next(d for d in candidates if squared_up(d) > top - 1e-9)
    word = direction_word(chosen)
    assert word is not None
    best = (top, word)
    m_word = best[1]
    m = np.array(m_word.vector)
    m = m - (m @ p) * p
    m /= np.linalg.norm(m)
    wanted = np.column_stack([extfidir, np.cross(palm, extfidir), palm])
    got = np.column_stack([m, np.cross(p, m), p])
    cos = (float(np.trace(wanted.T @ got)) - 1.0) / 2.0
    return palm_word, m_word, math.degrees(math.acos(max(-1.0, min(1.0, cos))))


@functools.lru_cache(maxsize=4096)
def hand_orientation(
    extfidir: tuple[float, float, float], palmor: tuple[float, float, float]
) -> tuple[ast.Direction, ast.Direction, float] | None:
    """QSL words for a finger direction and a palm dial value (unit vectors), and how far
    off they are (degrees); None when the palm lies along the fingers. A dictionary has
    a few dozen such pairs: each is worked out once."""
    e = np.array(extfidir)
    palm = palm_vector(e, np.array(palmor))
    if float(np.linalg.norm(palm)) < 0.5:
        return None
    return orientation_words(e, palm)
