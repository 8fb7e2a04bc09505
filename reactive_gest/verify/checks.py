"""What `verify` reports: one requirement of the QSL, the figure measured on the motion
beside it, and whether it holds."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..score.model import Origin


@dataclass(frozen=True)
class Check:
    """One requirement of a description and what the performance measured for it.

    `what` is the kind of requirement (contact, near, place, shape, orientation, held,
    synchro, body, profile); `label` the QSL that asks for it; `measured` in `unit`;
    `limit` the rule it is held to, as text."""

    what: str
    label: str
    measured: float
    unit: str
    limit: str
    ok: bool
    origin: Origin | None = None
    detail: str = ""

    @property
    def where(self) -> str:
        o = self.origin
        return "" if o is None else str(o)

    def to_json(self) -> dict[str, Any]:
        return {
            "what": self.what,
            "label": self.label,
            "measured": round(self.measured, 4),
            "unit": self.unit,
            "limit": self.limit,
            "ok": self.ok,
            "where": self.where,
            "detail": self.detail,
        }


@dataclass(frozen=True)
class Verified:
    """Every check of one description, or why it could not be performed."""

    description: str
    checks: tuple[Check, ...]
    error: str = ""

    @property
    def ok(self) -> bool:
        return not self.error and all(c.ok for c in self.checks)

    def to_json(self) -> dict[str, Any]:
        return {
            "description": self.description,
            "ok": self.ok,
            "error": self.error,
            "checks": [c.to_json() for c in self.checks],
            "failed": sum(not c.ok for c in self.checks),
        }
