"""Reading XML from elsewhere (SiGML signs, BML blocks) into elements that keep their
line and column.

Such files come from other programs and other people, so they are read by defusedxml:
no entity declaration, no external entity and no DTD fetch is allowed, and nothing is
looked up on the network. Sizes are bounded before anything grows with them: the bytes
(by the caller), the depth of the element tree, the number of elements and the text they
hold. Any way a document can fail, it fails as a diagnostic at its line and column.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from xml.etree.ElementTree import ParseError
from xml.parsers import expat

import defusedxml.ElementTree as defused
from defusedxml import DefusedXmlException

from .qsl.ast import Position, Span
from .qsl.diagnostics import Diagnostic, error, point_span


@dataclass(frozen=True)
class XmlLimits:
    """What one document may hold at most."""

    depth: int = 64
    elements: int = 20_000
    text: int = 1_000_000


@dataclass(frozen=True)
class Element:
    """One XML element: its local tag and namespace, attributes (in file order: a
    namespaced one as ``{namespace}name``), children, the text before its first child,
    the text after it up to its next sibling (``tail``), and its place."""

    tag: str
    attributes: dict[str, str]
    children: tuple[Element, ...]
    span: Span = field(compare=False, repr=False)
    namespace: str = ""
    text: str = ""
    tail: str = ""

    def get(self, name: str, default: str | None = None) -> str | None:
        return self.attributes.get(name, default)

    def flag(self, name: str) -> bool:
        return self.attributes.get(name, "false").lower() == "true"


@dataclass(frozen=True)
class XmlRead:
    """A document's text for messages, and its root element or the error that stopped it."""

    text: str
    root: Element | None
    diagnostics: tuple[Diagnostic, ...]


class _TooBig(Exception):
    pass


@dataclass
class _Open:
    tag: str
    attributes: dict[str, str]
    at: Position
    children: list[Element] = field(default_factory=list)
    text: list[str] = field(default_factory=list)
    #: the text after each child so far
    tails: list[list[str]] = field(default_factory=list)


class _Builder:
    """An ElementTree target that records where each element starts."""

    def __init__(self, source: str, limits: XmlLimits) -> None:
        self.source = source
        self.limits = limits
        self.parser: defused.DefusedXMLParser | None = None
        self.stack: list[_Open] = []
        self.root: Element | None = None
        self.count = 0
        self.chars = 0

    def _position(self) -> Position:
        assert self.parser is not None
        raw = self.parser.parser  # the expat parser under ElementTree's
        return Position(raw.CurrentLineNumber, raw.CurrentColumnNumber + 1)

    def start(self, tag: str, attributes: dict[str, str]) -> None:
        self.count += 1
        if len(self.stack) >= self.limits.depth:
            raise _TooBig(f"elements nest more than {self.limits.depth} deep")
        if self.count > self.limits.elements:
            raise _TooBig(f"the document holds more than {self.limits.elements} elements")
        self.stack.append(_Open(tag, dict(attributes), self._position()))

    def end(self, tag: str) -> None:
        done = self.stack.pop()
        end = self._position()
        namespace, local = split_name(done.tag)
        children = tuple(
            _with_tail(child, "".join(tail))
            for child, tail in zip(done.children, done.tails, strict=True)
        )
        element = Element(
            local,
            {_attribute(name): value for name, value in done.attributes.items()},
            children,
            Span(self.source, done.at, max(end, done.at)),
            namespace,
            "".join(done.text),
        )
        if self.stack:
            parent = self.stack[-1]
            parent.children.append(element)
            parent.tails.append([])
        else:
            self.root = element

    def data(self, text: str) -> None:
        self.chars += len(text)
        if self.chars > self.limits.text:
            raise _TooBig(f"the document holds more than {self.limits.text} characters of text")
        if not self.stack:
            return
        top = self.stack[-1]
        (top.tails[-1] if top.tails else top.text).append(text)

    def close(self) -> Element | None:
        return self.root


def _with_tail(element: Element, tail: str) -> Element:
    return Element(
        element.tag,
        element.attributes,
        element.children,
        element.span,
        element.namespace,
        element.text,
        tail,
    )


def split_name(name: str) -> tuple[str, str]:
    """``{namespace}local`` as (namespace, local); a plain name has the namespace ''."""
    if name.startswith("{") and "}" in name:
        namespace, local = name[1:].split("}", 1)
        return namespace, local
    return "", name


def _attribute(name: str) -> str:
    """Attributes in no namespace by their local name; others keep ``{namespace}``."""
    namespace, local = split_name(name)
    return name if namespace else local


def parse_xml(
    data: bytes | str, source: str, what: str = "the document", limits: XmlLimits | None = None
) -> XmlRead:
    """Parse XML bytes (the XML declaration names their encoding) or text, hardened;
    ``what`` names the kind of document in messages ('SiGML', 'BML')."""
    text = data if isinstance(data, str) else data.decode("utf-8", errors="replace")
    builder = _Builder(source, limits or XmlLimits())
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
        return XmlRead(text, None, (error(f"not well-formed XML: {message}", at),))
    except (_TooBig, DefusedXmlException) as exc:
        raw = parser.parser
        at = point_span(source, raw.CurrentLineNumber, raw.CurrentColumnNumber + 1)
        reason = str(exc) if isinstance(exc, _TooBig) else _forbidden(exc, what)
        return XmlRead(text, None, (error(f"refused: {reason}", at),))
    except (ValueError, LookupError) as exc:  # an encoding Python does not know, say
        at = point_span(source, 1, 1)
        return XmlRead(text, None, (error(f"cannot read the XML: {exc}", at),))
    if builder.root is None:
        return XmlRead(text, None, (error("no XML element", point_span(source, 1, 1)),))
    return XmlRead(text, builder.root, ())


def _forbidden(exc: DefusedXmlException, what: str) -> str:
    kind = type(exc).__name__
    if kind == "DTDForbidden":
        return f"a document type declaration ({what} needs none, and it could fetch or expand)"
    if kind == "EntitiesForbidden":
        return "an entity declaration (entity expansion is off for files from elsewhere)"
    return "a reference to an external resource (network access is off)"
