"""reactive-gest: QSL gesture specifications animated on a reactive signer.

`Engine` (from `reactive_gest.agent`) is the live engine for an agent in the same
process; it is imported on first use, so the language tools start without ZeroMQ.
"""

from __future__ import annotations

from pathlib import Path as _Path
from typing import TYPE_CHECKING, Any

from . import _source_layout

_source_layout.install(__name__, _Path(__file__).resolve().parent)

if TYPE_CHECKING:
    from .agent import (
        CommandError,
        Engine,
        Handle,
        PerformanceCancelled,
        PerformanceError,
        PerformanceFailed,
        PerformanceInterrupted,
    )
    from .protocols.messages import (
        Accepted,
        Diagnostic,
        ErrorReply,
        Estimate,
        Event,
        Feedback,
        StatusReply,
        SystemEvent,
    )

#: The agent API: the engine, a performance's handle and errors (`reactive_gest.agent`),
#: and the replies and events it hands over (`reactive_gest.protocols.messages`).
__all__ = [
    "Accepted",
    "CommandError",
    "Diagnostic",
    "Engine",
    "ErrorReply",
    "Estimate",
    "Event",
    "Feedback",
    "Handle",
    "PerformanceCancelled",
    "PerformanceError",
    "PerformanceFailed",
    "PerformanceInterrupted",
    "StatusReply",
    "SystemEvent",
]
_AGENT = frozenset(
    n for n in __all__ if n in ("CommandError", "Engine", "Handle") or n.startswith("Performance")
)


def __getattr__(name: str) -> Any:
    if name in _AGENT:
        from . import agent

        return getattr(agent, name)
    if name in __all__:
        from .protocols import messages

        return getattr(messages, name)
    raise AttributeError(f"module 'reactive_gest' has no attribute {name!r}")
