"""The mapping's error: an input the mapping cannot use.

One class for the whole package, raised by the grid, the ray tracing, the room segmentation,
the frontiers and the paths alike, so that a caller catches one type.
"""

from __future__ import annotations

from godhs_bt.errors import GodhsError


class MappingError(GodhsError):
    """A mapping input cannot be used: a bad pose, a bad parameter, grids that do not fit."""


class NoCloudError(MappingError):
    """A carrier has no point cloud to plan on: it was not fused, or seen in too few points."""

    cause = "no_cloud"


__all__ = ["MappingError", "NoCloudError"]
