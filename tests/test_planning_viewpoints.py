"""DetermineEEPoses: the chosen EE poses see what they claim, checked without the planner's own tests."""

from __future__ import annotations

import math

import numpy as np
import pytest

from godhs_bt.catalogue import CarrierBox
from godhs_bt.planning.errors import ViewpointError
from godhs_bt.planning.features import FootprintGrid, box_cloud, predict_feature_map
from godhs_bt.planning.viewpoint_cover import ViewpointOptions, determine_ee_poses
from godhs_bt.planning.viewpoints import CameraModel, EEPose, Occluder, map_columns
from godhs_bt.robots.config import load_robot_config

CONFIG = load_robot_config()
# The GODHS code's narrower field of view and a short depth range, so that one pose is not enough.
CAMERA = CameraModel(60.0, 33.75, CONFIG.camera.near_m, 1.0)
TABLE = ((1.0, 2.0, 0.0), (2.2, 2.8, 0.75))


def _inside_box(points: np.ndarray, low, high, margin: float = 1e-3) -> np.ndarray:
    return np.all((points > np.add(low, margin)) & (points < np.subtract(high, margin)), axis=-1)


def _independently_seen(pose: EEPose, point: np.ndarray, boxes) -> bool:
    """The pinhole frustum, the depth range and a sampled segment clear of every solid box."""
    optical = np.linalg.inv(pose.matrix()) @ np.append(point, 1.0)
    x, y, z = optical[:3]
    in_fov = (
        z > 0 and abs(x / z) < math.tan(math.radians(30)) and abs(y / z) < math.tan(math.radians(33.75 / 2))
    )
    in_range = CAMERA.near_m <= z <= CAMERA.max_depth_m
    # The segment up to 1 cm before the point (the point is on a box's face).
    distance = float(np.linalg.norm(point - pose.position))
    steps = np.linspace(0.0, 1.0 - 0.01 / distance, 400)[:, None]
    segment = pose.position + steps * (point - pose.position)
    clear = not any(_inside_box(segment, low, high).any() for low, high in boxes)
    return bool(in_fov and in_range and clear)


def test_the_top_of_a_box_is_covered_and_every_covered_point_is_truly_seen() -> None:
    cloud = box_cloud(*TABLE, spacing_m=0.01)
    top = predict_feature_map("top", cloud, FootprintGrid.from_points(cloud, 0.05))
    plan = determine_ee_poses(top, CAMERA, Occluder(cloud))
    assert plan.complete and not plan.reason
    assert plan.share >= 0.95
    assert len(plan.poses) > 1  # the narrow camera needs several views
    union = np.zeros(len(top), dtype=bool)
    for pose, seen in zip(plan.poses, plan.seen, strict=True):
        union[seen] = True
        for index in seen:
            assert _independently_seen(pose, top.points[index], [TABLE]), (pose, top.points[index])
    assert np.array_equal(union, plan.covered)
    assert plan.share == pytest.approx(union.mean())


def test_a_panel_on_the_table_hides_what_is_behind_it() -> None:
    panel = ((1.55, 2.0, 0.75), (1.65, 2.8, 1.5))  # a 10 cm board across the table, 0.75 m tall
    cloud = np.concatenate([box_cloud(*TABLE, spacing_m=0.01), box_cloud(*panel, spacing_m=0.01)])
    top = predict_feature_map("top", cloud, FootprintGrid.from_points(cloud, 0.05))
    plan = determine_ee_poses(top, CAMERA, Occluder(cloud), ViewpointOptions(target_share=0.9))
    assert plan.stats["unoccluded_pairs"] < plan.stats["in_view_pairs"]
    # Both halves of the table are seen, each from its own side of the panel.
    assert top.points[plan.covered, 0].min() < 1.3 and top.points[plan.covered, 0].max() > 1.9
    for pose, seen in zip(plan.poses, plan.seen, strict=True):
        for index in seen:
            assert _independently_seen(pose, top.points[index], [TABLE, panel]), (pose, top.points[index])


