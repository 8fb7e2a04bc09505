"""QSL, the qualitative specification language: parse, check and format gestures."""

from .ast import Document
from .diagnostics import Diagnostic, QslError, render
from .parser import ParseResult, parse, parse_source

__all__ = ["Diagnostic", "Document", "ParseResult", "QslError", "parse", "parse_source", "render"]
