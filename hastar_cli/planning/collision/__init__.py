"""Collision checks: the paper's centerline check lives with the primitives; the footprint check here."""