def test_a_wall_of_the_map_hides_the_carrier_from_the_room_behind_it() -> None:
    # A cabinet's cloud seen from the front only (no points on its back), a wall 5 cm behind
    # it: from behind the wall, its open inside is not in sight; from the front it is.
    cloud = box_cloud((1.0, 1.0, 0.0), (1.6, 1.8, 0.9), spacing_m=0.01)
    cloud = cloud[cloud[:, 0] < 1.59]  # the back face, never seen
    occupied = np.zeros((60, 60), dtype=bool)
    occupied[33, :] = True  # the wall at x = 1.65 to 1.70 m
    inside = np.array([[1.3, 1.4, 0.5]])
    around = inside[:, :2]
    columns = map_columns(occupied, (0, 0), 0.05, around, within_m=2.0)
    assert np.all(columns[2] == 2.5)  # no known height: as high as a wall
    occluder = Occluder(cloud, columns=columns)
    front, behind = np.array([0.3, 1.4, 0.5]), np.array([2.3, 1.4, 0.5])
    assert not occluder.unoccluded(behind, inside, on_surface=False)[0]
    assert Occluder(cloud).unoccluded(behind, inside, on_surface=False)[0]  # the cloud alone lets it through
    # A low carrier of known height hides nothing above it.
    tops = np.full(occupied.shape, np.nan)
    tops[33, :] = 0.3
    low = Occluder(cloud, columns=map_columns(occupied, (0, 0), 0.05, around, 2.0, tops))
    assert low.unoccluded(behind, inside, on_surface=False)[0]
    # From this side of the wall, a point before the cabinet's front is in sight.
    assert occluder.unoccluded(front, np.array([[0.9, 1.4, 0.5]]), on_surface=False)[0]


def test_the_ee_pose_looks_along_the_papers_view_direction() -> None:
    pose = EEPose(1.0, 2.0, 1.2, 0.0, math.radians(-30), math.radians(120))
    matrix = pose.matrix()
    np.testing.assert_allclose(matrix[:3, 2], pose.view_direction, atol=1e-12)
    np.testing.assert_allclose(matrix[:3, :3].T @ matrix[:3, :3], np.eye(3), atol=1e-12)
    assert matrix[2, 0] == pytest.approx(0.0, abs=1e-12)  # roll 0: the image's x axis is level
    assert matrix[2, 1] < 0  # the image's y axis points down


def test_a_closed_cabinet_inside_is_seen_by_no_pose() -> None:
    cabinet = CarrierBox((0.0, 0.0), 0.0, (0.6, 0.8, 0.9), opening="door")
    cloud = box_cloud((-0.3, -0.4, 0.0), (0.3, 0.4, 0.9), 0.01)  # the door closed: every face
    inside = predict_feature_map("inside", cloud, FootprintGrid.from_points(cloud, 0.05), cabinet)
    with pytest.raises(
        ViewpointError, match=r"no EE pose sees any of the .* points of feature 'inside'.*occluded"
    ):
        determine_ee_poses(inside, CAMERA, Occluder(cloud))


def test_an_open_cabinet_is_seen_through_its_front() -> None:
    cabinet = CarrierBox((0.0, 0.0), 0.0, (0.6, 0.8, 0.9), opening="door")
    faces = ("-x", "+y", "-y", "+z", "-z")  # no front: the door is open
    cloud = box_cloud((-0.3, -0.4, 0.0), (0.3, 0.4, 0.9), 0.01, faces=faces)
    inside = predict_feature_map("inside", cloud, FootprintGrid.from_points(cloud, 0.05), cabinet, step_m=0.1)
    plan = determine_ee_poses(inside, CAMERA, Occluder(cloud), ViewpointOptions(target_share=0.6))
    assert plan.poses
    assert all(pose.x > 0.3 for pose in plan.poses)  # every view is from the front


def test_an_unreachable_share_is_reported_not_hidden() -> None:
    cloud = box_cloud(*TABLE, spacing_m=0.01)
    bottom = predict_feature_map("bottom", cloud, FootprintGrid.from_points(cloud, 0.05))
    plan = determine_ee_poses(bottom, CAMERA, Occluder(cloud))  # a solid box hides its bottom
    assert not plan.complete
    assert "below the 95% asked" in plan.reason and "no candidate sees" in plan.reason


