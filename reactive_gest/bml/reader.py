"""Reading BML 1.0 blocks: hardened XML (`reactive_gest.xml_tree`) into a `Block`.

Nothing here raises on a block from elsewhere: a document that is not well-formed, or a
block without an id, is one PARSING_FAILURE warning and no block; anything else this
realizer does not take (a behaviour, an attribute, a reference it cannot read) is a
warning about that element, and the rest of the block is kept.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator
from dataclasses import dataclass

from ..qsl.ast import Span
from ..qsl.diagnostics import Diagnostic
from ..qsl.sources import MAX_SOURCE_BYTES, read_file_bytes
from ..xml_tree import Element, XmlLimits, parse_xml
from .model import (
    Behaviour,
    Block,
    BmlWarning,
    Constraint,
    Kind,
    SpeechText,
    SyncRef,
    WarningType,
)

BML_SUFFIX = ".bml"
#: The namespaces a block may be written in: BML 1.0, the earlier draft, or none.
NAMESPACES = frozenset(
    {"http://www.bml-initiative.org/bml/bml-1.0", "http://www.mindmakers.org/projects/BML", ""}
)
#: A block holds at most this much: behaviours and constraints are elements, a speech's
#: words are text.
LIMITS = XmlLimits(depth=32, elements=10_000, text=200_000)
#: A block holds at most this many behaviours and constraints (its prediction is one
#: feedback message).
MAX_BEHAVIOURS = 1000
#: A speech's text holds at most this many characters (about a quarter of an hour).
MAX_SPEECH = 20_000
#: Ids and sync names longer than this are refused (they travel in every feedback).
MAX_ID = 256
#: Times further than this from the block's start (s) are refused.
MAX_SECONDS = 3600.0

#: Spellings of the gesture sync points (BML 1.0, SmartBody, Greta): lower case, without
#: ``_`` and ``-``, to the canonical name.
_SYNC_NAMES = {
    "start": "start",
    "ready": "ready",
    "strokestart": "strokeStart",
    "stroke": "stroke",
    "strokeend": "strokeEnd",
    "relax": "relax",
    "end": "end",
}
#: What each behaviour this realizer performs is, and the attributes it reads besides
#: its sync points.
_KINDS: dict[str, tuple[Kind, frozenset[str]]] = {
    "gesture": ("gesture", frozenset({"id", "lexeme", "mode"})),
    "pointing": ("pointing", frozenset({"id", "target", "mode"})),
    "speech": ("speech", frozenset({"id"})),
    "wait": ("wait", frozenset({"id"})),
}
_MODES = ("LEFT_HAND", "RIGHT_HAND", "BOTH_HANDS")
_MARKERS = {"sync": "id", "tm": "id", "mark": "name"}
_NUMBER = r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?"
_OFFSET = r"[+-](?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?"
_SYNC = re.compile(rf"^(?P<sync>[^\W\d][^:\s]*?)(?P<offset>{_OFFSET})?$")
_PLAIN_NUMBER = re.compile(rf"^{_NUMBER}$")


@dataclass(frozen=True)
class BmlRead:
    """A document's text (for messages) and its block, or the warnings that refused it."""

    text: str
    block: Block | None
    warnings: tuple[BmlWarning, ...]


def canonical_sync(name: str) -> str | None:
    """A gesture sync point's canonical name for any accepted spelling, else None."""
    return _SYNC_NAMES.get(name.replace("_", "").replace("-", "").lower())


def parse_sync_ref(text: str) -> SyncRef | str:
    """``id:sync``, ``id:sync+0.5``, ``block:id:sync-1`` or plain seconds; a string
    saying what is wrong otherwise."""
    text = text.strip()
    if not text or len(text) > 2 * MAX_ID:
        return "an empty or over-long time"
    if _PLAIN_NUMBER.match(text):
        seconds = float(text)
        if not math.isfinite(seconds) or abs(seconds) > MAX_SECONDS:
            return f"{text!r} is not a time within {MAX_SECONDS:g} s"
        return SyncRef(None, "", seconds)
    parts = text.split(":")
    if len(parts) not in (2, 3) or not all(parts):
        return f"{text!r} is neither seconds nor 'behaviour:sync[+offset]'"
    found = _SYNC.match(parts[-1])
    if found is None:
        return f"{text!r}: no sync point after the ':'"
    offset = float(found.group("offset") or 0.0)
    if not math.isfinite(offset) or abs(offset) > MAX_SECONDS:
        return f"{text!r}: the offset is not within {MAX_SECONDS:g} s"
    behaviour = ":".join(parts[:-1])
    return SyncRef(behaviour, found.group("sync"), offset)


