"""Geometry: drawings, SVG I/O, registration, rendering maps and simplex math."""

from .drawing import Drawing, stack_points
from .registration import RegistrationError, check_registered, register
from .rendering import rendering_map
from .svg_read import SVGError, SVGWarning, read_svg
from .svg_write import drawing_to_svg, strip_svg

__all__ = [
    "Drawing",
    "RegistrationError",
    "SVGError",
    "SVGWarning",
    "check_registered",
    "drawing_to_svg",
    "read_svg",
    "register",
    "rendering_map",
    "stack_points",
    "strip_svg",
]
