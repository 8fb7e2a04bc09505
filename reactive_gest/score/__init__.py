"""The quantitative command (Score): typed targets and timing, its text and JSON forms."""
