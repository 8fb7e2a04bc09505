"""Answering commands: QSL compiled against the loaded lexicon, estimates, the book.

`Commands.handle` takes one decoded command and gives the reply at once, plus the order
for the RTC (`Play` or `Interrupt`) that the gateway publishes. Nothing here touches a
socket, so the wire gateway and the in-process Python API share it.

A command's heavy part (parsing, checking, compiling: `work`) reads only the loaded
lexicon, so the gateway can run it off the event loop; its light part (`finish`: the
book, the lexicon swap) runs on the loop. The lexicon is kept parsed and checked: a `load`
parses only its own text, a perform by id compiles only that description, and a perform
of QSL text parses only that text.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass

from ..avatar import Avatar
from ..bml.lexicon import with_cospeech
from ..bml.model import BmlWarning
from ..bml.reader import parse_bml
from ..bml.realize import Realized, Realizer
from ..compiler.pipeline import Prepared, planning_models, prepare_loaded
from ..protocols.messages import (
    MAX_SCORE_JSON,
    Accepted,
    Bml,
    Command,
    Diagnostic,
    ErrorReply,
    Estimate,
    EstimateRequest,
    Interrupt,
    Load,
    Mode,
    Perform,
    Place,
    Play,
    Reply,
    Status,
    StatusReply,
)
from ..qsl.diagnostics import Diagnostic as QslDiagnostic
from ..qsl.lexicon import Lexicon
from ..qsl.loading import SIGML_SUFFIX, Loaded, load_texts, parse_any
from ..qsl.parser import ParseResult
from ..qsl.sources import SourceText
from ..runtime.clock import Lateness
from ..score.json_form import score_to_json
from ..score.model import Score
from .assembly import MAX_SECONDS
from .bml_offline import MODES, performer
from .book import Book, BookError
from .tracks import score_chains

#: Texts the lexicon may hold, and their total size: `load` refuses more.
MAX_LEXICON_TEXTS = 1000
MAX_LEXICON_BYTES = 16 * 1024 * 1024
#: Targets the scene may hold, and how far from the avatar (m).
MAX_SCENE_TARGETS = 1000
MAX_SCENE_METRES = 100.0
#: Diagnostics sent back in one error reply.
MAX_DIAGNOSTICS = 50

Order = Play | Interrupt
#: The commands whose `work` can take long (a large lexicon, a long phrase, a block).
Heavy = Perform | EstimateRequest | Load | Bml
PERFORM_SOURCE = "<perform>"


def text_name(name: str, fmt: str) -> str:
    """What a command's text is called: its name, ending in ``.sigml`` for SiGML (the
    readers go by that ending)."""
    if fmt == "sigml" and not name.endswith(SIGML_SUFFIX):
        return name + SIGML_SUFFIX
    return name


#: The names of a perform's own text (parsed each time, not kept).
_PERFORMED = frozenset({PERFORM_SOURCE, text_name(PERFORM_SOURCE, "sigml")})


@dataclass(frozen=True)
class Outcome:
    reply: Reply
    order: Order | None = None
    #: a BML block's realization, whose feedback follows the performance
    realized: Realized | None = None


@dataclass(frozen=True)
class LoadedLexicon:
    """A load's result, checked and ready to swap in: the ids it holds, and the parsed
    lexicon (None where another process keeps it: `modules.compile_worker`)."""

    ids: frozenset[str]
    loaded: Loaded | None


Work = Score | LoadedLexicon | Realized | ErrorReply


class ParseCache:
    """Each lexicon text parsed once: a text's tree is reused while its name holds it."""

    def __init__(self) -> None:
        self._results: dict[str, tuple[str, ParseResult]] = {}

    def __call__(self, text: str, name: str) -> ParseResult:
        """QSL, or SiGML for a name ending in ``.sigml`` (`text_name`)."""
        if name in _PERFORMED:
            return parse_any(text, name)
        kept = self._results.get(name)
        if kept is None or kept[0] != text:
            kept = (text, parse_any(text, name))
            self._results[name] = kept
        return kept[1]

    def keep_only(self, names: set[str]) -> None:
        for name in set(self._results) - names:
            del self._results[name]


