"""Small helpers for QSL tests: parse-and-check a text, list its messages."""

from __future__ import annotations

from reactive_gest.qsl.loading import Loaded, load_texts
from reactive_gest.qsl.sources import SourceText


def load(*texts: str) -> Loaded:
    return load_texts(SourceText(f"t{i}.qsl", t) for i, t in enumerate(texts))


def messages(*texts: str, severity: str = "error") -> list[str]:
    """``line:col: message`` of every diagnostic of one severity."""
    loaded = load(*texts)
    return [
        f"{d.span.start.line}:{d.span.start.column}: {d.message}"
        + (f" [{d.hint}]" if d.hint else "")
        for d in loaded.diagnostics
        if d.severity == severity
    ]


def seq(*items: str, header: str = "") -> str:
    body = "\n".join(f"  {i}" for i in items)
    return f"begin seq-gestem {header}\n{body}\nend seq-gestem\n"
