"""The one error type the control loops raise on bad input (a target, a parameter)."""

from __future__ import annotations


class ControlError(ValueError):
    """A target or parameter the control loops cannot use; the message says which and why."""
