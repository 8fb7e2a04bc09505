"""The fast reader's items: movements, locations, hand configurations, orientations.

Each call is read the way the grammar spells it; a line end is blank space inside a call
except just after a location's closing parenthesis, where lark's lexer takes it for the
end of a line (an error), so the reader declines there.
"""

from __future__ import annotations

import re
from typing import Any

from . import ast
from . import local_checks as lc
from .fast_tokens import Cursor, Decline
from .vocabulary import (
    BASIC_CONFIGURATIONS,
    BODY_LOCATIONS,
    DISTANCES,
    FINGERS,
    MODIFIERS,
    MOVEMENT_ARITY,
    ORIENTATION_KINDS,
    PROXIMITIES,
    SIZES,
)

_DISTANCES = frozenset(DISTANCES)
_PROXIMITIES = frozenset(PROXIMITIES)
_BODY_LOCATIONS = frozenset(BODY_LOCATIONS)
_BASICS = frozenset(BASIC_CONFIGURATIONS)
_MODIFIERS = frozenset(MODIFIERS) | {m[2:] for m in MODIFIERS}
_FINGERS = frozenset(FINGERS)
_KINDS = frozenset(ORIENTATION_KINDS)
_SIZES = frozenset(SIZES)
_AXIS = "(left|right|forward|backward|up|down)"
_DIRECTION = re.compile(f"{_AXIS}(-{_AXIS})*")


class ItemReader(Cursor):
    """Reads one item at the cursor, or declines."""

    def item(self) -> ast.Item:
        word = self.t[self.i]
        arity = MOVEMENT_ARITY.get(word)
        if arity is not None:
            return self.movement(word, *arity)
        if word == "point":
            location = self.location()
            return ast.Movement("pointing", (location,), None, location.span)
        if word == "configuration":
            return self.configuration()
        if word == "orientation":
            return self.orientation()
        raise Decline

    def movement(self, primitive: str, n: int, counted: bool) -> ast.Movement:
        start = self.i
        self.i += 1
        self.expect("(")
        locations = [self.location()]
        for _ in range(n - 1):
            self.tight(",")
            locations.append(self.location())
        count = None
        if counted:
            self.tight(",")
            k = self.number()
            what = f"the count of {primitive}"
            count = lc.whole(self.t[k], self.span(k, k), what, self.out)
            last = self.expect(")")
        else:
            last = self.tight(")")
        return ast.Movement(primitive, tuple(locations), count, self.span(start, last))

    def direction(self) -> ast.Direction:
        word = self.skip()
        if not _DIRECTION.fullmatch(word):
            raise Decline
        self.i += 1
        return lc.direction(word, self.span(self.i - 1, self.i - 1), self.out)

    def location(self) -> ast.Location:
        start = self.expect("point")
        self.expect("(")
        word = self.skip()
        if word in _PROXIMITIES:
            self.i += 1
            self.expect(",")
            body = self.t[self.one_of(_BODY_LOCATIONS)]
            direction = None
            if self.skip() == ",":
                self.i += 1
                direction = self.direction()
            last = self.expect(")")
            proximity: Any = word
            return ast.BodyPoint(proximity, body, direction, self.span(start, last))
        if word == "here":
            return self.relative(start)
        space = self.direction()
        distance: Any = None
        if self.skip() == ",":
            self.i += 1
            distance = self.t[self.one_of(_DISTANCES)]
        last = self.expect(")")
        return ast.SpacePoint(space, distance, self.span(start, last))

    def relative(self, start: int) -> ast.RelativePoint:
        self.i += 1
        direction, size = None, None
        if self.skip() == ",":
            self.i += 1
            direction = self.direction()
            if self.skip() == ",":
                self.i += 1
                size = self.t[self.one_of(_SIZES)]
        last = self.expect(")")
        return ast.RelativePoint(direction, size, self.span(start, last))  # type: ignore[arg-type]

    def configuration(self) -> ast.Configuration:
        start = self.i
        self.i += 1
        self.expect("(")
        basic = self.t[self.one_of(_BASICS)]
        modifiers = []
        if self.skip() == ",":
            self.i += 1
            modifiers.append(self.modifier())
            while True:
                word = self.skip()
                if word == ",":
                    self.i += 1
                    modifiers.append(self.modifier())
                elif word in _MODIFIERS:
                    modifiers.append(self.modifier())
                else:
                    break
        last = self.expect(")")
        return ast.Configuration(basic, tuple(modifiers), self.span(start, last))

    def modifier(self) -> ast.Modifier:
        start = self.one_of(_MODIFIERS)
        kind = lc.modifier_kind(self.t[start])
        self.expect("(")
        k = self.one_of(_FINGERS)
        fingers = [(self.t[k], self.span(k, k))]
        while True:
            word = self.skip()
            if word == ",":
                self.i += 1
                k = self.one_of(_FINGERS)
            elif word in _FINGERS:
                k = self.i
                self.i += 1
            else:
                break
            fingers.append((self.t[k], self.span(k, k)))
        last = self.expect(")")
        names = lc.fingers_twice(kind, fingers, self.out)
        return ast.Modifier(kind, names, self.span(start, last))

    def orientation(self) -> ast.Orientation:
        start = self.i
        self.i += 1
        self.expect("(")
        palm = self.direction()
        self.expect(",")
        metacarpus = self.direction()
        kind: Any = None
        if self.skip() == ",":
            self.i += 1
            kind = self.t[self.one_of(_KINDS)]
        last = self.expect(")")
        return ast.Orientation(palm, metacarpus, kind, self.span(start, last))
