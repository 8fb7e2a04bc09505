"""Commands refuse what could not be played before anything is booked."""

from __future__ import annotations

from reactive_gest.avatar import load_avatar
from reactive_gest.modules.commands import Commands
from reactive_gest.protocols.messages import MAX_SCORE_JSON, Accepted, ErrorReply, Load, Perform

SIGN = """begin gesture Tap
  parbegin elementary-gesture
    begin seq-gestem
      pointing(point(right-forward, distal))
      pointing(point(right-forward-up, distal))
    end seq-gestem
  parend elementary-gesture
end gesture
"""


def phrase(n: int) -> str:
    return "begin phrase Long\n" + "  Tap\n" * n + "end phrase\n"


def test_a_performance_too_large_to_send_is_refused_and_leaves_no_request() -> None:
    commands = Commands(load_avatar())
    commands.handle(Load(text=SIGN, name="tap.qsl"), 0.0)
    small = commands.handle(Perform(qsl=phrase(2)), 0.0).reply
    assert isinstance(small, Accepted) and small.request_id == 1
    big = commands.handle(Perform(qsl=phrase(3000), mode="now"), 0.0)
    assert isinstance(big.reply, ErrorReply) and big.order is None
    assert big.reply.reason == "invalid"
    assert str(MAX_SCORE_JSON) in big.reply.diagnostics[0].message
    assert commands.book.queued() == [1]  # the refused one left nothing
    after = commands.handle(Perform(qsl=phrase(1)), 0.0).reply
    assert isinstance(after, Accepted) and after.request_id == 2
    assert after.estimates[0].start < 60
