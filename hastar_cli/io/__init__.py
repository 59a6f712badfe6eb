"""Output folders: writing a plan's files whole or not at all, and reading a saved plan back."""
