"""One colour per critical-point type, for every picture and recording that shows an AVP."""

from __future__ import annotations

__all__ = ["CP_COLOURS_RGB", "cp_colour_rgb", "cp_colour_bgr"]

CP_COLOURS_RGB: dict[str, tuple[int, int, int]] = {
    "E": (200, 40, 40),
    "B": (20, 90, 200),
    "W": (160, 40, 160),
    "D": (140, 140, 0),
    "X": (0, 130, 0),
    "C": (230, 100, 0),
    "T": (0, 70, 130),
    "S": (90, 0, 90),
    "Co": (90, 160, 0),
    "P": (120, 30, 30),
    "A": (0, 120, 120),
}
"""RGB (0-255) of each CP type's marker; a type not listed is drawn black."""


def cp_colour_rgb(cp_type: str) -> tuple[int, int, int]:
    """The RGB colour of a CP type (black for an unknown type)."""
    return CP_COLOURS_RGB.get(cp_type, (0, 0, 0))


def cp_colour_bgr(cp_type: str) -> tuple[int, int, int]:
    """The same colour in OpenCV's BGR order."""
    r, g, b = cp_colour_rgb(cp_type)
    return (b, g, r)
