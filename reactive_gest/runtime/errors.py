"""The runtime's errors: each names the module and says what went wrong."""

from __future__ import annotations


class RuntimeFailure(Exception):
    """Base of the runtime's errors."""


class ModuleFailed(RuntimeFailure):
    """A module raised; ``module`` is its name and ``__cause__`` the original error."""

    def __init__(self, module: str, detail: str) -> None:
        super().__init__(f"module {module!r} failed: {detail}")
        self.module = module
        self.detail = detail


class Stalled(RuntimeFailure):
    """The tick barrier waited too long: a module is stuck, gone, or lost messages."""


class JoinFailed(RuntimeFailure):
    """A module could not reach the broker or was not welcomed by the engine."""
