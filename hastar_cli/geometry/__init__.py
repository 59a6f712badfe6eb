"""Planar geometry and the vehicle: the kinematic model (Eq. 7-9), exact distances, polygon repair."""
