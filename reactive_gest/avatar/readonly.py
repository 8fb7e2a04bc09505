"""Objects whose attributes are fixed once built (the avatar is shared by every module)."""

from __future__ import annotations

from typing import Any


class ReadOnly:
    """Attributes may be set in ``__init__`` only; call ``_seal()`` at its end."""

    __sealed = False

    def _seal(self) -> None:
        object.__setattr__(self, "_ReadOnly__sealed", True)

    def __setattr__(self, name: str, value: Any) -> None:
        if self.__sealed:
            raise AttributeError(f"{type(self).__name__}.{name} is read-only")
        object.__setattr__(self, name, value)

    def __delattr__(self, name: str) -> None:
        raise AttributeError(f"{type(self).__name__}.{name} is read-only")
