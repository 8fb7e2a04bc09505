"""One gestural SiGML sign to one QSL gesture (docs/sigml.md is the table).

The sign's manual part is walked in document order for the hands it concerns. Each hand
collects three sequences, as QSL's seq-gestems: its hand shapes, its orientations and
its movements; the three run in parallel, each item after the one before. Postures
(``handconfig``, locations) and motions append to them; ``split_*`` elements give their
first child to the dominant hand and their second to the other one; with ``lr_symm``
the other hand does the mirror image. Everything the import cannot say in QSL is a
warning at its element that names what was lost.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

from ..avatar.space import OTHER_ARM, SIZE_FRACTIONS
from ..qsl import ast
from ..qsl.diagnostics import Diagnostic, warning
from ..xml_tree import Element
from . import handshapes as hs
from .places import NEUTRAL, body_place
from .reader import Sign

#: How many times in all a repeated motion is done (HamNoSys: once more, several times).
REPETITIONS = {"fromstart": 2, "fromstart_several": 3, "reverse": 2, "continue": 2,
               "continue_several": 3, "swing": 2}  # fmt: skip
SIZES = {"small": "small", None: "medium", "big": "large"}
#: Directions of a relative place farther than this from what HamNoSys means are warned.
WORD_TOLERANCE_DEG = 10.0
MOTIONS = frozenset({"directedmotion", "circularmotion", "wristmotion", "fingerplay",
                     "nomotion", "tgt_motion", "par_motion", "seq_motion", "rpt_motion",
                     "split_motion"})  # fmt: skip
#: Timing and manner attributes QSL has no word for (the SMS take their own time).
MANNER = ("fast", "slow", "halt", "tense", "speed", "rest", "alternating", "fused",
          "abrupt", "repetition_baseshift", "second_repetition")  # fmt: skip


@dataclass
class Hand:
    """One hand's three sequences and where its posture stands."""

    side: str  # "right" (dominant) or "left"
    mirror: bool  # does the mirror image of what is written (lr_symm)
    shapes: list[ast.Item] = field(default_factory=list)
    orientations: list[ast.Item] = field(default_factory=list)
    movements: list[ast.Item] = field(default_factory=list)
    extfidir: np.ndarray | None = None
    palmor: np.ndarray | None = None

    @property
    def placed(self) -> bool:
        return bool(self.movements)


@dataclass
class Imported:
    """A sign as QSL: its gesture (None when refused) and the warnings on the way."""

    gesture: ast.Gesture | None
    diagnostics: list[Diagnostic]
    features: set[str]
    mouthing: tuple[str, ...]

    @property
    def status(self) -> str:
        if self.gesture is None:
            return "refused"
        return "approximated" if self.diagnostics else "exact"


