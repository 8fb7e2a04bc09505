"""Answering commands: QSL compiled against the loaded lexicon, estimates, the book.

`Commands.handle` takes one decoded command and gives the reply at once, plus the order
for the RTC (`Play` or `Interrupt`) that the gateway publishes. Nothing here touches a
socket, so the wire gateway and the in-process Python API share it.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

from ..avatar import Avatar
from ..compiler.pipeline import Prepared, prepare_text
from ..protocols.messages import (
    Accepted,
    Command,
    Diagnostic,
    ErrorReply,
    Estimate,
    EstimateRequest,
    Interrupt,
    Load,
    Mode,
    Perform,
    Play,
    Reply,
    Status,
    StatusReply,
)
from ..qsl.diagnostics import Diagnostic as QslDiagnostic
from ..qsl.loading import load_texts
from ..qsl.sources import SourceText
from ..score.json_form import score_to_json
from ..score.model import Score
from .assembly import MAX_SECONDS
from .book import Book, BookError

#: Texts the lexicon may hold, and their total size: `load` refuses more.
MAX_LEXICON_TEXTS = 1000
MAX_LEXICON_BYTES = 16 * 1024 * 1024
#: Diagnostics sent back in one error reply.
MAX_DIAGNOSTICS = 50

Order = Play | Interrupt


@dataclass(frozen=True)
class Outcome:
    reply: Reply
    order: Order | None = None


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
        self.ids: set[str] = set()
        self.dropped = 0

    def handle(self, command: Command, now: float) -> Outcome:
        if isinstance(command, Perform):
            return self._perform(command, now)
        if isinstance(command, EstimateRequest):
            return self._estimate(command, now)
        if isinstance(command, Interrupt):
            self.book.cancel_all(now)
            return Outcome(Accepted(ref=command.ref, request_id=0), Interrupt(ref=command.ref))
        if isinstance(command, Load):
            return Outcome(self._load(command))
        assert isinstance(command, Status)
        return Outcome(self.status(command.ref, now, []))

    def status(self, ref: str, now: float, modules: list[str], streams: str = "") -> StatusReply:
        return StatusReply(
            streams=streams,
            ref=ref,
            t=max(now, 0.0),
            playing=self.book.playing(),
            queued=self.book.queued(),
            dropped=self.dropped,
            modules=modules,
        )

    def compile(self, qsl: str | None, name: str | None, ref: str) -> Score | ErrorReply:
        """The Score of a perform or estimate command, or the error reply."""
        if (qsl is None) == (name is None):
            message = "give exactly one of 'qsl' (text) and 'id' (a loaded description)"
            return ErrorReply(ref=ref, reason="invalid", diagnostics=[Diagnostic(message=message)])
        if name is not None and not self._known(name):
            message = f"no description named {name!r} in the loaded lexicon"
            return ErrorReply(
                ref=ref, reason="unknown-id", diagnostics=[Diagnostic(message=message)]
            )
        prepared = prepare_text(qsl, self.lexicon, self.avatar, play=name)
        if prepared.score is None or prepared.errors:
            return ErrorReply(ref=ref, reason="qsl", diagnostics=diagnostics_of(prepared, True))
        if prepared.score.duration > MAX_SECONDS:
            seconds = prepared.score.duration
            message = f"the performance would last {seconds:.0f} s (limit {MAX_SECONDS:.0f} s)"
            return ErrorReply(ref=ref, reason="invalid", diagnostics=[Diagnostic(message=message)])
        return prepared.score

    def _known(self, name: str) -> bool:
        return name in self.ids

    def _perform(self, cmd: Perform, now: float) -> Outcome:
        try:
            self.book.check(cmd.mode, cmd.after)
        except BookError as exc:
            return Outcome(_refused(cmd.ref, exc.reason, str(exc)))
        score = self.compile(cmd.qsl, cmd.id, cmd.ref)
        if isinstance(score, ErrorReply):
            return Outcome(score)
        return self.place(score, cmd.mode, cmd.after, now, cmd.ref)

    def place(
        self, score: Score, mode: Mode, after: int | None, now: float, ref: str = ""
    ) -> Outcome:
        """Book a compiled Score: the reply with its estimates and the RTC's order."""
        try:
            self.book.check(mode, after)
        except BookError as exc:
            return Outcome(_refused(ref, exc.reason, str(exc)))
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
            score=json.dumps(score_to_json(score), separators=(",", ":")),
        )
        return Outcome(reply, order)

    def _estimate(self, cmd: EstimateRequest, now: float) -> Outcome:
        score = self.compile(cmd.qsl, cmd.id, cmd.ref)
        if isinstance(score, ErrorReply):
            return Outcome(score)
        return Outcome(Accepted(ref=cmd.ref, request_id=0, estimates=estimates_of(score, 0.0)))

    def _load(self, cmd: Load) -> Reply:
        texts = {**self.lexicon, cmd.name: cmd.text}
        if len(texts) > MAX_LEXICON_TEXTS:
            return _refused(
                cmd.ref, "invalid", f"the lexicon holds {MAX_LEXICON_TEXTS} texts at most"
            )
        if sum(len(t.encode()) for t in texts.values()) > MAX_LEXICON_BYTES:
            return _refused(
                cmd.ref, "invalid", f"the lexicon holds {MAX_LEXICON_BYTES} bytes at most"
            )
        loaded = load_texts([SourceText(n, t) for n, t in texts.items()])
        if loaded.errors:
            errors = loaded.errors[:MAX_DIAGNOSTICS]
            shown = [_wire(d, loaded.render(d)) for d in errors]
            return ErrorReply(ref=cmd.ref, reason="qsl", diagnostics=shown)
        self.lexicon, before = texts, self.ids
        self.ids = set(loaded.lexicon.entries)
        added = sorted(self.ids - before)[:1000]
        return Accepted(ref=cmd.ref, request_id=0, loaded=[i[:256] for i in added])


def _refused(ref: str, reason: str, message: str) -> ErrorReply:
    return ErrorReply(ref=ref, reason=reason, diagnostics=[Diagnostic(message=message)])  # type: ignore[arg-type]
