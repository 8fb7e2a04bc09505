"""Reading gestural SiGML into a tree of elements that keep their line and column.

SiGML files come from elsewhere, so they are read by defusedxml: no entity declaration,
no external entity and no DTD fetch is allowed, and nothing is looked up on the network.
Sizes are bounded before anything grows with them: the file's bytes (as for QSL), the
depth of the element tree and the number of elements. Any way a file can fail, it
fails as a diagnostic at its line and column.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from xml.etree.ElementTree import ParseError
from xml.parsers import expat

import defusedxml.ElementTree as defused
from defusedxml import DefusedXmlException

from ..qsl.ast import Position, Span
from ..qsl.diagnostics import Diagnostic, error, point_span
from ..qsl.sources import MAX_SOURCE_BYTES, read_file_bytes

SIGML_SUFFIX = ".sigml"
#: Deeper trees are refused: the dictionary's deepest sign is 7 levels deep.
MAX_DEPTH = 64
#: More elements are refused: the dictionary's largest file holds about 60.
MAX_ELEMENTS = 20_000


@dataclass(frozen=True)
class Element:
    """One XML element: its tag, attributes (in file order), children and place."""

    tag: str
    attributes: dict[str, str]
    children: tuple[Element, ...]
    span: Span = field(compare=False, repr=False)

    def get(self, name: str, default: str | None = None) -> str | None:
        return self.attributes.get(name, default)

    def flag(self, name: str) -> bool:
        return self.attributes.get(name, "false").lower() == "true"


@dataclass(frozen=True)
class Sign:
    """A ``<hamgestural_sign>``: its gloss, its manual and non-manual parts."""

    gloss: str | None
    manual: Element | None
    nonmanual: Element | None
    element: Element


@dataclass(frozen=True)
class SigmlDocument:
    """The signs of one file, in order, and what was not a gestural sign."""

    source: str
    signs: tuple[Sign, ...]
    diagnostics: tuple[Diagnostic, ...] = ()


@dataclass(frozen=True)
class SigmlRead:
    """A file's text for messages (None when unreadable), its document or its errors."""

    text: str | None
    document: SigmlDocument | None
    diagnostics: tuple[Diagnostic, ...]


class _TooBig(Exception):
    pass


class _Builder:
    """An ElementTree target that records where each element starts."""

    def __init__(self, source: str) -> None:
        self.source = source
        self.parser: defused.DefusedXMLParser | None = None
        self.stack: list[tuple[str, dict[str, str], list[Element], Position]] = []
        self.root: Element | None = None
        self.count = 0

    def _position(self) -> Position:
        assert self.parser is not None
        raw = self.parser.parser  # the expat parser under ElementTree's
        return Position(raw.CurrentLineNumber, raw.CurrentColumnNumber + 1)

    def start(self, tag: str, attributes: dict[str, str]) -> None:
        self.count += 1
        if len(self.stack) >= MAX_DEPTH:
            raise _TooBig(f"elements nest more than {MAX_DEPTH} deep")
        if self.count > MAX_ELEMENTS:
            raise _TooBig(f"the file holds more than {MAX_ELEMENTS} elements")
        self.stack.append((tag, dict(attributes), [], self._position()))

    def end(self, tag: str) -> None:
        name, attributes, children, at = self.stack.pop()
        end = self._position()
        span = Span(self.source, at, max(end, at))
        element = Element(_local(name), attributes, tuple(children), span)
        if self.stack:
            self.stack[-1][2].append(element)
        else:
            self.root = element

    def data(self, text: str) -> None:
        pass

    def close(self) -> Element | None:
        return self.root


def _local(tag: str) -> str:
    """A tag without its namespace: SiGML is written with none, but tools add one."""
    return tag.rsplit("}", 1)[-1]


def parse_sigml(data: bytes | str, source: str) -> SigmlRead:
    """Parse SiGML bytes (the XML declaration names their encoding) or text."""
    text = data if isinstance(data, str) else data.decode("utf-8", errors="replace")
    builder = _Builder(source)
    parser = defused.DefusedXMLParser(
        target=builder, forbid_dtd=True, forbid_entities=True, forbid_external=True
    )
    builder.parser = parser
    try:
        parser.feed(data)
        parser.close()
    except (ParseError, expat.ExpatError) as exc:
        line, column = getattr(exc, "position", None) or (exc.lineno or 1, exc.offset or 0)
        at = point_span(source, int(line), int(column) + 1)
        code = getattr(exc, "code", 0)
        message = expat.ErrorString(code) if code else str(exc)
        return SigmlRead(text, None, (error(f"not well-formed XML: {message}", at),))
    except (_TooBig, DefusedXmlException) as exc:
        raw = parser.parser
        at = point_span(source, raw.CurrentLineNumber, raw.CurrentColumnNumber + 1)
        reason = str(exc) if isinstance(exc, _TooBig) else _forbidden(exc)
        return SigmlRead(text, None, (error(f"refused: {reason}", at),))
    except (ValueError, LookupError) as exc:  # an encoding Python does not know, say
        return SigmlRead(
            text, None, (error(f"cannot read the XML: {exc}", point_span(source, 1, 1)),)
        )
    root = builder.root
    if root is None:
        return SigmlRead(
            text, None, (error("the file holds no XML element", point_span(source, 1, 1)),)
        )
    return SigmlRead(text, *_document(root, source))


def _forbidden(exc: DefusedXmlException) -> str:
    kind = type(exc).__name__
    if kind == "DTDForbidden":
        return "a document type declaration (SiGML needs none, and it could fetch or expand)"
    if kind == "EntitiesForbidden":
        return "an entity declaration (entity expansion is off for files from elsewhere)"
    return "a reference to an external resource (network access is off)"


def _document(root: Element, source: str) -> tuple[SigmlDocument | None, tuple[Diagnostic, ...]]:
    if root.tag == "hamgestural_sign":
        elements: tuple[Element, ...] = (root,)
    elif root.tag == "sigml":
        elements = root.children
    else:
        message = f"<{root.tag}> is not SiGML: the root must be <sigml> or <hamgestural_sign>"
        return None, (error(message, root.span),)
    signs: list[Sign] = []
    notes: list[Diagnostic] = []
    for element in elements:
        if element.tag != "hamgestural_sign":
            what = "HamNoSys notation" if element.tag == "hns_sign" else f"<{element.tag}>"
            notes.append(
                error(
                    f"{what} is not read: only gestural SiGML (<hamgestural_sign>) is", element.span
                )
            )
            continue
        manual = next((c for c in element.children if c.tag == "sign_manual"), None)
        nonmanual = next((c for c in element.children if c.tag == "sign_nonmanual"), None)
        signs.append(Sign(element.get("gloss"), manual, nonmanual, element))
    if not signs and not notes:
        notes.append(error("the file holds no sign (<hamgestural_sign>)", root.span))
    return SigmlDocument(source, tuple(signs), tuple(notes)), ()


def read_sigml(path: str | Path) -> SigmlRead:
    """Read one SiGML file, turning every way of failing into a diagnostic."""
    data = read_file_bytes(path, MAX_SOURCE_BYTES)
    if isinstance(data, Diagnostic):
        return SigmlRead(None, None, (data,))
    return parse_sigml(data, str(path))
