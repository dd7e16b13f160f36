"""Figures (matplotlib) drawn from result objects; units of each axis in its label."""