def parse_bml(data: bytes | str, source: str) -> BmlRead:
    """Read one ``<bml>`` block from XML bytes or text."""
    read = parse_xml(data, source, "BML", LIMITS)
    if read.root is None:
        d = read.diagnostics[0]
        return BmlRead(read.text, None, (BmlWarning("PARSING_FAILURE", "", _where(d), d.span),))
    root = read.root
    if root.tag != "bml" or root.namespace not in NAMESPACES:
        what = f"<{root.tag}>" + (f" in {root.namespace}" if root.namespace else "")
        message = f"{what} is not a BML block: the root must be <bml>"
        return BmlRead(read.text, None, (BmlWarning("PARSING_FAILURE", "", message, root.span),))
    if sum(1 for _ in _flattened(root)) > MAX_BEHAVIOURS:
        message = f"a block holds at most {MAX_BEHAVIOURS} behaviours and constraints"
        return BmlRead(read.text, None, (BmlWarning("PARSING_FAILURE", "", message, root.span),))
    block_id = (root.get("id") or "").strip()
    if not block_id or len(block_id) > MAX_ID:
        message = "a <bml> block needs an id (at most 256 characters)"
        return BmlRead(read.text, None, (BmlWarning("PARSING_FAILURE", "", message, root.span),))
    return BmlRead(read.text, _Reader(block_id).block(root), ())


def read_bml(path: str) -> BmlRead:
    """Read a BML file (bounded like QSL files; regular files only)."""
    data = read_file_bytes(path, MAX_SOURCE_BYTES)
    if isinstance(data, Diagnostic):
        return BmlRead("", None, (BmlWarning("PARSING_FAILURE", "", data.message, data.span),))
    return parse_bml(data, path)


def _where(d: Diagnostic) -> str:
    return f"{d.span}: {d.message}"


