"""What every command that performs needs: files in, a checked Score out.

The input is QSL (compiled against the avatar) or one quantitative `.score` file (read
as it is); either way the Score is validated before anything plays it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

from ..avatar import Avatar, Side, load_avatar
from ..qsl.diagnostics import Diagnostic, error, point_span, render
from ..qsl.loading import Loaded, load_files, load_texts
from ..qsl.sources import SourceText
from ..score.loading import read_score_file
from ..score.model import Score
from ..score.validate import validate_score
from .avatar_geometry import AvatarGeometry
from .compile import Models, compile_loaded
from .sms_timing import SmsTiming

SCORE_SUFFIX = ".score"


@dataclass
class Prepared:
    """A Score ready to play, or None, with the diagnostics and the texts they point in."""

    score: Score | None
    avatar: Avatar
    diagnostics: list[Diagnostic] = field(default_factory=list)
    texts: dict[str, str] = field(default_factory=dict)

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.is_error]

    def render(self, diagnostic: Diagnostic) -> str:
        return render(diagnostic, self.texts.get(diagnostic.span.source))


@cache
def planning_models(avatar: Avatar, tempo: float = 1.0) -> Models:
    """The compiler's models of one avatar (at a tempo of the motion model), kept for
    every compile against it: their caches (the sign space's places, the arm's plans, the
    hands kept out of the body) then serve a service's every perform, not only one."""
    return Models(AvatarGeometry(avatar), SmsTiming(avatar, tempo=tempo))


def prepare(
    files: Sequence[str],
    lexicon_dirs: Sequence[str] = (),
    play: str | None = None,
    height: float = 1.75,
    dominant: Side = "right",
) -> Prepared:
    """The Score that `files` perform (or `play` names), for an avatar of this build."""
    avatar = load_avatar(height, dominant)
    scores = [f for f in files if Path(f).suffix == SCORE_SUFFIX]
    if scores:
        return _from_score_file(files, scores, lexicon_dirs, play, avatar)
    loaded = load_files(list(files), list(lexicon_dirs))
    models = planning_models(avatar)
    compiled = compile_loaded(loaded, list(files), play, models, dominant)
    return _checked(Prepared(compiled.score, avatar, compiled.diagnostics, dict(loaded.texts)))


def prepare_text(
    text: str | None,
    lexicon: Mapping[str, str],
    avatar: Avatar,
    play: str | None = None,
    name: str = "<perform>",
) -> Prepared:
    """`prepare` for text received over the wire: ``lexicon`` maps names to loaded texts;
    ``text`` (called ``name`` in diagnostics) is performed, or the lexicon's ``play``."""
    sources = [SourceText(n, t) for n, t in lexicon.items()]
    files = []
    if text is not None:
        sources.append(SourceText(name, text))
        files.append(name)
    return prepare_loaded(load_texts(sources), files, play, avatar)


def prepare_loaded(
    loaded: Loaded, files: list[str], play: str | None, avatar: Avatar, tempo: float = 1.0
) -> Prepared:
    """The checked Score of an already loaded lexicon: what ``files`` perform, or ``play``
    (only that description is compiled), timed at ``tempo``."""
    models = planning_models(avatar, tempo)
    compiled = compile_loaded(loaded, files, play, models, avatar.dominant)
    return _checked(Prepared(compiled.score, avatar, compiled.diagnostics, dict(loaded.texts)))


def _checked(prepared: Prepared) -> Prepared:
    if prepared.score is not None:
        problems = validate_score(prepared.score)
        prepared.diagnostics += problems
        if any(d.is_error for d in problems):
            prepared.score = None
    return prepared


def _from_score_file(
    files: Sequence[str],
    scores: list[str],
    lexicon_dirs: Sequence[str],
    play: str | None,
    avatar: Avatar,
) -> Prepared:
    where = point_span(scores[0], 1, 1)
    if len(files) != 1 or lexicon_dirs or play is not None:
        message = "a .score file is performed alone (no other files, --lexicon or --play)"
        return Prepared(None, avatar, [error(message, where)])
    src, parsed = read_score_file(scores[0])
    texts = {src.name: src.text} if src.text is not None else {}
    score = parsed.score if parsed.ok else None
    return Prepared(score, avatar, list(parsed.diagnostics), texts)
