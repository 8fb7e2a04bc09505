"""SiGML files as QSL: a document for the checks and the compiler, canonical files and a
report for `reactive-gest import` (docs/sigml.md).

A sign's id is its gloss made an id and a file name: every run of characters other than
letters, digits, ``_``, ``-`` and ``.`` becomes one ``_`` (``HOND(DIER)`` is
``HOND_DIER``); an empty result is ``sign``. When several signs get one id, the first in
the order read keeps it and the next ones take ``-2``, ``-3``...
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from ..qsl import ast
from ..qsl.diagnostics import Diagnostic, error, point_span
from ..qsl.formatter import format_document
from .mapping import Imported, SignMapper
from .reader import SIGML_SUFFIX, SigmlRead, parse_sigml, read_sigml

_NOT_ID = re.compile(r"[^\w.\-]+")


def gloss_id(gloss: str | None) -> str:
    """A gloss as an id that is also a file name (see the module's docstring)."""
    text = _NOT_ID.sub("_", gloss or "").strip("_.")
    return text or "sign"


@dataclass(frozen=True)
class ImportedSign:
    """One sign of one file: its id, QSL text (None when refused) and how it went."""

    file: str
    gloss: str | None
    id: str
    imported: Imported
    qsl: str | None


@dataclass
class SigmlDocument:
    """A SiGML text as a QSL document: one gesture per sign (the last is performed)."""

    document: ast.Document | None
    signs: list[ImportedSign] = field(default_factory=list)
    diagnostics: list[Diagnostic] = field(default_factory=list)


def import_read(read: SigmlRead, name: str, taken: dict[str, int] | None = None) -> SigmlDocument:
    """The signs of one read file as QSL; ``taken`` counts ids across files."""
    out = SigmlDocument(None, diagnostics=list(read.diagnostics))
    if read.document is None:
        return out
    out.diagnostics += read.document.diagnostics
    used = {} if taken is None else taken
    gestures: list[ast.Description] = []
    for sign in read.document.signs:
        base = gloss_id(sign.gloss)
        used[base] = used.get(base, 0) + 1
        sign_id = base if used[base] == 1 else f"{base}-{used[base]}"
        imported = SignMapper(sign, sign_id).run()
        text = None
        if imported.gesture is not None:
            gestures.append(imported.gesture)
            text = qsl_text(imported, name, sign.gloss)
        out.signs.append(ImportedSign(name, sign.gloss, sign_id, imported, text))
        out.diagnostics += imported.diagnostics
    if gestures:
        out.document = ast.Document(tuple(gestures), name)
    elif not out.diagnostics or not any(d.is_error for d in out.diagnostics):
        out.diagnostics.append(
            error("no sign of the file can be performed", point_span(name, 1, 1))
        )
    return out


def sigml_document(text: str, name: str) -> SigmlDocument:
    """A SiGML text already in memory (what ``check`` and the live ``load`` read)."""
    return import_read(parse_sigml(text, name), name)


def qsl_text(imported: Imported, source: str, gloss: str | None) -> str:
    """The canonical QSL file of one sign, headed by where it came from."""
    assert imported.gesture is not None
    head = [f"# Imported from {Path(source).name}, gloss {gloss or '(none)'}."]
    if imported.mouthing:
        head.append(f"# Mouthing: {' '.join(imported.mouthing)}")
    body = format_document(ast.Document((imported.gesture,), source))
    return "\n".join(head) + "\n" + body


# ---- `reactive-gest import` -----------------------------------------------------------


def sigml_files(paths: Iterable[str | Path]) -> list[Path]:
    """The SiGML files named, folders searched (sub-folders included), in a stable order."""
    out: list[Path] = []
    for p in map(Path, paths):
        if p.is_dir():
            out += sorted(q for q in p.rglob(f"*{SIGML_SUFFIX}") if q.is_file())
        else:
            out.append(p)
    return out


@dataclass
class Report:
    """What an import read, wrote and lost; the JSON form is docs/sigml.md's."""

    signs: list[dict[str, object]] = field(default_factory=list)
    files_failed: list[dict[str, object]] = field(default_factory=list)

    def add(self, sign: ImportedSign, written: str | None) -> None:
        self.signs.append(
            {
                "file": sign.file,
                "gloss": sign.gloss,
                "id": sign.id,
                "qsl": written,
                "status": sign.imported.status,
                "warnings": [f"{d.span}: {d.message}" for d in sign.imported.diagnostics],
                "features": sorted(sign.imported.features),
            }
        )

    def as_json(self) -> dict[str, object]:
        statuses = [s["status"] for s in self.signs]
        features: dict[str, int] = {}
        for s in self.signs:
            for f in s["features"]:  # type: ignore[attr-defined]
                features[f] = features.get(f, 0) + 1
        refused_files = len(self.files_failed)
        return {
            "read": len(self.signs) + refused_files,
            "imported": statuses.count("exact") + statuses.count("approximated"),
            "exact": statuses.count("exact"),
            "approximated": statuses.count("approximated"),
            "refused": statuses.count("refused") + refused_files,
            "features": dict(sorted(features.items(), key=lambda kv: (-kv[1], kv[0]))),
            "signs": [{k: v for k, v in s.items() if k != "features"} for s in self.signs],
            "failed_files": self.files_failed,
        }


def import_files(
    paths: Sequence[str | Path], out_dir: Path
) -> tuple[Report, list[Diagnostic], dict[str, str]]:
    """Import every sign of ``paths`` into ``out_dir`` (one canonical QSL file per sign).

    Returns the report, every diagnostic, and the texts read (for messages).
    """
    out_dir.mkdir(parents=True, exist_ok=True)
    report = Report()
    diagnostics: list[Diagnostic] = []
    texts: dict[str, str] = {}
    taken: dict[str, int] = {}
    for path in sigml_files(paths):
        name = str(path)
        read = read_sigml(path)
        if read.text is not None:
            texts[name] = read.text
        result = import_read(read, name, taken)
        diagnostics += result.diagnostics
        if read.document is None:
            message = "; ".join(d.message for d in read.diagnostics) or "unreadable"
            report.files_failed.append({"file": name, "error": message})
            continue
        for sign in result.signs:
            written = None
            if sign.qsl is not None:
                target = out_dir / f"{sign.id}.qsl"
                target.write_text(sign.qsl, encoding="utf-8")
                written = target.name
            report.add(sign, written)
    return report, diagnostics, texts


def write_report(report: Report, path: Path) -> None:
    path.write_text(json.dumps(report.as_json(), indent=2, ensure_ascii=False) + "\n")
