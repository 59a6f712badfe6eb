"""Pictures: the paper's figures, the maneuver GIF and the sweep plot (the only matplotlib users)."""
