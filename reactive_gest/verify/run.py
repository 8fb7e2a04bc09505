"""`verify`: perform descriptions and check the motion against what their QSL says.

Which descriptions: the one `--play` names, else every description at the top of the
given files that no other description of those files names (a dictionary's signs, an
example's gestures; the seq-gestems a gesture is made of are checked inside it).
Each is compiled and performed as `simulate` does, under the virtual clock, then checked
(`targets.py`, `motion_checks.py`).
"""

from __future__ import annotations

import asyncio
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from ..avatar import Avatar, Side, load_avatar
from ..compiler.compile import compile_description
from ..compiler.pipeline import planning_models
from ..qsl import ast
from ..qsl.diagnostics import Diagnostic
from ..qsl.loading import Loaded, load_files
from ..score.validate import validate_score
from .checks import Check, Verified
from .motion_checks import body_check, profile_checks, synchro_checks
from .performance import ItemAt, Performance, items_by_place, walk
from .targets import TargetChecks


@dataclass
class Verification:
    """The verified descriptions, and the diagnostics of reading the files."""

    results: list[Verified] = field(default_factory=list)
    diagnostics: list[Diagnostic] = field(default_factory=list)
    texts: dict[str, str] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return bool(self.results) and all(r.ok for r in self.results)


def chosen(loaded: Loaded, files: Sequence[str], play: str | None) -> list[ast.Description]:
    """The descriptions to verify (module docstring)."""
    if play is not None:
        found = loaded.lexicon.get(play)
        return [] if found is None else [found]
    resolved = {str(Path(name).resolve()): doc for name, doc in loaded.documents.items()}
    documents = []
    for f in files:  # a file that is also in a lexicon folder is keyed by its full path
        doc = loaded.documents.get(f) or resolved.get(str(Path(f).resolve()))
        if doc is not None:
            documents.append(doc)
    named = {n.id for n in walk(tuple(documents)) if isinstance(n, ast.Reference)}
    return [d for doc in documents for d in doc.descriptions if d.id is None or d.id not in named]


def verify_description(
    desc: ast.Description,
    loaded: Loaded,
    avatar: Avatar,
    rate: float = 100.0,
    items: dict[ItemAt, ast.Item] | None = None,
) -> Verified:
    """Perform one description and check it (`items`: `items_by_place` of the loaded
    documents, when the caller has it for several descriptions)."""
    from ..modules.assembly import simulate

    name = desc.id or "performance"
    models = planning_models(avatar)  # the plans of the descriptions verified before
    compiled = compile_description(
        desc, loaded.lexicon, models.geometry, models.timing, avatar.dominant, known=models.known
    )
    problems = [] if compiled.score is None else validate_score(compiled.score)
    errors = [d for d in [*compiled.diagnostics, *problems] if d.is_error]
    if compiled.score is None or errors:
        return Verified(name, (), errors[0].message if errors else "not compiled")
    far = {
        f"{d.span.source}:{d.span.start.line}:{d.span.start.column}"
        for d in compiled.diagnostics
        if "out of reach" in d.message
    }
    motion = asyncio.run(simulate(compiled.score, avatar, rate))
    if items is None:
        items = items_by_place(tuple(loaded.documents.values()))
    return Verified(name, tuple(checks_of(Performance(motion, compiled.score, items), avatar, far)))


def checks_of(performance: Performance, avatar: Avatar, out_of_reach: set[str]) -> list[Check]:
    """Every check of one performance (`out_of_reach`: the places the compiler warned
    about, as ``source:line:column``)."""
    checks: list[Check] = list(TargetChecks(performance, avatar, out_of_reach).all())
    checks += synchro_checks(performance)
    checks.append(body_check(performance, avatar))
    checks += profile_checks(performance)
    return checks


def verify_files(
    files: Sequence[str],
    lexicon_dirs: Sequence[str] = (),
    play: str | None = None,
    height: float = 1.75,
    dominant: Side = "right",
    rate: float = 100.0,
) -> Verification:
    """Read the files and verify what they hold (or `play`)."""
    loaded = load_files(list(files), list(lexicon_dirs))
    out = Verification(diagnostics=list(loaded.diagnostics), texts=dict(loaded.texts))
    if not loaded.ok:
        return out
    avatar = load_avatar(height, dominant)
    items = items_by_place(tuple(loaded.documents.values()))  # once for every description
    for desc in chosen(loaded, files, play):
        out.results.append(verify_description(desc, loaded, avatar, rate, items))
    return out
