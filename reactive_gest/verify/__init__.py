"""`verify`: the engine checks its own performance against the QSL (docs/verify.md)."""
