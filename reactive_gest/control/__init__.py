"""Sensory-motor systems: pure, deterministic control loops and the laws experiments."""
