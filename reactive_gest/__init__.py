"""reactive-gest: QSL gesture specification and an event-driven engine that animates it."""

from pathlib import Path as _Path

from . import _source_layout

_source_layout.install(__name__, _Path(__file__).resolve().parent)
