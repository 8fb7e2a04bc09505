"""Reading gestural SiGML into a tree of elements that keep their line and column.

SiGML files come from elsewhere: they are read by the hardened reader of
`reactive_gest.xml_tree` (no entities, no DTD, no network), the file's bytes bounded as
for QSL, the tree's depth and size as below. Any way a file can fail, it fails as a
diagnostic at its line and column. Element tags are read without their namespace:
SiGML is written with none, but tools add one.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..qsl.diagnostics import Diagnostic, error
from ..qsl.sources import MAX_SOURCE_BYTES, read_file_bytes
from ..xml_tree import Element, XmlLimits, parse_xml

SIGML_SUFFIX = ".sigml"
#: Deeper trees are refused: the dictionary's deepest sign is 7 levels deep.
MAX_DEPTH = 64
#: More elements are refused: the dictionary's largest file holds about 60.
MAX_ELEMENTS = 20_000
LIMITS = XmlLimits(depth=MAX_DEPTH, elements=MAX_ELEMENTS)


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


def parse_sigml(data: bytes | str, source: str) -> SigmlRead:
    """Parse SiGML bytes (the XML declaration names their encoding) or text."""
    read = parse_xml(data, source, "SiGML", LIMITS)
    if read.root is None:
        return SigmlRead(read.text, None, read.diagnostics)
    return SigmlRead(read.text, *_document(read.root, source))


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
