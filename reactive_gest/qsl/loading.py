"""Reading QSL sources into one checked lexicon: what ``check`` and later stages use."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from . import ast
from .checks import check_lexicon
from .diagnostics import Diagnostic, error, point_span, render
from .lexicon import Lexicon
from .parser import ParseResult, parse_source
from .sources import SourceText, read_source

QSL_SUFFIX = ".qsl"
#: Gestural SiGML is read wherever QSL is: each sign is one gesture (docs/sigml.md).
SIGML_SUFFIX = ".sigml"
SOURCE_SUFFIXES = (QSL_SUFFIX, SIGML_SUFFIX)


@dataclass
class Loaded:
    """Every source read, the lexicon they form, and all their diagnostics in order."""

    lexicon: Lexicon
    texts: dict[str, str] = field(default_factory=dict)
    diagnostics: list[Diagnostic] = field(default_factory=list)
    documents: dict[str, ast.Document] = field(default_factory=dict)

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.is_error]

    @property
    def ok(self) -> bool:
        return not self.errors

    def render(self, diagnostic: Diagnostic) -> str:
        return render(diagnostic, self.texts.get(diagnostic.span.source))


def lexicon_files(folder: str | Path) -> list[Path]:
    """The QSL and SiGML files of a lexicon folder, sub-folders included, in a stable order."""
    found = (p for p in Path(folder).rglob("*") if p.suffix in SOURCE_SUFFIXES)
    return sorted(p for p in found if p.is_file())


def parse_any(text: str, source: str) -> ParseResult:
    """QSL, or SiGML by its file name's suffix, to a document and its diagnostics."""
    if not source.endswith(SIGML_SUFFIX):
        return parse_source(text, source)
    from ..sigml.importing import sigml_document  # SiGML's reader only when one is read

    read = sigml_document(text, source)
    return ParseResult(read.document, tuple(read.diagnostics))


def load_texts(
    sources: Iterable[SourceText], parse: Callable[[str, str], ParseResult] = parse_any
) -> Loaded:
    """Parse and check sources that are already in memory (``parse`` picks the reader:
    the benchmark passes the lark route alone to compare)."""
    loaded = Loaded(Lexicon())
    documents = []
    for src in sources:
        loaded.diagnostics += src.diagnostics
        if src.text is None:
            continue
        loaded.texts[src.name] = src.text
        result = parse(src.text, src.name)
        loaded.diagnostics += result.diagnostics
        if result.document is not None:
            documents.append(result.document)
            loaded.documents[src.name] = result.document
    loaded.lexicon, duplicates = Lexicon.build(documents)
    semantic = duplicates + check_lexicon(loaded.lexicon)
    loaded.diagnostics += semantic
    order = {name: i for i, name in enumerate(loaded.texts)}
    loaded.diagnostics.sort(key=lambda d: (order.get(d.span.source, -1), d.span.start))
    return loaded


def _lexicon_folder(name: str | Path) -> str | Path:
    if Path(name).is_dir():
        return name
    from ..dictionaries import dictionary_folder

    return dictionary_folder(str(name)) or name


def load_files(files: Sequence[str | Path], lexicon_dirs: Sequence[str | Path] = ()) -> Loaded:
    """Read the lexicon folders, then the files; a file given twice is read once.

    A lexicon that is no folder may name a dictionary that ships with the engine
    (``ngt``)."""
    lexicon_dirs = [_lexicon_folder(d) for d in lexicon_dirs]
    missing = [
        SourceText(str(d), None, (_no_lexicon(d),)) for d in lexicon_dirs if not Path(d).is_dir()
    ]
    paths: list[Path] = [p for d in lexicon_dirs for p in lexicon_files(d)]
    paths += [Path(f) for f in files]
    seen: set[Path] = set()
    unique = []
    for p in paths:
        key = p.resolve()
        if key not in seen:
            seen.add(key)
            unique.append(p)
    return load_texts([*missing, *(read_source(p) for p in unique)])


def _no_lexicon(name: str | Path) -> Diagnostic:
    from ..dictionaries import DICTIONARIES

    hint = f"give a folder, or the name of a dictionary that ships: {', '.join(DICTIONARIES)}"
    return error("no such lexicon folder", point_span(str(name), 1, 1), hint=hint)
