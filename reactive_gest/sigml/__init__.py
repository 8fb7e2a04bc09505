"""Gestural SiGML (the XML form of HamNoSys 4) read into QSL: docs/sigml.md."""
