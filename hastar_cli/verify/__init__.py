"""Exact, grid-independent verification of a path against the obstacles as drawn."""
