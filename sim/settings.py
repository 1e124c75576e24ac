"""The ``darko`` world type: what a spec's ``world: {type: darko, ...}`` may say, checked without pybullet.

A spec names its world by type and gives the type's settings; the spec loader checks
them against this declaration when the spec loads, before anything heavy is imported.
This module therefore imports neither numpy nor pybullet (nor the world class, which
:class:`~godhs_bt.world.WorldType` imports only when a world is created): each check
looks at plain values, and the scene check lists the bundled scenes through
:mod:`godhs_bt.sim.scene`'s light lookup.
"""

from __future__ import annotations

import math
from typing import Any

from godhs_bt.capabilities import Arm, Articulation, Base, Camera, Clock, Lidar, SceneGeometry
from godhs_bt.params import Param
from godhs_bt.world import WorldType

# The flat of the GODHS paper spans x -6..12 m and y -6..6 m (18 m x 12 m).
DEFAULT_FLOOR_M = ((-6.0, 12.0), (-6.0, 6.0))
# How the world moves the robot: the physics engine integrates it, or it follows its commands.
FIDELITIES = ("dynamic", "kinematic")


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def check_pose(value: list[Any]) -> str | None:
    """What is wrong with a base pose [x, y, yaw] (m, m, rad), or None."""
    if len(value) == 3 and all(_is_number(v) for v in value):
        return None
    return f"must be [x, y, yaw] (m, m, rad), three finite numbers, got {value!r}"


def check_ranges(value: list[Any]) -> str | None:
    """What is wrong with floor bounds [[x_min, x_max], [y_min, y_max]] (m), or None."""
    if len(value) == 2 and all(
        isinstance(r, list) and len(r) == 2 and all(_is_number(v) for v in r) and r[0] < r[1] for r in value
    ):
        return None
    return f"must be [[x_min, x_max], [y_min, y_max]] in metres, each min below its max, got {value!r}"


def check_scene(value: str) -> str | None:
    """What is wrong with a scene setting (a scene file or a bundled scene's name), or None."""
    # The lookup reads the package's file list only: no scene is parsed, nothing heavy imported.
    from .scene import find_scene

    found, bundled = find_scene(value)
    if found is not None:
        return None
    return (
        f"must be a scene file or the name of a bundled scene ({', '.join(sorted(bundled)) or 'none'}); "
        f"{value!r} is neither"
    )


WORLD = WorldType(
    name="darko",
    factory="godhs_bt.sim.world:DarkoWorld",
    provides=(Clock, Base, Arm, Lidar, Camera, Articulation, SceneGeometry),
    settings=(
        Param(
            "robot", str, "the robot parameter file (darko.yaml when left out)", default=None, ref_ok=False
        ),
        Param(
            "gui", bool, "open the pybullet window instead of running headless", default=False, ref_ok=False
        ),
        Param(
            "floor_m",
            list,
            "[[x_min, x_max], [y_min, y_max]] of the floor without a scene (m)",
            default=[list(r) for r in DEFAULT_FLOOR_M],
            ref_ok=False,
            check=check_ranges,
        ),
        Param("walls", bool, "surround the floor with walls, without a scene", default=True, ref_ok=False),
        Param(
            "start",
            list,
            "the base's initial [x, y, yaw] (m, m, rad), unless the scene has a start",
            default=[0.0, 0.0, 0.0],
            ref_ok=False,
            check=check_pose,
        ),
        Param(
            "scene",
            str,
            "a scene file or a bundled scene's name; it gives the floor and the walls",
            default=None,
            ref_ok=False,
            check=check_scene,
        ),
        Param(
            "fidelity",
            str,
            "dynamic: the physics engine integrates the robot; kinematic: it follows its paths, "
            "stopping on contact (faster, for sweeps of many episodes)",
            default="dynamic",
            choices=FIDELITIES,
            ref_ok=False,
        ),
    ),
    doc="DARKO (omnidirectional base, Panda arm, LiDAR, wrist RGB-D camera) in pybullet",
)