class SignMapper:
    """Walks one sign into QSL; ``features`` names every element or attribute lost."""

    def __init__(self, sign: Sign, gesture_id: str) -> None:
        self.sign, self.id = sign, gesture_id
        self.diagnostics: list[Diagnostic] = []
        self.features: set[str] = set()

    # ---- reporting ------------------------------------------------------------------

    def lose(self, element: Element, what: Iterable[str]) -> None:
        for item in what:
            feature = item.split(" ", 1)[0].split("=", 1)[0]
            name = f"{element.tag}.{feature}" if feature != element.tag else element.tag
            self.features.add(name)
            what, _, how = item.partition(" (")
            how = how.rstrip(")") if how else "not in QSL, left out"
            self.diagnostics.append(warning(f"<{element.tag}> {what}: {how}", element.span))

    def _lose_once(self, element: Element, hand: Hand, lost: list[str]) -> None:
        """Warn about one element once: a mirrored hand loses what the dominant one did."""
        if hand.side == "right" or not hand.mirror:
            self.lose(element, lost)

    def _manner(self, element: Element) -> None:
        lost = [f"{a}={element.attributes[a]}" for a in MANNER if a in element.attributes]
        if lost:
            self.lose(element, [f"{x} (the motion model sets the tempo)" for x in lost])

    # ---- the walk -------------------------------------------------------------------

    def run(self) -> Imported:
        sign = self.sign
        mouthing = self._nonmanual()
        if sign.manual is None:
            message = "the sign has no manual part (<sign_manual>): nothing for the hands"
            self.diagnostics.append(warning(message, sign.element.span))
            return Imported(None, self.diagnostics, self.features, mouthing)
        dominant = Hand("right", False)
        hands = [dominant]
        manual = sign.manual
        if manual.flag("both_hands"):
            hands.append(Hand("left", manual.flag("lr_symm")))
        if not manual.flag("lr_symm") and manual.flag("both_hands"):
            for symmetry in ("oi_symm", "ud_symm"):
                if manual.flag(symmetry):
                    self.lose(manual, [f"{symmetry} (the other hand does the same, unmirrored)"])
        for attr in ("outofphase", "nondominant", "holdover"):
            if manual.flag(attr):
                self.lose(manual, [attr])
        self._children(manual.children, hands)
        gesture = self._gesture(hands, manual)
        return Imported(gesture, self.diagnostics, self.features, mouthing)

    def _nonmanual(self) -> tuple[str, ...]:
        nonmanual = self.sign.nonmanual
        if nonmanual is None:
            return ()
        words: list[str] = []
        for tier in nonmanual.children:
            for element in _descendants(tier):
                if element.tag == "mouth_picture" and element.get("picture"):
                    words.append(element.get("picture") or "")
            if tier.tag == "mouthing_tier" and all(
                e.tag in ("mouthing_tier", "mouth_picture") for e in _descendants(tier)
            ):
                continue  # mouth pictures become the caption; nothing else is lost
            self.lose(tier, [f"{tier.tag} (non-manual: the avatar has no face or torso)"])
        return tuple(words)

    def _children(self, children: Iterable[Element], hands: list[Hand]) -> None:
        for child in children:
            self._element(child, hands)

    def _element(self, element: Element, hands: list[Hand]) -> None:
        tag = element.tag
        if tag == "handconfig":
            for hand in hands:
                self._handconfig(element, hand)
        elif tag in ("split_handconfig", "split_location", "split_motion"):
            self._split(element, hands)
        elif tag == "location_bodyarm":
            for hand in hands:
                self._location(element, hand)
        elif tag == "location_hand":
            self._hand_location(element, hands)
        elif tag == "handconstellation":
            self._constellation(element, hands)
        elif tag == "directedmotion":
            self._manner(element)
            for hand in hands:
                self._directed(element, hand)
        elif tag == "circularmotion":
            self._manner(element)
            for hand in hands:
                self._circular(element, hand)
        elif tag in ("wristmotion", "fingerplay"):
            self.lose(element, [f"{tag} (the hand holds its posture)"])
        elif tag in ("nomotion", "changeposture"):
            pass
        elif tag in ("tgt_motion", "seq_motion"):
            self._manner(element)
            self._children(element.children, hands)
        elif tag == "par_motion":
            self._manner(element)
            moving = [c for c in element.children if c.tag in ("directedmotion", "circularmotion")]
            if len(moving) > 1:
                self.lose(element, ["par_motion of two movements (done one after the other)"])
            self._children(element.children, hands)
        elif tag == "rpt_motion":
            self._repeat(element, hands)
        elif tag == "sign_manual":
            self._children(element.children, hands)
        else:
            self.lose(element, [tag])

    def _split(self, element: Element, hands: list[Hand]) -> None:
        parts = list(element.children)
        if len(hands) < 2:
            if parts:
                self._element(parts[0], hands[:1])
            return
        for part, hand in zip(parts, hands, strict=False):
            unmirrored = Hand(hand.side, False)
            _share(unmirrored, hand)
            self._element(part, [unmirrored])
            _share(hand, unmirrored)
        if len(parts) != 2:
            self.lose(element, [f"{element.tag} of {len(parts)} parts (two are read)"])

    # ---- postures --------------------------------------------------------------------

    def _handconfig(self, element: Element, hand: Hand) -> None:
        lost: list[str] = []
        attrs = element.attributes
        shape = hs.handshape(attrs, lost)
        for key in ("second_handshape", "second_thumbpos", "second_mainbend", "second_ceeopening"):
            if key in attrs:
                lost.append(f"{key} (drawn as the first shape)")
        if shape is not None:
            hand.shapes.append(shape.configuration(element.span))
        if "extfidir" in attrs or "palmor" in attrs:
            self._orientation(element, hand, lost)
        for key in ("second_extfidir", "second_palmor"):
            if key in attrs:
                lost.append(f"{key} (drawn at the first direction)")
        for key in ("abs_palmor", "rel_palmor"):
            if key in attrs:
                lost.append(key)
        self._lose_once(element, hand, lost)

    def _orientation(self, element: Element, hand: Hand, lost: list[str]) -> None:
        attrs = element.attributes
        if "extfidir" in attrs:
            v = hs.letters_vector(attrs["extfidir"], hand.mirror)
            if v is None:
                lost.append(f"extfidir={attrs['extfidir']}")
            else:
                hand.extfidir = v
        if "palmor" in attrs:
            v = hs.letters_vector(attrs["palmor"], hand.mirror)
            if v is None:
                lost.append(f"palmor={attrs['palmor']}")
            else:
                hand.palmor = v
        if hand.extfidir is None or hand.palmor is None:
            return  # the other half follows in the next handconfig
        found = hs.hand_orientation(_key(hand.extfidir), _key(hand.palmor))
        if found is None:
            lost.append("palmor along the finger direction")
            return
        palm_word, meta_word, error_deg = found
        if error_deg > 1.0:
            lost.append(f"orientation (drawn {error_deg:.0f} degrees off)")
        o = ast.Orientation(palm_word, meta_word, "absolute", element.span)
        if hand.orientations and hand.orientations[-1] == o:
            return
        hand.orientations.append(o)

    def _location(self, element: Element, hand: Hand) -> None:
        place = body_place(element.attributes, element.span)
        lost = list(place.lost)
        parts = [c for c in element.children if c.tag == "location_hand"]
        if parts:
            lost.append("location_hand (the palm centre is placed, not the hand part)")
        location = _mirrored(place.location) if hand.mirror else place.location
        hand.movements.append(ast.Movement("pointing", (location,), None, element.span))
        self._lose_once(element, hand, lost)

    def _hand_location(self, element: Element, hands: list[Hand]) -> None:
        """The dominant hand at a part of the other hand."""
        proximity = "contact" if element.get("contact", "touch") == "touch" else "near"
        target = ast.BodyPoint(proximity, "hand", None, element.span)  # type: ignore[arg-type]
        hands[0].movements.append(ast.Movement("pointing", (target,), None, element.span))
        self.lose(element, ["location_hand (the palm centre goes to the other hand's)"])

    def _constellation(self, element: Element, hands: list[Hand]) -> None:
        """The two hands relative to each other, at a body location if one is given."""
        body = [c for c in element.children if c.tag == "location_bodyarm"]
        parts = [c for c in element.children if c.tag == "location_hand"]
        if len(hands) > 1:
            other = hands[1]
            if body:
                self._location(body[0], Hand(other.side, False, movements=other.movements))
            elif not other.placed:
                other.movements.append(
                    ast.Movement("pointing", (_at(NEUTRAL, element.span),), None, element.span)
                )
        elif body:
            self._location(body[0], hands[0])
        proximity = "contact" if element.get("contact", "touch") == "touch" else "near"
        target = ast.BodyPoint(proximity, "hand", None, element.span)  # type: ignore[arg-type]
        hands[0].movements.append(ast.Movement("pointing", (target,), None, element.span))
        if parts:
            self.lose(element, ["location_hand (the palm centre goes to the other hand's)"])

    # ---- motions --------------------------------------------------------------------

    def _directed(self, element: Element, hand: Hand) -> None:
        lost: list[str] = []
        attrs = element.attributes
        d = hs.letters_vector(attrs.get("direction", ""), hand.mirror)
        if d is None:
            self.lose(element, [f"direction={attrs.get('direction')}"])
            return
        _start(hand, element.span)
        size = SIZES.get(attrs.get("size"), "medium")
        end = self._relative(d, size, element.span, lost)
        if "curve" in attrs:
            c = hs.letters_vector(attrs["curve"], hand.mirror)
            if c is None or abs(float(c @ d)) > 0.99:
                lost.append(f"curve={attrs['curve']}")
                item = ast.Movement("pointing", (end,), None, element.span)
            else:
                length = _length(size)
                mid_vector = 0.5 * length * d + 0.25 * length * (c - (c @ d) * d)
                mid = self._relative_vector(mid_vector, element.span, lost)
                here = ast.RelativePoint(None, None, element.span)
                item = ast.Movement("curve", (here, mid, end), None, element.span)
            if "curve_size" in attrs:
                lost.append(f"curve_size={attrs['curve_size']}")
        else:
            item = ast.Movement("pointing", (end,), None, element.span)
        if "zigzag_style" in attrs or "zigzag_size" in attrs:
            lost.append("zigzag_style (drawn straight)")
        for key in ("second_direction", "ellipse_direction"):
            if key in attrs:
                lost.append(key)
        hand.movements.append(item)
        self._lose_once(element, hand, lost)

    def _circular(self, element: Element, hand: Hand) -> None:
        """A circle about an axis, the hand on it: the ellipse inscribed in a kite whose
        first corner is where the hand is (QSL's ellipse starts at its first corner)."""
        lost: list[str] = []
        attrs = element.attributes
        axis = hs.letters_vector(attrs.get("axis", ""), hand.mirror)
        if axis is None:
            self.lose(element, [f"axis={attrs.get('axis')}"])
            return
        _start(hand, element.span)
        start = hs.letters_vector(attrs["start"], hand.mirror) if "start" in attrs else None
        if start is None or abs(float(start @ axis)) > 0.99:
            start = np.array([0.0, 0.0, -1.0]) if abs(axis[2]) < 0.9 else np.array([0.0, -1.0, 0.0])
        start = start - (start @ axis) * axis
        start /= np.linalg.norm(start)
        u = -start  # from the hand to the centre
        v = np.cross(axis, u)
        radius = _length(SIZES.get(attrs.get("size"), "medium"))
        corners = [u + v, 2.0 * u, u - v]
        places = [ast.RelativePoint(None, None, element.span)]
        places += [self._relative_vector(radius * c, element.span, lost) for c in corners]
        for key in ("end", "clockplus", "second_clockplus", "second_axis"):
            if key in attrs:
                lost.append(f"{key} (a whole circle is drawn)")
        hand.movements.append(ast.Movement("ellipse", tuple(places), None, element.span))
        self._lose_once(element, hand, lost)

    def _relative(
        self, direction: np.ndarray, size: str, span: ast.Span, lost: list[str]
    ) -> ast.RelativePoint:
        word = hs.direction_word(direction)
        if word is None:
            word = hs.nearest_direction(direction)
            off = math.degrees(math.acos(min(1.0, float(np.array(word.vector) @ direction))))
            lost.append(f"direction (drawn {off:.0f} degrees off)")
        return ast.RelativePoint(_at_direction(word, span), size, span)  # type: ignore[arg-type]

    def _relative_vector(self, v: np.ndarray, span: ast.Span, lost: list[str]) -> ast.RelativePoint:
        """The relative place nearest a step ``v`` (in arm reaches)."""
        length = float(np.linalg.norm(v))
        unit = v / length
        word = hs.direction_word(unit) or hs.nearest_direction(unit)
        off = math.degrees(math.acos(min(1.0, float(np.array(word.vector) @ unit))))
        if off > WORD_TOLERANCE_DEG:
            lost.append(f"path (a place of it drawn {off:.0f} degrees off)")
        size = min(_LENGTHS, key=lambda s: abs(_LENGTHS[s] - length))
        return ast.RelativePoint(_at_direction(word, span), size, span)  # type: ignore[arg-type]

    def _repeat(self, element: Element, hands: list[Hand]) -> None:
        kind = element.get("repetition", "fromstart")
        if kind not in REPETITIONS:
            self.lose(element, [f"repetition={kind} (done once)"])
            self._children(element.children, hands)
            return
        if kind not in ("fromstart", "fromstart_several"):
            self.lose(element, [f"repetition={kind} (repeated from the start)"])
        self._manner(element)
        before = [(len(h.shapes), len(h.orientations), len(h.movements)) for h in hands]
        backs = [_return_path(h) for h in hands]
        self._children(element.children, hands)
        for hand, (ns, no, nm), back in zip(hands, before, backs, strict=True):
            shapes, orientations = hand.shapes[ns:], hand.orientations[no:]
            movements = hand.movements[nm:]
            for _ in range(REPETITIONS[kind] - 1):
                # from the start: back to the posture and place the motion started from
                if shapes:
                    hand.shapes += hand.shapes[ns - 1 : ns] + shapes
                if orientations:
                    hand.orientations += hand.orientations[no - 1 : no] + orientations
                if movements:
                    hand.movements += back + movements

    # ---- the gesture ----------------------------------------------------------------

    def _gesture(self, hands: list[Hand], manual: Element) -> ast.Gesture | None:
        egs: list[ast.ElementaryGesture] = []
        for hand in hands:
            children = tuple(
                ast.SeqGestem(None, tuple(items), None, (), manual.span)
                for items in (hand.shapes, hand.orientations, hand.movements)
                if items
            )
            if children:
                arm = "right-arm" if hand.side == "right" else "left-arm"
                egs.append(ast.ElementaryGesture(None, children, arm, (), manual.span))  # type: ignore[arg-type]
        if not egs:
            self.diagnostics.append(warning("the sign says nothing QSL can perform", manual.span))
            return None
        if len(hands) == 1 and _touches_the_other_arm(hands[0]):
            egs.append(self._passive_hand(manual))
        return ast.Gesture(self.id, tuple(egs), None, (), self.sign.element.span)

    def _passive_hand(self, manual: Element) -> ast.ElementaryGesture:
        """The other hand of a one-handed sign placed on it: flat, in front of the body
        (HamNoSys leaves the passive hand unwritten; at rest it hangs out of reach)."""
        self.diagnostics.append(
            warning(
                "the sign touches the other hand, which it does not place: it is held flat "
                "in front of the body",
                manual.span,
            )
        )
        self.features.add("passive_hand")
        span = manual.span
        shape = ast.Configuration("stretched", (), span)
        place = ast.Movement("pointing", (_at(PASSIVE, span),), None, span)
        children = (
            ast.SeqGestem(None, (shape,), None, (), span),
            ast.SeqGestem(None, (place,), None, (), span),
        )
        return ast.ElementaryGesture(None, children, "left-arm", (), span)


