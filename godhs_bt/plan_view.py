"""``godhs-bt plan show --scene S --carrier ID --feature F --png OUT``: one feature's plan, drawn.

The planner runs as the tree's planning behaviours do (the carrier's model surfaces, the scene's
floor plan, the darko.yaml camera; an inside behind a door or drawer with it opened first, as
trees/inspect.yaml does), and the picture shows it from above and from the side: the carrier
cloud (grey), the feature map (orange), the EE poses as camera frusta (their field of view out
to the planning depth, blue), the CH poses as the base's rectangle with an arrow for its heading
(green), and both tours of the chosen order: the CH tour from the start in front of the carrier
(green line) and the EE tour at each CH pose (blue line). matplotlib is imported here only.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from godhs_bt.errors import GodhsError
from godhs_bt.vocabulary import FEATURES, POSE_ORDERS


def open_to_plan(world: Any, carrier: str) -> None:
    """Open ``carrier``'s door or drawer in ``world``, advancing it until done (at most 600 ticks).

    Raises:
        GodhsError: it did not open, with the world's reason.
    """
    from godhs_bt.capabilities import MotionState

    motion = world.open_carrier(carrier)
    for _ in range(600):
        if motion.state.done:
            break
        world.advance()
    if motion.state is not MotionState.SUCCEEDED:
        raise GodhsError(f"could not open {carrier} to plan its inside: {motion.reason}")


def plan(scene: str, carrier: str, feature: str, order: str = "both") -> dict[str, Any]:
    """Plan ``feature`` of ``carrier`` in ``scene``: the cloud, the feature map, the ordered steps.

    Raises:
        GodhsError: an unknown scene, carrier, feature or order, or a feature the planner cannot
            plan (a feature the carrier's model lacks, none seen, none reached), with why.
    """
    if feature not in FEATURES:
        raise GodhsError(f"unknown feature '{feature}'", choices=FEATURES)
    from godhs_bt.caches import Caches
    from godhs_bt.mapping.floor import floor_grid
    from godhs_bt.navigation.routes import route_distances
    from godhs_bt.planning.chassis import FreeSpace
    from godhs_bt.planning.clouds import carrier_cloud
    from godhs_bt.planning.inspection import (
        InspectionOptions,
        camera_distances,
        plan_feature,
        sort_plan,
    )
    from godhs_bt.planning.viewpoints import CameraModel
    from godhs_bt.sim.route import approach
    from godhs_bt.sim.scene import load_scene, resolve_scene_path
    from godhs_bt.sim.world import DarkoWorld

    if order not in POSE_ORDERS:
        raise GodhsError(f"unknown pose order '{order}'", choices=POSE_ORDERS)
    loaded = load_scene(resolve_scene_path(scene))
    caches = Caches()
    kinematics, reach = caches.robot_model()
    options = InspectionOptions(CameraModel.from_config(kinematics.config))
    with DarkoWorld(scene=loaded, fidelity="kinematic") as world:
        cloud = carrier_cloud(world, carrier)
        start = approach(loaded.carrier(carrier), 1.2)
        if feature == "inside" and cloud.box is not None and cloud.box.opening:
            # The robot opens it from in front, put there at once: only the open door matters here.
            world.robot.reset_joints(world.robot.config.base.joints, (start[0], start[1], 0.0))
            open_to_plan(world, carrier)
            cloud = carrier_cloud(world, carrier)
        floor = world.floor_map(0.05)
        grid = floor_grid(floor)
        # The scene's other carriers by name: a feature with no free CH pose says which take its floor.
        others = {other.id: other.footprint() for other in loaded.carriers if other.id != carrier}
        free = FreeSpace(grid=grid, occupants=others)
        result = plan_feature(cloud, feature, free, kinematics, reach, options, floor=grid)
        distances = route_distances(floor, cloud, caches=caches)
        steps = sort_plan(
            result, order, (*start, 0.0), tuple(cloud.centroid_xy), distances, camera_distances(kinematics)
        )
    return {
        "cloud": cloud,
        "plan": result,
        "steps": steps,
        "start": start,
        "order": order,
        "camera": options.camera,
    }


def draw(scene: str, carrier: str, feature: str, png: str | Path, order: str = "both") -> Path:
    """Plan and draw ``feature`` of ``carrier`` into ``png`` (see the module docstring); returns its path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    planned = plan(scene, carrier, feature, order)
    cloud, result, steps, camera = planned["cloud"], planned["plan"], planned["steps"], planned["camera"]
    from godhs_bt.robots.config import load_robot_config

    length, width = load_robot_config().base.footprint_m
    figure, (top, side) = plt.subplots(1, 2, figsize=(14, 6))
    points = cloud.points[:: max(1, len(cloud.points) // 20000)]
    top.scatter(points[:, 0], points[:, 1], s=0.2, c="0.6", label="carrier cloud M_C")
    side.scatter(points[:, 0], points[:, 2], s=0.2, c="0.6")
    fm = result.feature_map.points
    top.scatter(fm[:, 0], fm[:, 1], s=1.0, c="tab:orange", label=f"feature map M_F ({feature})")
    side.scatter(fm[:, 0], fm[:, 2], s=1.0, c="tab:orange")
    depth = camera.max_depth_m
    for step in steps:
        for _, pose, _ in step.ee:
            for view, (a, b) in ((top, (0, 1)), (side, (0, 2))):
                corners = _frustum(pose, camera, depth)
                origin = pose.position
                for corner in corners:
                    view.plot([origin[a], corner[a]], [origin[b], corner[b]], c="tab:blue", lw=0.5, alpha=0.5)
                view.plot(*corners[[0, 1, 2, 3, 0]][:, [a, b]].T, c="tab:blue", lw=0.5, alpha=0.5)
        ee = np.array([pose.position for _, pose, _ in step.ee])
        top.plot(ee[:, 0], ee[:, 1], "-o", c="tab:blue", ms=3, lw=1.2)
        side.plot(ee[:, 0], ee[:, 2], "-o", c="tab:blue", ms=3, lw=1.2)
        ch = step.ch
        cos, sin = math.cos(ch.theta), math.sin(ch.theta)
        rectangle = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1], [-1, -1]]) * (length / 2, width / 2)
        outline = rectangle @ np.array([[cos, sin], [-sin, cos]]) + (ch.x, ch.y)
        top.plot(outline[:, 0], outline[:, 1], c="tab:green", lw=1.0)
        top.arrow(ch.x, ch.y, 0.3 * cos, 0.3 * sin, width=0.01, color="tab:green")
    tour = np.array([planned["start"][:2], *[(s.ch.x, s.ch.y) for s in steps]])
    top.plot(tour[:, 0], tour[:, 1], "--", c="tab:green", lw=1.2, label="CH tour (from the start)")
    top.plot([], [], "-o", c="tab:blue", ms=3, label="EE poses (frusta) and EE tours")
    top.set_title(f"{carrier} {feature}: top view, order {order}")
    side.set_title(f"side view (x, z): {len(steps)} CH poses, {sum(len(s.ee) for s in steps)} EE poses, "
                   f"coverage {result.coverage:.0%}")  # fmt: skip
    for view, labels in ((top, ("x [m]", "y [m]")), (side, ("x [m]", "z [m]"))):
        view.set_aspect("equal")
        view.set_xlabel(labels[0])
        view.set_ylabel(labels[1])
    top.legend(loc="upper left", fontsize=7)
    out = Path(png)
    out.parent.mkdir(parents=True, exist_ok=True)
    figure.tight_layout()
    figure.savefig(out, dpi=110)
    plt.close(figure)
    return out


def _frustum(pose: Any, camera: Any, depth_m: float) -> Any:
    """The four far corners of the camera's field of view at ``depth_m``, 4 x 3 world points [m]."""
    import numpy as np

    half_h = math.tan(math.radians(camera.horizontal_fov_deg) / 2) * depth_m
    half_v = math.tan(math.radians(camera.vertical_fov_deg) / 2) * depth_m
    # The optical frame: +z out of the lens, +x right, +y down the image.
    local = np.array([[-half_h, -half_v, depth_m], [half_h, -half_v, depth_m], [half_h, half_v, depth_m],
                      [-half_h, half_v, depth_m]])  # fmt: skip
    matrix = pose.matrix()
    return local @ matrix[:3, :3].T + matrix[:3, 3]


__all__ = ["FEATURES", "draw", "plan"]
