"""reactive-gest: QSL gesture specifications animated on a reactive signer.

`Engine` (from `reactive_gest.agent`) is the live engine for an agent in the same
process; it is imported on first use, so the language tools start without ZeroMQ.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .agent import CommandError, Engine, Handle

__all__ = ["CommandError", "Engine", "Handle"]


def __getattr__(name: str) -> Any:
    if name in __all__:
        from . import agent

        return getattr(agent, name)
    raise AttributeError(f"module 'reactive_gest' has no attribute {name!r}")