def test_bad_options_name_what_is_wrong() -> None:
    with pytest.raises(ViewpointError, match="target_share must be in"):
        ViewpointOptions(target_share=1.5)
    with pytest.raises(ViewpointError, match="heights_m must list"):
        ViewpointOptions(heights_m=())
    with pytest.raises(ViewpointError, match="horizontal_fov_deg must be in"):
        CameraModel(0.0, 30.0, 0.1, 1.0)


def test_the_lazy_cover_chooses_as_a_greedy_cover_over_the_full_visibility_matrix() -> None:
    from godhs_bt.planning.viewpoint_cover import candidate_ee_poses, visibility

    panel = ((1.55, 2.0, 0.75), (1.65, 2.8, 1.5))
    cloud = np.concatenate([box_cloud(*TABLE, spacing_m=0.01), box_cloud(*panel, spacing_m=0.01)])
    top = predict_feature_map("top", cloud, FootprintGrid.from_points(cloud, 0.05))
    options = ViewpointOptions(target_share=0.9)
    occluder = Occluder(cloud)
    plan = determine_ee_poses(top, CAMERA, occluder, options)
    candidates = candidate_ee_poses(top, options)
    seen, stats = visibility(top, candidates, CAMERA, occluder)
    covered, chosen = np.zeros(len(top), dtype=bool), []
    while covered.mean() < 0.9:
        gains = (seen & ~covered).sum(axis=1)
        chosen.append(int(np.argmax(gains)))
        covered |= seen[chosen[-1]]
    assert plan.poses == [candidates[i] for i in chosen]
    assert plan.stats["ray_cast_pairs"] < stats["in_view_pairs"]


def test_a_refused_pose_is_replaced_by_the_next_best_candidates_for_what_only_it_saw() -> None:
    cloud = box_cloud(*TABLE, spacing_m=0.01)
    top = predict_feature_map("top", cloud, FootprintGrid.from_points(cloud, 0.05))
    plan = determine_ee_poses(top, CAMERA, Occluder(cloud))
    first = list(plan.poses)
    replaced = plan.copy()
    added = replaced.replace([0])
    # The original plan is left as it was.
    assert plan.poses == first and not plan.refused
    assert added and all(index >= len(first) for index in added)
    assert replaced.refused == {0} and first[0] not in replaced.poses[len(first) :]
    union = np.zeros(len(top), dtype=bool)
    for index, seen in enumerate(replaced.seen):
        if index != 0:
            union[seen] = True
    assert np.array_equal(union, replaced.covered) and replaced.share >= 0.95
    # Marking without covering again only takes the refused pose's points away.
    marked = plan.copy()
    assert marked.replace([0], cover=False) == [] and marked.share < plan.share


