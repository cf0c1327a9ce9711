"""Geometry: drawings, SVG I/O, registration, rendering maps and simplex math."""

from .drawing import Drawing, stack_points

__all__ = ["Drawing", "stack_points"]
