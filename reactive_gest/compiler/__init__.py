"""From checked QSL to the Score, with timing estimates from the motion model."""
