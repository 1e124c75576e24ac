"""No planned view looks across the robot's own base: (CH, EE) pairs rendered with the robot put there.

In the generated home gen-e1052-r4 a book stands on the bottom board of a shelf. The search's one
view of that board (the camera 0.4 m up before the shelf, looking in) was taken from a base
standing beside the camera: a third of the image was DARKO's chassis, the book behind it, and
the search went on unseen. Here that view is offered from that CH pose and from another, and
every pair of the shelf's inside plan is rendered with the robot at its CH pose and IK solution;
the points a view was chosen for are looked up in the segmentation: few may show the robot.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from godhs_bt.planning.own_base import BASE_HIDES_MAX

from .test_inspect import MIN_PIXELS

HOME = Path(__file__).resolve().parents[2] / "sim" / "generated" / "gen-e1052-r4.yaml"
# The share of a view's points the robot may cover in its image: the base's own test (with
# room for the arm's links, which it does not test, and the pixel grid).
ROBOT_MAX = BASE_HIDES_MAX + 0.1


def _robot_share(images, body: int, points: np.ndarray) -> float:
    """Of ``points`` inside the image, the share whose pixel shows the robot's body."""
    fx, fy, cx, cy = images.intrinsics
    optical = (np.linalg.inv(images.world_from_optical) @ np.column_stack([points, np.ones(len(points))]).T).T
    z = optical[:, 2]
    u = np.round(fx * optical[:, 0] / z + cx).astype(int)
    v = np.round(fy * optical[:, 1] / z + cy).astype(int)
    height, width = images.segmentation.shape
    inside = (z > 0) & (u >= 0) & (u < width) & (v >= 0) & (v < height)
    if not inside.any():
        return 0.0
    return float(np.mean(images.segmentation[v[inside], u[inside]] == body))


def test_the_view_of_the_bottom_board_is_taken_from_where_the_base_does_not_hide_the_book() -> None:
    import math

    from godhs_bt.caches import Caches
    from godhs_bt.mapping.floor import floor_grid
    from godhs_bt.planning.chassis import CHPose, FreeSpace
    from godhs_bt.planning.chassis_plan import CHPlanner
    from godhs_bt.planning.clouds import carrier_cloud
    from godhs_bt.planning.features import predict_feature_map
    from godhs_bt.planning.inspection import InspectionOptions, feature_occluder
    from godhs_bt.planning.viewpoints import CameraModel, EEPose, feature_in_view
    from godhs_bt.sim.scene import load_scene
    from godhs_bt.sim.world import DarkoWorld

    kinematics, reach = Caches().robot_model()
    config = kinematics.config
    options = InspectionOptions(CameraModel.from_config(config))
    arm = kinematics.with_base_locked((0.0, 0.0, 0.0))
    view = EEPose(3.63, 2.92, 0.4, 0.0, 0.0, math.radians(-1.0))
    beside = CHPose(3.769, 2.385, -1.509)  # where the search's base stood, its body in the view
    other = CHPose(3.435, 3.448, 2.937)
    with DarkoWorld(scene=load_scene(HOME), fidelity="kinematic") as world:
        free = FreeSpace(grid=floor_grid(world.floor_map(0.05)))
        cloud = carrier_cloud(world, "shelf_2")
        inside = predict_feature_map("inside", cloud.points, cloud.footprint, cloud.box)
        in_view = np.flatnonzero(feature_in_view(inside, options.camera, [view.matrix()])[0])
        occluder = feature_occluder(cloud, "inside", options.voxel_m)
        sight = inside.points[in_view[occluder.unoccluded(view.position, inside.points[in_view], False)]]
        planner = CHPlanner(
            cloud.footprint, free, kinematics, reach, options.chassis, cloud.occupied_points, cloud.points,
            ([beside, other], 2), "shelf_2", cloud.box,
        )  # fmt: skip
        assert planner.add([view], [sight]) == []
        plan = planner.plan()
        assert plan.poses == [other]
        ((_, q),) = plan.assignments[0]
        world.robot.reset_joints(config.base.joints, other.as_tuple())
        world.robot.reset_joints(arm.joint_names, q)
        images = world.capture()
        books = [body for body, kind in world.scene_model.item_types.items() if kind == "novel"]
        assert _robot_share(images, world.robot.body, sight) <= ROBOT_MAX
        assert np.isin(images.segmentation, books).sum() >= MIN_PIXELS


def test_no_view_of_a_shelfs_inside_looks_across_the_robots_own_base() -> None:
    from godhs_bt.caches import Caches
    from godhs_bt.mapping.floor import floor_grid
    from godhs_bt.planning.chassis import FreeSpace
    from godhs_bt.planning.clouds import carrier_cloud
    from godhs_bt.planning.inspection import InspectionOptions, plan_feature
    from godhs_bt.planning.viewpoints import CameraModel
    from godhs_bt.sim.scene import load_scene
    from godhs_bt.sim.world import DarkoWorld

    kinematics, reach = Caches().robot_model()
    config = kinematics.config
    options = InspectionOptions(CameraModel.from_config(config))
    arm = kinematics.with_base_locked((0.0, 0.0, 0.0))
    with DarkoWorld(scene=load_scene(HOME), fidelity="kinematic") as world:
        free = FreeSpace(grid=floor_grid(world.floor_map(0.05)))
        plan = plan_feature(
            carrier_cloud(world, "shelf_2"), "inside", free, kinematics, reach, options, free.grid
        )
        assert plan.ee.feature_map is not None
        shares = []
        for ch, pairs in zip(plan.ch.poses, plan.ch.assignments, strict=True):
            for ee, q in pairs:
                assert q is not None
                world.robot.reset_joints(config.base.joints, ch.as_tuple())
                world.robot.reset_joints(arm.joint_names, q)
                images = world.capture()
                shares.append(
                    _robot_share(images, world.robot.body, plan.ee.feature_map.points[plan.ee.seen[ee]])
                )
    assert shares, "the plan has no view"
    assert max(shares) <= ROBOT_MAX, f"the robot covers {max(shares):.0%} of what a view was chosen to see"
