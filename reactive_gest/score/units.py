"""Numbers and units of the quantitative language, written so that they read back exactly.

The printer writes every float with its shortest repr and always in SI units (m, s, rad),
so that parsing what it wrote gives the same bits. Fractions are written in percent: the
shift by two decimal places is done on the decimal text, not in binary, so it is exact
too. By hand one may also write cm, mm and ms (decimal shifts, exact as well) and deg
(converted with a multiplication, so not bit-exact).
"""

from __future__ import annotations

import math
from decimal import Decimal
from typing import Final, Literal, TypeAlias

Dimension: TypeAlias = Literal["length", "time", "angle", "fraction"]

#: Decimal places each unit shifts by to reach the SI unit of its dimension.
_SHIFTS: Final[dict[str, tuple[Dimension, int]]] = {
    "m": ("length", 0),
    "cm": ("length", -2),
    "mm": ("length", -3),
    "s": ("time", 0),
    "ms": ("time", -3),
    "rad": ("angle", 0),
    "%": ("fraction", -2),
}
#: The unit the printer writes for each dimension.
SI: Final[dict[Dimension, str]] = {"length": "m", "time": "s", "angle": "rad", "fraction": "%"}
_NAMES: Final[dict[Dimension, str]] = {
    "length": "length (m, cm or mm)",
    "time": "time (s or ms)",
    "angle": "angle (rad or deg)",
    "fraction": "fraction (%)",
}
#: Digits beyond which a number is refused before Python converts it.
MAX_DIGITS: Final = 400


class UnitError(ValueError):
    """A unit that does not fit its quantity; the message says what would."""


def dimension_name(dimension: Dimension) -> str:
    return _NAMES[dimension]


def units_of(dimension: Dimension) -> tuple[str, ...]:
    found = tuple(u for u, (d, _) in _SHIFTS.items() if d == dimension)
    return (*found, "deg") if dimension == "angle" else found


def format_number(value: float) -> str:
    """The shortest text that reads back as ``value``; ``2.0`` is written ``2``."""
    text = repr(float(value))
    return text[:-2] if text.endswith(".0") else text


def format_quantity(value: float, dimension: Dimension) -> str:
    if dimension == "fraction":
        return f"{_shift(repr(float(value)), 2)} %"
    return f"{format_number(value)} {SI[dimension]}"


def read_number(text: str) -> float:
    """A number token as a float; ``ValueError`` when it has absurdly many digits."""
    if len(text) > MAX_DIGITS:
        raise ValueError(f"number has more than {MAX_DIGITS} characters")
    value = float(text)
    if math.isinf(value):
        raise ValueError(f"number '{text}' is too large")
    return value


def read_quantity(number: str, unit: str, dimension: Dimension) -> float:
    """``number unit`` in the SI unit of ``dimension``; raises UnitError on a wrong unit."""
    if unit == "deg" and dimension == "angle":
        return math.radians(read_number(number))
    found = _SHIFTS.get(unit)
    if found is None or found[0] != dimension:
        raise UnitError(f"'{unit}' is not a unit of {dimension_name(dimension)}")
    shift = found[1]
    if shift == 0:
        return read_number(number)
    return read_number(_shift(number, shift))


def si_hint(number: str, unit: str, dimension: Dimension) -> str | None:
    """For a unit of the wrong dimension, nothing; for a misspelt one, the close match."""
    close = [u for u in units_of(dimension) if u.lower() == unit.lower()]
    return f"write '{number} {close[0]}'" if close else None


def _shift(text: str, places: int) -> str:
    """The decimal text of ``text`` times 10**places, computed on the digits."""
    if len(text) > MAX_DIGITS:
        raise ValueError(f"number has more than {MAX_DIGITS} characters")
    try:
        value = Decimal(text).scaleb(places)
    except ArithmeticError as exc:  # InvalidOperation, Overflow: exponents past 10**6
        raise ValueError(f"number '{text}' is out of range") from exc
    if not value.is_finite():
        return text
    if value == 0:
        return "-0" if value.is_signed() else "0"
    exponent = value.adjusted()
    if -7 <= exponent < 21:
        out = format(value, "f")
        if "." in out:
            out = out.rstrip("0").rstrip(".")
        return out
    return format(value.normalize(), "e").replace("E", "e")
