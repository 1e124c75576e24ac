"""The mapping's error: an input the mapping cannot use.

One class for the whole package, raised by the grid, the ray tracing, the room segmentation,
the frontiers and the paths alike, so that a caller catches one type.
"""

from __future__ import annotations

from godhs_bt.errors import GodhsError


class MappingError(GodhsError):
    """A mapping input cannot be used: a bad pose, a bad parameter, grids that do not fit."""


__all__ = ["MappingError"]