def diagnostics_of(prepared: Prepared, only_errors: bool = False) -> list[Diagnostic]:
    """Wire diagnostics with the text `check` prints for each."""
    found = [d for d in prepared.diagnostics if d.is_error or not only_errors]
    return [_wire(d, prepared.render(d)) for d in found[:MAX_DIAGNOSTICS]]


def _wire(d: QslDiagnostic, text: str) -> Diagnostic:
    return Diagnostic(
        severity=d.severity,
        message=d.message[:4000],
        source=d.span.source[:256],
        line=d.span.start.line,
        column=d.span.start.column,
        text=text[:16000],
    )


def estimates_of(score: Score, start: float) -> list[Estimate]:
    """When every description of ``score`` starts and how long it lasts, on the engine's
    clock, for a performance starting at ``start``."""
    return [
        Estimate(
            description_id=(p.name or p.key)[:256],
            arm=p.arm,
            start=round(start + p.estimate.start, 3),
            duration=p.estimate.duration,
        )
        for p in score.parts
        if p.level != "seq-gestem"
    ]


class Commands:
    """The lexicon loaded so far, the book of requests, and one method per command."""

    def __init__(self, avatar: Avatar, book: Book | None = None) -> None:
        self.avatar = avatar
        self.book = book or Book()
        self.lexicon: dict[str, str] = {}
        #: The parsed, checked lexicon (None when it must be read again from the texts:
        #: another process parsed the last load).
        self.loaded: Loaded | None = Loaded(Lexicon())
        self.ids: set[str] = set()
        self.dropped = 0
        #: Chains whose module died, failed or left, and why (until it joins again).
        self.lost: dict[str, str] = {}
        self._parse = ParseCache()
        self._bml: tuple[Loaded | None, Realizer] | None = None
        #: named places BML pointing may aim at (`place`)
        self.scene: dict[str, tuple[float, float, float]] = {}

    def handle(self, command: Command, now: float) -> Outcome:
        if isinstance(command, Heavy):
            early = self.refusal(command)
            return Outcome(early) if early else self.finish(command, self.work(command), now)
        if isinstance(command, Place):
            return Outcome(self.place_target(command))
        if isinstance(command, Interrupt):
            self.book.cancel_all(now)
            return Outcome(Accepted(ref=command.ref, request_id=0), Interrupt(ref=command.ref))
        if not isinstance(command, Status):
            raise TypeError(f"not a command: {type(command).__name__}")
        return Outcome(self.status(command.ref, now, []))

    def refusal(self, command: Heavy) -> ErrorReply | None:
        """What refuses a command before any work (the book is full, ``after`` is unknown)."""
        if isinstance(command, Perform):
            try:
                self.book.check(command.mode, command.after)
            except BookError as exc:
                return _refused(command.ref, exc.reason, str(exc))
        return None

    def work(self, command: Heavy) -> Work:
        """The heavy part of a command: it reads the lexicon (and keeps what it parsed), and
        leaves the book alone, so it may run in the compile worker (one command at a
        time) while `finish` runs on the engine's loop."""
        if isinstance(command, Load):
            return self._load(command)
        if isinstance(command, Bml):
            return self.realize(command)
        return self.compile(command.qsl, command.id, command.ref, command.format)

    def finish(self, command: Heavy, work: Work, now: float) -> Outcome:
        """The reply (and order) for a command whose `work` is done."""
        if isinstance(work, ErrorReply):
            return Outcome(work)
        if isinstance(work, LoadedLexicon):
            assert isinstance(command, Load)
            return Outcome(self._install(command, work))
        if isinstance(work, Realized):
            mode = MODES[work.block.composition]
            if work.block.composition == "MERGE" and (self.book.playing() or self.book.queued()):
                message = "MERGE while another block plays: it starts when that one ends (the "
                message += "engine plays one block at a time)"
                work.warnings.append(BmlWarning("IMPOSSIBLE_TO_SCHEDULE", work.block.id, message))
            placed = self.place(work.score, mode, None, now, command.ref)
            return Outcome(placed.reply, placed.order, work if placed.order else None)
        if isinstance(command, Perform):
            return self.place(work, command.mode, command.after, now, command.ref)
        return Outcome(Accepted(ref=command.ref, request_id=0, estimates=estimates_of(work, 0.0)))

    def run(self, command: Heavy) -> Work:
        """`work`, and a load's lexicon swapped in (a compile worker's whole job)."""
        work = self.work(command)
        if isinstance(work, LoadedLexicon) and isinstance(command, Load):
            self._install(command, work)
        return work

    def preload(self, texts: dict[str, str]) -> None:
        """Load texts already checked elsewhere (a restarted compile worker)."""
        for name, text in texts.items():
            sigml = name.endswith(SIGML_SUFFIX)
            self.run(Load(text=text, name=name, format="sigml" if sigml else "qsl"))

    def status(
        self,
        ref: str,
        now: float,
        modules: list[str],
        streams: str = "",
        clock: tuple[float, Lateness] | None = None,
    ) -> StatusReply:
        """The status reply; ``clock`` is the clock's rate and lateness, where known."""
        rate, late = clock if clock is not None else (0.0, Lateness(0, 0.0, 0.0, 0.0, 0))
        return StatusReply(
            streams=streams,
            ref=ref,
            t=max(now, 0.0),
            playing=self.book.playing(),
            queued=self.book.queued(),
            dropped=self.dropped,
            modules=modules,
            rate_hz=rate,
            late_p50=late.p50,
            late_p99=late.p99,
            late_max=late.max,
            missed=late.skipped,
            joints=list(self.avatar.joint_names),
        )

    def compile(
        self, qsl: str | None, name: str | None, ref: str, fmt: str = "qsl"
    ) -> Score | ErrorReply:
        """The Score of a perform or estimate command, or the error reply (`fmt`: how the
        text is written)."""
        if (qsl is None) == (name is None):
            message = "give exactly one of 'qsl' (text) and 'id' (a loaded description)"
            return ErrorReply(ref=ref, reason="invalid", diagnostics=[Diagnostic(message=message)])
        if name is not None and not self._known(name):
            message = f"no description named {name!r} in the loaded lexicon"
            return ErrorReply(
                ref=ref, reason="unknown-id", diagnostics=[Diagnostic(message=message)]
            )
        if qsl is None:
            if self.loaded is None:
                self.loaded = load_texts(self._sources(), self._parse)
            prepared = prepare_loaded(self.loaded, [], name, self.avatar)
        else:
            source = text_name(PERFORM_SOURCE, fmt)
            sources = [*self._sources(), SourceText(source, qsl)]
            loaded = load_texts(sources, self._parse)
            prepared = prepare_loaded(loaded, [source], name, self.avatar)
        if prepared.score is None or prepared.errors:
            return ErrorReply(ref=ref, reason="qsl", diagnostics=diagnostics_of(prepared, True))
        if prepared.score.duration > MAX_SECONDS:
            seconds = prepared.score.duration
            message = f"the performance would last {seconds:.0f} s (limit {MAX_SECONDS:.0f} s)"
            return ErrorReply(ref=ref, reason="invalid", diagnostics=[Diagnostic(message=message)])
        return prepared.score

    def place_target(self, cmd: Place) -> Reply:
        """A named place in the scene (or its removal), for BML pointing."""
        if cmd.position is None:
            self.scene.pop(cmd.name, None)
            return Accepted(ref=cmd.ref, request_id=0)
        x, y, z = cmd.position
        if not all(math.isfinite(v) and abs(v) <= MAX_SCENE_METRES for v in (x, y, z)):
            message = f"a position is 3 finite numbers within {MAX_SCENE_METRES:g} m"
            return _refused(cmd.ref, "invalid", message)
        if cmd.name not in self.scene and len(self.scene) >= MAX_SCENE_TARGETS:
            return _refused(
                cmd.ref, "invalid", f"the scene holds {MAX_SCENE_TARGETS} targets at most"
            )
        self.scene[cmd.name] = (x, y, z)
        return Accepted(ref=cmd.ref, request_id=0)

    def realize(self, cmd: Bml) -> Realized | ErrorReply:
        """A BML block's realization against the loaded lexicon and the co-speech one;
        a block that cannot be read is refused with its PARSING_FAILURE."""
        read = parse_bml(cmd.xml, "<bml>")
        if read.block is None:
            found = [Diagnostic(message=f"{w.type}: {w.description}"[:4000]) for w in read.warnings]
            return ErrorReply(ref=cmd.ref, reason="invalid", diagnostics=found)
        realizer = self._realizer()
        realizer.scene = dict(self.scene)
        done = realizer.realize(read.block)
        if done.duration > MAX_SECONDS:
            message = f"the block would last {done.duration:.0f} s (limit {MAX_SECONDS:.0f} s)"
            return _refused(cmd.ref, "invalid", message)
        return done

    def _realizer(self) -> Realizer:
        """The BML realizer of the lexicon loaded now (made again after each load)."""
        if self._bml is None or self._bml[0] is not self.loaded:
            if self.loaded is None:
                self.loaded = load_texts(self._sources(), self._parse)
            lexicon = with_cospeech(self.loaded)
            models = planning_models(self.avatar)
            realizer = Realizer(self.avatar, lexicon, models, True, performer(self.avatar))
            self._bml = (self.loaded, realizer)
        return self._bml[1]

    def _known(self, name: str) -> bool:
        return name in self.ids

    def _sources(self) -> list[SourceText]:
        return [SourceText(n, t) for n, t in self.lexicon.items()]

    def place(
        self, score: Score, mode: Mode, after: int | None, now: float, ref: str = ""
    ) -> Outcome:
        """Book a compiled Score: the reply with its estimates and the RTC's order."""
        try:
            self.book.check(mode, after)
        except BookError as exc:
            return Outcome(_refused(ref, exc.reason, str(exc)))
        lost = sorted(score_chains(score) & set(self.lost))
        if lost:  # refused, not accepted to end in an error
            message = f"{self.lost[lost[0]]}: {', '.join(lost)} cannot move until it rejoins"
            return Outcome(_refused(ref, "unavailable", message))
        text = json.dumps(score_to_json(score), separators=(",", ":"))
        if len(text) > MAX_SCORE_JSON:  # refused before booking: nothing is left behind
            message = (
                f"the compiled performance is {len(text)} characters of Score JSON "
                f"(limit {MAX_SCORE_JSON}): split it into several performs"
            )
            return Outcome(_refused(ref, "invalid", message))
        root = score.part(score.root)
        entry = self.book.place(mode, after, root.key, score.duration, now)
        start = self.book.starts(now)[entry.request_id]
        reply = Accepted(
            ref=ref,
            request_id=entry.request_id,
            root=root.key[:256],
            estimates=estimates_of(score, start),
        )
        order = Play(
            request_id=entry.request_id,
            mode=mode,
            after=after,
            score=text,
        )
        return Outcome(reply, order)

    def _load(self, cmd: Load) -> LoadedLexicon | ErrorReply:
        if cmd.format == "qsl" and cmd.name.endswith(SIGML_SUFFIX):
            message = f"a QSL text's name may not end in {SIGML_SUFFIX}: give format 'sigml'"
            return _refused(cmd.ref, "invalid", message)
        texts = {**self.lexicon, text_name(cmd.name, cmd.format): cmd.text}
        if len(texts) > MAX_LEXICON_TEXTS:
            return _refused(
                cmd.ref, "invalid", f"the lexicon holds {MAX_LEXICON_TEXTS} texts at most"
            )
        if sum(len(t.encode()) for t in texts.values()) > MAX_LEXICON_BYTES:
            return _refused(
                cmd.ref, "invalid", f"the lexicon holds {MAX_LEXICON_BYTES} bytes at most"
            )
        loaded = load_texts([SourceText(n, t) for n, t in texts.items()], self._parse)
        if loaded.errors:
            self._parse.keep_only(set(self.lexicon))  # a refused text is not kept
            errors = loaded.errors[:MAX_DIAGNOSTICS]
            shown = [_wire(d, loaded.render(d)) for d in errors]
            return ErrorReply(ref=cmd.ref, reason="qsl", diagnostics=shown)
        return LoadedLexicon(frozenset(loaded.lexicon.entries), loaded)

    def _install(self, cmd: Load, new: LoadedLexicon) -> Reply:
        self.lexicon = {**self.lexicon, text_name(cmd.name, cmd.format): cmd.text}
        self.loaded = new.loaded
        before, self.ids = self.ids, set(new.ids)
        self._parse.keep_only(set(self.lexicon))
        added = sorted(self.ids - before)[:1000]
        return Accepted(ref=cmd.ref, request_id=0, loaded=[i[:256] for i in added])


def _refused(ref: str, reason: str, message: str) -> ErrorReply:
    return ErrorReply(ref=ref, reason=reason, diagnostics=[Diagnostic(message=message)])  # type: ignore[arg-type]
