"""The compiler's entry point: a checked lexicon and what to perform, to a Score."""

from __future__ import annotations

from dataclasses import dataclass, field

from ..qsl import ast
from ..qsl.diagnostics import Diagnostic, error, point_span
from ..qsl.lexicon import Lexicon, performed
from ..qsl.loading import Loaded
from ..score.model import Estimate, Part, Score, Side, Vec3
from .assemble import Assembler
from .clearance import HandPlan
from .defaults import DEFAULTS, TargetDefaults
from .estimate import estimate
from .models import Geometry, TimingModel
from .plan import MAX_PASSES, Plan, make_plan

#: Plans kept between compiles at most (a lexicon's signs, many times over).
_KNOWN_KEPT = 65536


@dataclass(frozen=True)
class Models:
    """What the compiler works with for one avatar: its geometry and the motion model's
    timing, and what the plans found so far (`clearance.py`), kept between compiles."""

    geometry: Geometry
    timing: TimingModel
    known: dict[HandPlan, Vec3] = field(default_factory=dict)


@dataclass(frozen=True)
class Compiled:
    """A Score, or None when the input has errors, with every diagnostic on the way."""

    score: Score | None
    diagnostics: list[Diagnostic] = field(default_factory=list)


def compile_description(
    desc: ast.Description,
    lexicon: Lexicon,
    geometry: Geometry,
    timing: TimingModel,
    dominant: Side = "right",
    defaults: TargetDefaults = DEFAULTS,
    known: dict[HandPlan, Vec3] | None = None,
) -> Compiled:
    """Compile one checked description (the lexicon resolves its references), planning
    in passes what depends on the expected timeline (`plan.py`)."""
    plan = Plan()
    if known is None:
        known = {}
    elif len(known) > _KNOWN_KEPT:
        known.clear()
    for _ in range(MAX_PASSES):
        tracks = plan.builder(geometry, defaults)
        assembler = Assembler(lexicon, tracks, dominant)
        root = assembler.build(desc)
        nodes = assembler.nodes
        try:
            times = estimate(nodes, root, timing, geometry)
        except ValueError as exc:  # rules and sequences that wait on each other
            return Compiled(None, [*tracks.diagnostics, error(str(exc), desc.span)])
        planned = make_plan(nodes, times, tracks, timing, geometry, known)
        if planned == plan:
            break
        plan = planned
    parts = tuple(
        Part(
            key=n.key,
            level=n.level,
            arm=n.arm,
            start=n.start,
            children=tuple(n.children),
            track=n.track,
            repeat=n.repeat,
            name=n.name,
            estimate=_rounded(times[n.key]),
            origin=n.origin,
        )
        for n in nodes.values()
    )
    return Compiled(Score(root, parts), tracks.diagnostics)


def _rounded(e: Estimate) -> Estimate:
    """Estimates to the millisecond: they are estimates."""
    return Estimate(round(e.start, 3) + 0.0, round(e.duration, 3) + 0.0)


def choose(loaded: Loaded, files: list[str], play: str | None) -> ast.Description | Diagnostic:
    """What to perform: `play` from the lexicon, else what the last file performs."""
    if play is not None:
        found = loaded.lexicon.get(play)
        if found is None:
            where = files[-1] if files else "<command line>"
            return error(f"no description named '{play}'", point_span(where, 1, 1))
        return found
    for name in reversed(files):
        doc = loaded.documents.get(name)
        if doc is not None and (found := performed(doc)) is not None:
            return found
    where = files[-1] if files else "<command line>"
    return error("nothing to perform: the file has no description", point_span(where, 1, 1))


def compile_loaded(
    loaded: Loaded,
    files: list[str],
    play: str | None,
    models: Models,
    dominant: Side = "right",
) -> Compiled:
    """Compile what `files` perform (or `play`), after the QSL checks passed."""
    if not loaded.ok:
        return Compiled(None, list(loaded.diagnostics))
    chosen = choose(loaded, files, play)
    if isinstance(chosen, Diagnostic):
        return Compiled(None, [*loaded.diagnostics, chosen])
    result = compile_description(
        chosen, loaded.lexicon, models.geometry, models.timing, dominant, known=models.known
    )
    return Compiled(result.score, [*loaded.diagnostics, *result.diagnostics])
