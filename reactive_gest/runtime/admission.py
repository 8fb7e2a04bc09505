"""Who may publish what on an engine's bus from another process.

The engine's own modules publish straight on its broker (`LoopBroker.publisher`); what
arrives through the broker's XSUB comes from other processes, and is forwarded only if:

- it is not runtime control: ``_rt.clock`` and ``_rt.ctl.*`` come from the engine alone
  (a stop there would halt every module, a welcome would let anyone in), but for a
  member's stop to itself on its own ``_rt.ctl.<name>`` (how its signal handler stops it);
- its stamp does not name one of the engine's local modules (no one else speaks as the
  RTC, an SMS task or the gateway: no fake ``ended`` or ``module-failed``);
- it is a join or a probe (how a module in another process joins), or its sender is a
  member of the engine (a module that joined); a message without a stamp has no sender.

Without CURVE, any process on this machine can still join as a module of its own name:
CURVE is what keeps strangers out (PROTOCOL.md, "Security").
"""

from __future__ import annotations

from collections.abc import Callable, Collection

import msgspec
import zmq

from reactive_gest.protocols import topics

_decode_stamp = msgspec.msgpack.Decoder(tuple[str, int, int]).decode
_CONTROL = f"{topics.CONTROL_PREFIX}.ctl."


class Admission:
    """The rule, for a broker on the engine's loop (`LoopBroker`'s ``admit``)."""

    def __init__(self, local: Collection[str], members: Callable[[], Collection[str]]) -> None:
        self.local, self.members = frozenset(local), members

    def __call__(self, frames: list[zmq.Frame]) -> bool:
        topic = frames[0].bytes.decode("ascii", errors="replace")
        src = self._sender(frames)
        if src is not None and src in self.local:
            return False
        if topic.startswith(_CONTROL):  # only a module's stop to itself (its signal handler)
            return src is not None and topic == _CONTROL + src and src in self.members()
        if topic == topics.CLOCK:
            return False
        if topic == topics.JOIN or topic.startswith(f"{topics.CONTROL_PREFIX}.probe."):
            return True
        return src is not None and src in self.members()

    @staticmethod
    def _sender(frames: list[zmq.Frame]) -> str | None:
        if len(frames) < 4:
            return None
        try:
            return _decode_stamp(frames[3].buffer)[0]
        except (msgspec.DecodeError, msgspec.ValidationError):
            return None