# ---- helpers ----------------------------------------------------------------------------

#: The lengths of QSL's sizes, in arm reaches, to pick the size nearest a step.
_LENGTHS = SIZE_FRACTIONS


def _length(size: str) -> float:
    return _LENGTHS[size]


def _key(v: np.ndarray) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


def _descendants(element: Element) -> Iterable[Element]:
    yield element
    for child in element.children:
        yield from _descendants(child)


def _share(to: Hand, source: Hand) -> None:
    to.shapes, to.orientations, to.movements = source.shapes, source.orientations, source.movements
    to.extfidir, to.palmor = source.extfidir, source.palmor


#: Where the passive hand of a one-handed sign on the other hand is held.
PASSIVE = ast.SpacePoint(ast.Direction(sagittal="forward", vertical="down"), "proximal")


def _touches_the_other_arm(hand: Hand) -> bool:
    """Whether a movement of the hand goes to the other arm (its hand, wrist, ...)."""
    return any(
        isinstance(loc, ast.BodyPoint) and loc.body_location in OTHER_ARM
        for item in hand.movements
        if isinstance(item, ast.Movement)
        for loc in item.locations
    )


def _start(hand: Hand, span: ast.Span) -> None:
    """A motion with no place before it starts in the neutral space."""
    if not hand.movements:
        location = _mirrored(_at(NEUTRAL, span)) if hand.mirror else _at(NEUTRAL, span)
        hand.movements.append(ast.Movement("pointing", (location,), None, span))


