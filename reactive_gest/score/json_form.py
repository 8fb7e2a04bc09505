"""The Score as JSON, for other programs: the same content as the .score text.

``score_to_json`` writes every field; ``score_from_json`` takes the fields it may default
as optional, refuses unknown ones, and names the JSON path of each problem
(``$.parts[3].track.targets[0].accuracy: ...``). The schema is
protocols/score.schema.json. Floats survive exactly (JSON numbers are written with the
shortest repr by Python's json module).
"""

from __future__ import annotations

from typing import Any, Final

from . import model as m
from .json_decode import Problems, decode_score
from .locate import JsonLocator
from .validate import validate_score

FORMAT: Final = "reactive-gest/score"
VERSION: Final = 1


class ScoreJsonError(ValueError):
    """A JSON score that cannot be read; ``problems`` holds (JSON path, message) pairs."""

    def __init__(self, problems: Problems) -> None:
        self.problems = tuple(problems)
        shown = [f"{path}: {message}" for path, message in self.problems[:20]]
        if len(self.problems) > 20:
            shown.append(f"... and {len(self.problems) - 20} more")
        super().__init__("\n".join(shown))


def score_to_json(score: m.Score) -> dict[str, Any]:
    return {
        "format": FORMAT,
        "version": VERSION,
        "root": score.root,
        "parts": [_part(p) for p in score.parts],
    }


def score_from_json(obj: Any, validate: bool = True) -> m.Score:
    """The Score that ``obj`` (parsed JSON) describes; raises :class:`ScoreJsonError`."""
    score, problems = decode_score(obj, FORMAT, VERSION)
    if score is None or problems:
        raise ScoreJsonError(problems)
    if validate:
        found = [d for d in validate_score(score, JsonLocator()) if d.is_error]
        if found:
            raise ScoreJsonError([(d.span.source, d.message) for d in found])
    return score


def _origin(origin: m.Origin | None) -> dict[str, Any] | None:
    if origin is None:
        return None
    return {"path": origin.path, "line": origin.line, "column": origin.column}


def _trigger(trigger: m.Trigger) -> dict[str, Any]:
    if isinstance(trigger, m.AfterEnd):
        return {"type": "after-end", "ref": trigger.ref}
    if isinstance(trigger, m.AfterStart):
        return {"type": "after-start", "ref": trigger.ref, "delay": trigger.delay}
    if isinstance(trigger, m.AtProgress):
        return {"type": "at-progress", "ref": trigger.ref, "fraction": trigger.fraction}
    if isinstance(trigger, m.AtTime):
        return {"type": "at", "seconds": trigger.seconds}
    return {"type": "with-parent"}


def _target(target: m.Target) -> dict[str, Any]:
    out: dict[str, Any]
    if isinstance(target, m.SpatialTarget):
        out = {"type": "spatial", "position": list(target.position)}
    elif isinstance(target, m.OrientationTarget):
        out = {
            "type": "orientation",
            "palm": list(target.palm),
            "metacarpus": list(target.metacarpus),
            "frame": target.frame,
        }
    else:
        out = {"type": "configuration", "angles": list(target.angles)}
    out.update(accuracy=target.accuracy, window=target.window, origin=_origin(target.origin))
    return out


def _part(part: m.Part) -> dict[str, Any]:
    track = None
    if part.track is not None:
        track = {
            "chain": part.track.chain,
            "coarticulated": part.track.coarticulated,
            "targets": [_target(t) for t in part.track.targets],
        }
    return {
        "key": part.key,
        "level": part.level,
        "arm": part.arm,
        "name": part.name,
        "start": _trigger(part.start),
        "repeat": part.repeat,
        "estimate": {"start": part.estimate.start, "duration": part.estimate.duration},
        "origin": _origin(part.origin),
        "children": list(part.children),
        "track": track,
    }
