"""A BML block to a Score: each behaviour compiled and measured, the block's timing
solved, and the gestures placed on the block's clock (docs/bml.md).

The Score's root is the block; each gesture is a phrase started at its scheduled start,
holding the compiled description (its stroke part started at its scheduled strokeStart,
`phases.py`) and, where the arm has time to go back before its next gesture, a
retraction started at its scheduled relax. Speech and wait have no motion: their sync
points come from the block's clock. When no gesture ends the block, a timer part (the
rest hand shape, already held) ends it at its scheduled end.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from itertools import pairwise

from ..avatar import Avatar, Side
from ..compiler.compile import Compiled, compile_loaded
from ..compiler.compile import Models as CompilerModels
from ..compiler.rest import rest_tracks, vec3
from ..motion import MotionEvent
from ..qsl.lexicon import Lexicon
from ..qsl.loading import Loaded, load_texts
from ..qsl.mirror import mirrored
from ..qsl.sources import SourceText
from ..qsl.vocabulary import BODY_LOCATIONS, DISTANCES
from ..score.model import (
    AfterEnd,
    AfterStart,
    AtProgress,
    AtTime,
    Estimate,
    Part,
    Score,
    SpatialTarget,
    Track,
    Trigger,
    Vec3,
    WithParent,
)
from .model import GESTURE_SYNCS, Behaviour, Block, BmlWarning
from .phases import GesturePhases, Models, SyncEvent, chains_of, measured, phases_of
from .schedule import Gap, Schedule, Shape, Timed, solve
from .speech import SpokenSpeech, Timing, speak

#: Plays a Score alone from rest, on the virtual clock: the events of the performance.
Perform = Callable[[Score], list[MotionEvent]]

#: A behaviour this realizer keeps only for its timing (not performed, or not found):
#: its sync points one second long in all, each gap free to stretch or shrink.
PLACEHOLDER = Shape(GESTURE_SYNCS, tuple(Gap.hold(n) for n in (0.2, 0.0, 0.2, 0.2, 0.0, 0.4)))
WAIT = Shape(("start", "end"), (Gap.hold(),))
#: The shape that points with the index finger, for a <pointing> behaviour.
POINTING_HAND = "configuration(fist, f-spread(index))"
#: Gestures (and pointings) one block performs at most: each may cost a compile and a
#: measurement.
MAX_GESTURES = 100
#: Compiled lexemes kept by a realizer at most.
KEPT_COMPILES = 4096
#: Ticks between two parts on one chain that the clock cannot tell apart (s).
TICK = 0.01
#: A pre-stroke hold shorter than this (s) is no hold: the stroke follows the preparation.
HOLD = 2 * TICK


@dataclass(frozen=True)
class PlacedSpeech:
    """A speech at its scheduled start (s from the block's start)."""

    id: str
    start: float
    spoken: SpokenSpeech


@dataclass
class Realized:
    """A block ready to play: its Score, every performed behaviour's predicted sync point
    times (s from the block's start) and what marks each when it happens (None: the
    block's clock), the speeches, and the warnings."""

    block: Block
    score: Score
    times: dict[str, dict[str, float]]
    events: dict[str, dict[str, SyncEvent | None]]
    kinds: dict[str, str]
    speeches: list[PlacedSpeech] = field(default_factory=list)
    warnings: list[BmlWarning] = field(default_factory=list)
    speech_timing: Timing | None = None
    #: every behaviour's times, those kept only for their timing included
    scheduled: dict[str, dict[str, float]] = field(default_factory=dict)

    @property
    def duration(self) -> float:
        ends = [max(t.values()) for t in self.times.values() if t]
        return max(ends, default=0.0)


@dataclass(frozen=True)
class _Gesture:
    phases: tuple[GesturePhases, ...]
    sides: tuple[Side, ...]
    #: the preparation when the arm comes from the previous gesture (not from rest)
    preparation: float | None = None
    #: the description as compiled for each arm it is performed on, and what names it
    #: (for measuring)
    alone: dict[Side, Score] = field(default_factory=dict)
    key: tuple[str, Side, str] = ("", "right", "")

    @property
    def main(self) -> GesturePhases:
        return self.phases[0]

    def shape(self) -> Shape:
        p = self.main
        back = max((r for ph in self.phases for r in ph.retraction.values()), default=0.0)
        return Shape(
            GESTURE_SYNCS,
            (
                Gap.fixed(p.preparation if self.preparation is None else self.preparation),
                Gap.hold(),
                Gap.fixed(p.to_stroke),
                Gap.fixed(max(0.0, p.stroke - p.to_stroke)),
                Gap.hold(),
                Gap.fixed(back),
            ),
        )


class Realizer:
    """Realizes blocks for one avatar against one lexicon (QSL descriptions by id)."""

    def __init__(
        self,
        avatar: Avatar,
        lexicon: Loaded,
        compiler: CompilerModels,
        synthesise: bool = True,
        perform: Perform | None = None,
    ) -> None:
        """``perform`` plays a Score alone from rest and gives its events: each gesture's
        phases are then measured on the motion (once per description and arm), not only
        estimated."""
        self.avatar = avatar
        self.perform = perform
        self._measured: dict[tuple[str, Side, str], GesturePhases] = {}
        self._compiles: dict[tuple[str, Side, bool], Compiled] = {}
        #: named places in the scene (m, the avatar's frame) that pointing may aim at
        self.scene: dict[str, Vec3] = {}
        rest = avatar.frame_positions(avatar.rest_q)
        self.shoulders: dict[Side, Vec3] = {
            side: vec3(rest[avatar.frame_index(f"{side}_shoulder")]) for side in ("left", "right")
        }
        self._pairs: dict[tuple[tuple[str, Side, str], tuple[str, Side, str]], float] = {}
        self.lexicon = lexicon
        self.compiler = compiler
        self.synthesise = synthesise
        self.rest = rest_tracks(avatar)
        self.models = Models(compiler.timing, compiler.geometry, self.rest)
        self._ids = {i.casefold(): i for i in lexicon.lexicon.entries}
        self._mirror: Loaded | None = None

    def realize(self, block: Block) -> Realized:
        warnings = list(block.warnings)
        gestures: dict[str, _Gesture] = {}
        speeches: dict[str, SpokenSpeech] = {}
        timed: list[Timed] = []
        kinds: dict[str, str] = {}
        for b in block.behaviours:
            shape: Shape = PLACEHOLDER
            if b.kind in ("gesture", "pointing") and len(gestures) >= MAX_GESTURES:
                message = f"a block performs {MAX_GESTURES} gestures at most: not performed"
                warnings.append(BmlWarning("CANNOT_REALIZE", f"{block.id}:{b.id}", message, b.span))
            elif b.kind in ("gesture", "pointing"):
                gesture = self._gesture(block.id, b, warnings)
                if gesture is not None:
                    gestures[b.id] = gesture
                    shape = gesture.shape()
                    kinds[b.id] = b.kind
            elif b.kind == "speech" and b.speech is not None:
                spoken = speak(b.speech, self.synthesise)
                speeches[b.id] = spoken
                points = ("start", *b.speech.markers, "end")
                offsets = [0.0, *(spoken.markers[m] for m in b.speech.markers), spoken.duration]
                gaps = tuple(Gap.fixed(max(0.0, b - a)) for a, b in pairwise(offsets))
                shape = Shape(points, gaps)
                kinds[b.id] = "speech"
            elif b.kind == "wait":
                shape = WAIT
                kinds[b.id] = "wait"
            timed.append(Timed(b.id, shape, b.syncs))
        schedule, retracting, turns = self._timing(block, timed, gestures)
        warnings += schedule.warnings + turns
        times = {bid: schedule.times[bid] for bid in kinds}
        score, events = self._score(block, gestures, times, retracting)
        for bid, kind in kinds.items():
            if kind in ("speech", "wait"):
                events[bid] = dict.fromkeys(times[bid])
        placed = [PlacedSpeech(bid, times[bid]["start"], s) for bid, s in speeches.items()]
        timing = next((s.timing for s in speeches.values()), None)
        return Realized(
            block, score, times, events, kinds, placed, warnings, timing, schedule.times
        )

    def _timing(
        self, block: Block, timed: list[Timed], gestures: dict[str, _Gesture]
    ) -> tuple[Schedule, dict[str, bool], list[BmlWarning]]:
        """The block's schedule, whether each gesture retracts, and the arms' warnings.
        Solved from the gestures performed alone; again with each preparation from where
        the arm's previous gesture leaves the hand; and once more from rest for those whose
        previous gesture has time to retract after all."""
        schedule = solve(block.id, timed, block.constraints)
        turns: list[BmlWarning] = []
        retracting = _arm_turns(block.id, gestures, schedule, turns)
        following = _following(gestures, schedule)
        for _ in range(2):  # a third pass would only repeat the second
            changed = False
            for bid, before in following.items():
                prep = (
                    None
                    if retracting[before]
                    else self._preparation_after(gestures[before], gestures[bid])
                )
                if gestures[bid].preparation != prep:
                    gestures[bid] = replace(gestures[bid], preparation=prep)
                    changed = True
            if not changed:
                break
            timed = [
                replace(t, shape=gestures[t.id].shape()) if t.id in gestures else t for t in timed
            ]
            schedule = solve(block.id, timed, block.constraints)
            turns = []
            retracting = _arm_turns(block.id, gestures, schedule, turns)
            following = _following(gestures, schedule)
        return schedule, retracting, turns

    # ---- one gesture ----------------------------------------------------------------

    def _gesture(self, block_id: str, b: Behaviour, warnings: list[BmlWarning]) -> _Gesture | None:
        about = f"{block_id}:{b.id}"
        if b.kind == "pointing":
            loaded, name = self._pointing(b, about, warnings)
            if loaded is None:
                return None
        else:
            found = self._ids.get((b.lexeme or "").casefold())
            if found is None:
                what = f"lexeme {b.lexeme!r}" if b.lexeme else "a gesture without a lexeme"
                warnings.append(
                    BmlWarning(
                        "CANNOT_REALIZE",
                        about,
                        f"{what} is not in the lexicon: not performed",
                        b.span,
                    )
                )
                return None
            loaded, name = self.lexicon, found
        sides = _sides(b.mode, self.avatar.dominant)
        # what its measurements are kept under: a place in the scene may move
        what = f"{name} at {self.scene[b.target]}" if b.target in self.scene else name
        copies: list[GesturePhases] = []
        lone: dict[Side, Score] = {}
        for i, side in enumerate(sides):
            # lexemes are written for the right hand: the left performs their mirror image
            mirror = side == "left" and b.kind == "gesture"
            source = self._mirrored() if mirror else loaded
            compiled = self._compiled(source, name, side, mirror)
            if b.kind == "pointing" and b.target in self.scene and compiled.score is not None:
                aimed = self._aimed(compiled.score, side, self.scene[b.target])
                compiled = replace(compiled, score=aimed)
            if compiled.score is not None:
                lone[side] = compiled.score
            if compiled.score is None:
                first = next((d for d in compiled.diagnostics if d.is_error), None)
                why = first.message if first is not None else "it does not compile"
                warnings.append(BmlWarning("CANNOT_REALIZE", about, f"{name!r}: {why}", b.span))
                return None
            prefix = f"{about}/" if i == 0 else f"{about}/{side}/"
            score = _prefixed(compiled.score, prefix)
            if i > 0 and chains_of(score.parts) & chains_of(copies[0].parts):
                break  # a two-handed description moves both arms already
            phases = phases_of(score, self.models)
            if self.perform is not None:
                took = self._measure(compiled.score, (what, side, b.kind))
                phases = replace(
                    phases,
                    preparation=took.preparation,
                    to_stroke=took.to_stroke,
                    stroke=took.stroke,
                    retraction=took.retraction,
                )
            copies.append(phases)
        return _Gesture(tuple(copies), sides[: len(copies)], None, lone, (what, sides[0], b.kind))

    def _aimed(self, score: Score, side: Side, target: Vec3) -> Score:
        """A pointing at a place in the scene: the hand goes out from the shoulder towards
        it, as far as the sign space's distal distance (where `point(forward, distal)`
        puts it)."""
        shoulder = self.shoulders[side]
        parts = []
        for part in score.parts:
            track = part.track
            if track is not None and track.chain.endswith("-arm"):
                aimed = []
                for t in track.targets:
                    if isinstance(t, SpatialTarget):
                        reach = math.dist(t.position, shoulder)
                        way = [a - b for a, b in zip(target, shoulder, strict=True)]
                        norm = math.hypot(*way) or 1.0
                        at = tuple(s + w / norm * reach for s, w in zip(shoulder, way, strict=True))
                        t = replace(t, position=(at[0], at[1], at[2]))
                    aimed.append(t)
                part = replace(part, track=replace(track, targets=tuple(aimed)))
            parts.append(part)
        return Score(score.root, tuple(parts))

    def _compiled(self, loaded: Loaded, name: str, side: Side, mirror: bool) -> Compiled:
        """A description compiled for an arm (a lexeme's kept: the lexicon does not change
        under a realizer; a pointing's text is new each time)."""
        if loaded is not self.lexicon and not mirror:
            return compile_loaded(loaded, [], name, self.compiler, side)
        key = (name, side, mirror)
        known = self._compiles.get(key)
        if known is None:
            known = compile_loaded(loaded, [], name, self.compiler, side)
            if len(self._compiles) >= KEPT_COMPILES:
                self._compiles.clear()
            self._compiles[key] = known
        return known

    def _measure(self, score: Score, key: tuple[str, Side, str]) -> GesturePhases:
        """A description's phases as performing it alone took them (kept)."""
        known = self._measured.get(key)
        if known is None:
            assert self.perform is not None
            phases = phases_of(score, self.models)
            estimate = Estimate(0.0, 0.0)
            back = [
                part
                for arm in sorted(phases.retraction)
                for part in self._retraction(
                    f"retraction/{arm}", arm, AfterEnd(phases.root), estimate
                )
            ]
            heads = tuple(p.key for p in back if p.level == "elementary-gesture")
            root = next(p for p in phases.parts if p.key == phases.root)
            top = Part("alone", "phrase", root.arm, children=(phases.root, *heads))
            alone = Score(top.key, (top, *phases.parts, *back))
            known = measured(phases, self.perform(alone), top.key)
            self._measured[key] = known
        return known

    def _preparation_after(self, before: _Gesture, gesture: _Gesture) -> float:
        """A gesture's preparation when it starts where the arm's previous gesture left
        the hand: measured by performing the two in a row (kept), else estimated."""
        side = gesture.sides[0]
        # the previous gesture's copy on this arm (a two-handed description has one)
        copy = before.sides.index(side) if side in before.sides else 0
        earlier = before.alone.get(side) or next(iter(before.alone.values()), None)
        later = gesture.alone.get(side)
        if self.perform is None or earlier is None or later is None:
            final = before.phases[copy].final
            return gesture.main.preparation_from(final, self.compiler.timing)
        key = ((before.key[0], side, before.key[2]), gesture.key)
        known = self._pairs.get(key)
        if known is None:
            first = _prefixed(earlier, "a/")
            second = _prefixed(later, "b/")
            then = phases_of(second, self.models)
            parts = [
                replace(p, start=AfterEnd(first.root)) if p.key == second.root else p
                for p in second.parts
            ]
            top = Part("pair", "phrase", gesture.sides[0], children=(first.root, second.root))
            events = self.perform(Score(top.key, (top, *first.parts, *parts)))
            start = next(
                (e.t for e in events if e.kind == "started" and e.key == second.root), None
            )
            mark = then.events["ready"]
            ready = next(
                (
                    e.t
                    for e in events
                    if (e.kind, e.key) == (mark.kind, mark.key)
                    and (mark.index is None or (e.chain, e.index) == (mark.chain, mark.index))
                ),
                None,
            )
            if start is None or ready is None:
                final = before.phases[copy].final
                known = gesture.main.preparation_from(final, self.compiler.timing)
            else:
                known = ready - start
            self._pairs[key] = known
        return known

    def _mirrored(self) -> Loaded:
        """The lexicon with left and right swapped (built once)."""
        if self._mirror is None:
            documents = [mirrored(d) for d in self.lexicon.lexicon.documents]
            lexicon, _ = Lexicon.build(documents)
            self._mirror = Loaded(lexicon, dict(self.lexicon.texts))
        return self._mirror

    def _pointing(
        self, b: Behaviour, about: str, warnings: list[BmlWarning]
    ) -> tuple[Loaded | None, str]:
        place = "point(forward, distal)" if b.target in self.scene else _pointing_place(b.target)
        if place is None:
            warnings.append(
                BmlWarning(
                    "NO_SUCH_TARGET",
                    about,
                    f"pointing target {b.target!r} is neither a target placed in the scene, "
                    "a body location nor a place of the sign space (right-forward-distal, ...)",
                    b.span,
                )
            )
            return None, ""
        name = f"point at {b.target}"
        text = (
            f"begin gesture {name}\n  parbegin elementary-gesture\n"
            f"    begin seq-gestem\n      pointing({place})\n    end seq-gestem\n"
            f"    begin seq-gestem\n      {POINTING_HAND}\n    end seq-gestem\n"
            "  parend elementary-gesture\nend gesture\n"
        )
        loaded = load_texts([SourceText(f"<{about}>", text)])
        if not loaded.ok:
            warnings.append(
                BmlWarning(
                    "NO_SUCH_TARGET",
                    about,
                    f"pointing target {b.target!r}: {loaded.errors[0].message}",
                    b.span,
                )
            )
            return None, ""
        return loaded, name

    # ---- the Score ------------------------------------------------------------------

    def _score(
        self,
        block: Block,
        gestures: dict[str, _Gesture],
        times: dict[str, dict[str, float]],
        retracting: dict[str, bool],
    ) -> tuple[Score, dict[str, dict[str, SyncEvent | None]]]:
        root_key = block.id
        parts: list[Part] = []
        children: list[str] = []
        events: dict[str, dict[str, SyncEvent | None]] = {}
        gesture_end = 0.0
        for bid, gesture in gestures.items():
            t = times[bid]
            built, marks = self._gesture_parts(block.id, bid, gesture, t, retracting[bid])
            children.append(built[0].key)
            parts += built
            events[bid] = marks
            gesture_end = max(gesture_end, t["end"])
        end = max((max(t.values()) for t in times.values() if t), default=0.0)
        if not gestures or end > gesture_end + TICK:
            timer = self._timer(root_key, end)
            children.append(timer.key)
            parts.append(timer)
        root = Part(
            root_key,
            "phrase",
            self.avatar.dominant,
            children=tuple(children),
            name=block.id,
            estimate=Estimate(0.0, round(end, 3)),
        )
        return Score(root_key, (root, *parts)), events

    def _gesture_parts(
        self, block_id: str, bid: str, gesture: _Gesture, t: dict[str, float], retract: bool
    ) -> tuple[list[Part], dict[str, SyncEvent | None]]:
        key = f"{block_id}:{bid}"
        start = t["start"]
        inner: list[Part] = []
        roots: list[str] = []
        for phases in gesture.phases:
            for part in phases.parts:
                moved = replace(
                    part,
                    estimate=Estimate(
                        round(part.estimate.start + start, 3), part.estimate.duration
                    ),
                )
                if part.key == phases.root:
                    moved = replace(moved, start=WithParent())
                if part.key == phases.stroke_key and t["strokeStart"] > t["ready"] + HOLD:
                    # after a pre-stroke hold the stroke starts on the clock; right after
                    # the preparation it follows it, the arm's own timing (cutting into
                    # a preparation still under way slows the stroke)
                    moved = replace(moved, start=AtTime(round(t["strokeStart"], 6)))
                inner.append(moved)
            roots.append(phases.root)
        retractions: list[Part] = []
        if retract:
            arms = sorted({arm for phases in gesture.phases for arm in phases.retraction})
            relax = round(t["relax"], 6)
            # after a post-stroke hold on the clock; else as soon as the stroke is done
            after: Trigger = (
                AtTime(relax) if t["relax"] > t["strokeEnd"] + HOLD else AfterEnd(gesture.main.root)
            )
            estimate = Estimate(round(relax, 3), round(max(0.0, t["end"] - relax), 3))
            for arm in arms:
                retractions += self._retraction(f"{key}/retraction/{arm}", arm, after, estimate)
        heads = [p.key for p in retractions if p.level == "elementary-gesture"]
        wrapper = Part(
            key,
            "phrase",
            gesture.sides[0],
            start=AtTime(round(start, 6)),
            children=(*roots, *heads),
            name=bid,
            estimate=Estimate(round(start, 3), round(t["end"] - start, 3)),
        )
        main = gesture.main
        marks: dict[str, SyncEvent | None] = {"start": SyncEvent("started", key)}
        marks.update(main.events)
        stroke_end = main.events["strokeEnd"]
        if heads:
            marks["relax"] = SyncEvent("started", heads[0])
            marks["end"] = SyncEvent("ended", key)
        else:
            held = t["relax"] > t["strokeEnd"] + TICK
            marks["relax"] = None if held else stroke_end
            marks["end"] = marks["relax"]
        return [wrapper, *inner, *retractions], marks

    def _retraction(self, key: str, arm: Side, start: Trigger, estimate: Estimate) -> list[Part]:
        """The arm's way back to rest: its rest tracks, as an elementary gesture."""
        leaves = [
            Part(
                f"{key}/{kind}",
                "seq-gestem",
                arm,
                track=self.rest[f"{arm}-{kind}"],  # type: ignore[index]
                estimate=estimate,
            )
            for kind in ("arm", "wrist", "hand")
        ]
        head = Part(
            key,
            "elementary-gesture",
            arm,
            start=start,
            children=tuple(p.key for p in leaves),
            estimate=estimate,
        )
        return [head, *leaves]

    def _rest_of(self, arm: Side) -> list[tuple[str, Track]]:
        return [(c.split("-", 1)[1], t) for c, t in self.rest.items() if c.startswith(arm)]

    def _timer(self, root_key: str, end: float) -> Part:
        side: Side = "left" if self.avatar.dominant == "right" else "right"
        shape = self.rest[f"{side}-hand"]  # type: ignore[index]
        return Part(
            f"{root_key}/end",
            "seq-gestem",
            side,
            start=AtTime(round(end, 6)),
            track=Track(shape.chain, shape.targets),
            estimate=Estimate(round(end, 3), 0.0),
        )


def _sides(mode: str | None, dominant: Side) -> tuple[Side, ...]:
    if mode == "LEFT_HAND":
        return ("left",)
    if mode == "RIGHT_HAND":
        return ("right",)
    if mode == "BOTH_HANDS":
        return (dominant, "left" if dominant == "right" else "right")
    return (dominant,)


def _pointing_place(target: str | None) -> str | None:
    """The QSL place a pointing target names: a body location (pointed at from near it),
    or a place of the sign space, direction words then an optional distance."""
    if not target:
        return None
    word = target.strip().lower()
    if word in BODY_LOCATIONS:
        return f"point(near, {word})"
    words = word.replace("_", "-").split("-")
    distance = words[-1] if words[-1] in DISTANCES else None
    direction = words[:-1] if distance else words
    if not direction or not all(w.isalpha() for w in direction):
        return None
    where = "-".join(direction)
    return f"point({where}, {distance})" if distance else f"point({where})"


def _prefixed(score: Score, prefix: str) -> Score:
    """The Score with every key (and every key a trigger names) behind ``prefix``."""

    def trigger(t: Trigger) -> Trigger:
        if isinstance(t, AfterEnd | AfterStart | AtProgress):
            return replace(t, ref=prefix + t.ref)
        return t

    parts = tuple(
        replace(
            p,
            key=prefix + p.key,
            children=tuple(prefix + c for c in p.children),
            start=trigger(p.start),
        )
        for p in score.parts
    )
    return Score(prefix + score.root, parts)


def _following(gestures: dict[str, _Gesture], schedule: Schedule) -> dict[str, str]:
    """Each gesture that follows another on its (first) arm: the one before it."""
    out: dict[str, str] = {}
    last: dict[Side, str] = {}
    for bid in sorted(gestures, key=lambda b: schedule.times[b]["start"]):
        side = gestures[bid].sides[0]
        if side in last:
            out[bid] = last[side]
        for s in gestures[bid].sides:
            last[s] = bid
    return out


def _arm_turns(
    block_id: str, gestures: dict[str, _Gesture], schedule: Schedule, warnings: list[BmlWarning]
) -> dict[str, bool]:
    """Gestures on one arm one after the other: one that starts before the previous has
    relaxed is moved to start then (IMPOSSIBLE_TO_SCHEDULE); the previous one retracts
    only when the arm is back at rest before the next one starts. Whether each retracts."""
    retract = dict.fromkeys(gestures, True)
    last: dict[Side, str] = {}
    for bid in sorted(gestures, key=lambda b: schedule.times[b]["start"]):
        times = schedule.times[bid]
        for side in gestures[bid].sides:
            before = last.get(side)
            if before is None:
                continue
            prev = schedule.times[before]
            if times["start"] < prev["relax"] - TICK:
                by = prev["relax"] - times["start"]
                warnings.append(
                    BmlWarning(
                        "IMPOSSIBLE_TO_SCHEDULE",
                        f"{block_id}:{bid}",
                        f"the {side} arm is busy with {before!r} until "
                        f"{prev['relax']:.3f} s: it starts {by:.3f} s later",
                    )
                )
                for k in times:
                    times[k] = round(times[k] + by, 6)
            if times["start"] < prev["end"] - TICK:
                retract[before] = False
                prev["end"] = prev["relax"]
        for side in gestures[bid].sides:
            last[side] = bid
    return retract