def _return_path(hand: Hand) -> list[ast.Item]:
    """Movements that bring the hand back to where it is now: its last place that is not
    relative, then the relative steps taken since."""
    for i in range(len(hand.movements) - 1, -1, -1):
        item = hand.movements[i]
        assert isinstance(item, ast.Movement)
        if not any(isinstance(loc, ast.RelativePoint) for loc in item.locations):
            last = item.locations[-1]
            return [ast.Movement("pointing", (last,), None, item.span), *hand.movements[i + 1 :]]
    return []


def _at(point: ast.SpacePoint, span: ast.Span) -> ast.SpacePoint:
    return ast.SpacePoint(_at_direction(point.direction, span), point.distance, span)


def _at_direction(d: ast.Direction, span: ast.Span) -> ast.Direction:
    return ast.Direction(d.lateral, d.sagittal, d.vertical, span)


def _flip(d: ast.Direction | None) -> ast.Direction | None:
    if d is None:
        return None
    lateral = {"left": "right", "right": "left", None: None}[d.lateral]
    return ast.Direction(lateral, d.sagittal, d.vertical, d.span)  # type: ignore[arg-type]


def _mirrored(location: ast.Location) -> ast.Location:
    """The same place for the other hand, left and right swapped."""
    if isinstance(location, ast.SpacePoint):
        flipped = _flip(location.direction)
        assert flipped is not None
        return ast.SpacePoint(flipped, location.distance, location.span)
    if isinstance(location, ast.BodyPoint):
        return ast.BodyPoint(
            location.proximity, location.body_location, _flip(location.direction), location.span
        )
    return ast.RelativePoint(_flip(location.direction), location.size, location.span)