class _Reader:
    def __init__(self, block_id: str) -> None:
        self.block_id = block_id
        self.warnings: list[BmlWarning] = []
        self.ids: set[str] = set()

    def warn(self, kind: WarningType, about: str, message: str, span: Span) -> None:
        target = f"{self.block_id}:{about}" if about else self.block_id
        self.warnings.append(BmlWarning(kind, target, message, span))

    def block(self, root: Element) -> Block:
        composition = (root.get("composition") or "MERGE").strip().upper()
        if composition not in ("MERGE", "APPEND", "REPLACE"):
            self.warn(
                "ATTRIBUTE_NOT_SUPPORTED",
                "",
                f"composition {composition!r} is not MERGE, APPEND or REPLACE: MERGE is used",
                root.span,
            )
            composition = "MERGE"
        for name in root.attributes:
            if name not in ("id", "characterId", "composition"):
                self.warn(
                    "ATTRIBUTE_NOT_SUPPORTED",
                    "",
                    f"<bml> attribute {name!r} is not read",
                    root.span,
                )
        behaviours: list[Behaviour] = []
        constraints: list[Constraint] = []
        for element in _flattened(root):
            if element.tag == "constraint" and element.namespace in NAMESPACES:
                constraints += self.constraint(element)
                continue
            behaviour = self.behaviour(element)
            if behaviour is not None:
                behaviours.append(behaviour)
        return Block(
            self.block_id,
            (root.get("characterId") or "").strip()[:MAX_ID],
            composition,  # type: ignore[arg-type]
            tuple(behaviours),
            tuple(constraints),
            tuple(self.warnings),
            root.span,
        )

    def behaviour(self, element: Element) -> Behaviour | None:
        bid = (element.get("id") or "").strip()
        tag = element.tag
        if not bid or ":" in bid or len(bid) > MAX_ID:
            message = f"<{tag}> needs an id without ':' (at most {MAX_ID} characters): left out"
            self.warn("PARSING_FAILURE", bid, message, element.span)
            return None
        if bid in self.ids:
            self.warn(
                "PARSING_FAILURE",
                bid,
                f"a second behaviour with the id {bid!r}: left out",
                element.span,
            )
            return None
        self.ids.add(bid)
        known = _KINDS.get(tag) if element.namespace in NAMESPACES else None
        kind: Kind = known[0] if known else "unsupported"
        readable = known[1] if known else frozenset({"id"})
        if known is None:
            where = f" in {element.namespace}" if element.namespace else ""
            self.warn(
                "BEHAVIOR_TYPE_NOT_SUPPORTED",
                bid,
                f"<{tag}>{where} is not performed (this realizer moves the arms and hands): "
                "its timing is kept for the behaviours that refer to it",
                element.span,
            )
        syncs: list[tuple[str, SyncRef]] = []
        for name, value in element.attributes.items():
            sync = canonical_sync(name)
            if sync is not None and (kind not in ("speech", "wait") or sync in ("start", "end")):
                ref = parse_sync_ref(value)
                if isinstance(ref, str):
                    self.warn("PARSING_FAILURE", bid, f"{name}={value!r}: {ref}", element.span)
                else:
                    syncs.append((sync or name, ref))
            elif name not in readable and known is not None:
                self.warn(
                    "ATTRIBUTE_NOT_SUPPORTED",
                    bid,
                    f"<{tag}> attribute {name!r} is not read",
                    element.span,
                )
        mode = element.get("mode")
        if mode is not None and mode.strip().upper() not in _MODES:
            self.warn(
                "ATTRIBUTE_NOT_SUPPORTED",
                bid,
                f"mode {mode!r} is not LEFT_HAND, RIGHT_HAND or BOTH_HANDS: the dominant "
                "hand is used",
                element.span,
            )
            mode = None
        return Behaviour(
            kind,
            bid,
            tag,
            tuple(syncs),
            lexeme=_attribute(element, "lexeme") if kind == "gesture" else None,
            mode=mode.strip().upper() if mode else None,  # type: ignore[arg-type]
            target=_attribute(element, "target") if kind == "pointing" else None,
            speech=self.speech(element, bid) if kind == "speech" else None,
            span=element.span,
        )

    def speech(self, element: Element, bid: str) -> SpeechText:
        text = next((c for c in element.children if c.tag == "text"), None)
        holder = text if text is not None else element
        pieces: list[str] = [holder.text]
        markers: list[str] = []
        for child in holder.children:
            marker_attr = _MARKERS.get(child.tag)
            name = (child.get(marker_attr) or "").strip() if marker_attr else ""
            if marker_attr and name and len(name) <= MAX_ID and name not in markers:
                markers.append(name)
                pieces.append(child.tail)
                continue
            if marker_attr:
                self.warn(
                    "PARSING_FAILURE",
                    bid,
                    f"<{child.tag}> needs a new {marker_attr}: left out",
                    child.span,
                )
            pieces[-1] += " " + _all_text(child) + " " + child.tail
        if sum(len(piece) for piece in pieces) > MAX_SPEECH:
            self.warn(
                "PARSING_FAILURE",
                bid,
                f"a speech holds at most {MAX_SPEECH} characters: it is timed as silence",
                element.span,
            )
            return SpeechText(("",), ())
        return SpeechText(tuple(pieces), tuple(markers))

    def constraint(self, element: Element) -> list[Constraint]:
        out: list[Constraint] = []
        for child in element.children:
            if child.tag not in ("synchronize", "before", "after"):
                self.warn(
                    "BEHAVIOR_TYPE_NOT_SUPPORTED",
                    "",
                    f"<{child.tag}> in a <constraint> is not read",
                    child.span,
                )
                continue
            ref = None
            if child.get("ref") is not None:
                got = parse_sync_ref(child.get("ref") or "")
                if isinstance(got, str):
                    self.warn("PARSING_FAILURE", "", f"<{child.tag}> ref: {got}", child.span)
                    continue
                ref = got
            elif child.tag != "synchronize":
                self.warn("PARSING_FAILURE", "", f"<{child.tag}> needs a ref", child.span)
                continue
            syncs: list[SyncRef] = []
            for sync in child.children:
                got = parse_sync_ref(sync.get("ref") or "") if sync.tag == "sync" else "not <sync>"
                if isinstance(got, str):
                    self.warn(
                        "PARSING_FAILURE", "", f"<{sync.tag}> in <{child.tag}>: {got}", sync.span
                    )
                else:
                    syncs.append(got)
            out.append(Constraint(child.tag, ref, tuple(syncs), child.span))  # type: ignore[arg-type]
        return out


def _flattened(root: Element) -> Iterator[Element]:
    """The block's behaviours and constraints, those inside ``<required>`` included."""
    for element in root.children:
        if element.tag == "required" and element.namespace in NAMESPACES:
            yield from _flattened(element)
        else:
            yield element


def _all_text(element: Element) -> str:
    return " ".join([element.text, *(_all_text(c) + " " + c.tail for c in element.children)])


def _attribute(element: Element, name: str) -> str | None:
    value = (element.get(name) or "").strip()
    return value[:MAX_ID] or None