def test_a_deep_open_tray_is_seen_from_over_it_and_a_tall_inside_looking_up() -> None:
    from godhs_bt.planning.features import FeatureMap

    # A tray 0.7 m deep, open at the top: from beside it, its walls hide its bottom half, and
    # from its standoff ring its bottom lies beyond the 1 m depth range.
    low, high = (0.0, 0.0, 0.1), (0.4, 0.8, 0.8)
    cloud = box_cloud(low, high, 0.01, faces=("-x", "+x", "-y", "+y", "-z"))
    axes = [np.arange(a + 0.05, b, 0.1) for a, b in zip(low, high, strict=True)]
    grid = np.stack(np.meshgrid(*axes), -1)
    tray = FeatureMap("inside", grid.reshape(-1, 3), np.tile([0.0, 0.0, 1.0], (grid.size // 3, 1)))
    plan = determine_ee_poses(tray, CAMERA, Occluder(cloud), ViewpointOptions(target_share=0.9))
    assert plan.complete
    assert any(0 < p.x < 0.4 and 0 < p.y < 0.8 and p.z > 0.8 for p in plan.poses)
    outside = ViewpointOptions(target_share=0.9, over_top_m=())
    assert determine_ee_poses(tray, CAMERA, Occluder(cloud), outside).share < 0.9
    # A shelf's level 1.4..1.8 m up, above every camera but 1.6 and 1.9 m, which the arm
    # does not reach: seen from 1.3 m looking up.
    shelf = FeatureMap("inside", tray.points + np.array([0.0, 0.0, 1.0]), tray.normals)
    reachable = ViewpointOptions(heights_m=(0.7, 1.0, 1.3), target_share=0.5)
    plan = determine_ee_poses(shelf, CAMERA, None, reachable)
    assert plan.complete and all(p.theta > 0 for p in plan.poses)


def test_every_point_inside_an_open_cabinet_is_in_sight_straight_out_of_its_front() -> None:
    # The inside's samples keep off the walls: none lies in the occluder's voxel cubes of a wall,
    # where no ray from anywhere would reach it.
    from godhs_bt.planning.features import INSIDE_CLEARANCE_M

    cabinet = CarrierBox((0.0, 0.0), 0.0, (0.6, 0.8, 0.9), opening="door")
    faces = ("-x", "+y", "-y", "+z", "-z")
    # Both faces of its 2 cm panels, as the scenes' model surfaces.
    outer = box_cloud((-0.3, -0.4, 0.0), (0.3, 0.4, 0.9), 0.01, faces=faces)
    inner = box_cloud((-0.28, -0.38, 0.02), (0.3, 0.38, 0.88), 0.01, faces=faces)
    cloud = np.concatenate([outer, inner])
    inside = predict_feature_map("inside", cloud, FootprintGrid.from_points(cloud, 0.05), cabinet)
    local = np.abs(inside.points - (0.0, 0.0, 0.45))
    assert (local[:, 1] <= 0.4 - 0.02 - INSIDE_CLEARANCE_M + 1e-9).all()
    assert (local[:, 2] <= 0.45 - 0.02 - INSIDE_CLEARANCE_M + 1e-9).all()
    in_front = inside.points * (0.0, 1.0, 1.0) + (0.6, 0.0, 0.0)
    assert Occluder(cloud).unoccluded(in_front, inside.points, on_surface=False).all()


def test_pose_matrices_are_the_poses_matrices() -> None:
    from godhs_bt.planning.viewpoints import pose_matrices

    rng = np.random.default_rng(3)
    poses = [EEPose(*rng.uniform(-2, 2, 3), *rng.uniform(-math.pi, math.pi, 3)) for _ in range(20)]
    np.testing.assert_allclose(pose_matrices(poses), [p.matrix() for p in poses], atol=1e-12)


def test_a_top_is_not_seen_through_its_board_from_below() -> None:
    # A 2 cm board: a camera under it looking up would see its top within the occlusion test's
    # surface tolerance (two voxels), but a surface is seen only from the side it faces.
    from godhs_bt.planning.viewpoints import feature_in_view

    cloud = box_cloud((0.0, 0.0, 0.98), (0.6, 0.6, 1.0), 0.01)
    top = predict_feature_map("top", cloud, FootprintGrid.from_points(cloud, 0.05))
    below = EEPose(0.3, -0.3, 0.5, 0.0, math.radians(40), math.pi / 2)
    above = EEPose(0.3, -0.3, 1.5, 0.0, math.radians(-40), math.pi / 2)
    assert CAMERA.in_view(below, top.points).any()
    assert not feature_in_view(top, CAMERA, [below.matrix()]).any()
    assert feature_in_view(top, CAMERA, [above.matrix()]).any()


def test_the_floor_beside_a_carrier_gets_views_from_over_it_looking_out() -> None:
    from godhs_bt.planning.viewpoint_cover import candidate_ee_poses

    # A bathtub's ends run along walls, where the rings round its sides stand: seen from over it.
    tub = CarrierBox((0.0, 0.0), 0.0, (1.7, 0.75, 0.55))
    cloud = box_cloud((-0.85, -0.375, 0.0), (0.85, 0.375, 0.55), 0.02)
    sides = predict_feature_map("sides", cloud, FootprintGrid.from_points(cloud, 0.05), tub)
    over = [p for p in candidate_ee_poses(sides, ViewpointOptions()) if abs(p.x) < 0.85 and abs(p.y) < 0.375]
    outward = [p for p in over if p.y * math.sin(p.psi) > 0]
    assert over and outward
