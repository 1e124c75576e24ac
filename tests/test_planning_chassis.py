"""DetermineCHPoses: free chassis poses round a carrier that reach its EE poses, verified by IK."""

from __future__ import annotations

import math

import numpy as np
import pytest

from godhs_bt.planning.chassis import ArmReach, ChassisOptions, FreeSpace, base_footprint_points
from godhs_bt.planning.chassis_candidates import free_ch_candidates
from godhs_bt.planning.chassis_plan import determine_ch_poses
from godhs_bt.planning.errors import ChassisError
from godhs_bt.planning.features import FootprintGrid, box_cloud, predict_feature_map
from godhs_bt.planning.ik import pose_error
from godhs_bt.planning.kinematics import Kinematics
from godhs_bt.planning.viewpoint_cover import ViewpointOptions, determine_ee_poses
from godhs_bt.planning.viewpoints import CameraModel, EEPose, Occluder
from godhs_bt.robots.config import load_robot_config

CONFIG = load_robot_config()
TABLE = ((1.0, 2.0, 0.0), (2.2, 2.8, 0.75))
# The heights DARKO reaches from anywhere round a table, and the ring over the top nearest its
# edge; higher ones, and ones further in, are the reach test's to drop.
LOW = ViewpointOptions(heights_m=(0.4, 0.7, 1.0, 1.3), over_top_m=(0.25,))
ROOM = np.array([[-2.0, -2.0], [6.0, -2.0], [6.0, 6.0], [-2.0, 6.0]])


@pytest.fixture(scope="module")
def kinematics() -> Kinematics:
    return Kinematics(CONFIG)


@pytest.fixture(scope="module")
def reach(kinematics) -> ArmReach:
    return ArmReach.from_kinematics(kinematics)


@pytest.fixture(scope="module")
def table() -> tuple[np.ndarray, FootprintGrid]:
    cloud = box_cloud(*TABLE, spacing_m=0.01)
    return cloud, FootprintGrid.from_points(cloud, 0.05)


def _free_grid(low, high, walls=()) -> FootprintGrid:
    """Free floor over the box (low, high), less the wall boxes ((x0, y0), (x1, y1))."""
    resolution = 0.05
    shape = (round((high[0] - low[0]) / resolution), round((high[1] - low[1]) / resolution))
    grid = FootprintGrid(np.ones(shape, dtype=bool), low, resolution)
    centres = grid.center_of(np.argwhere(grid.cells))
    cells = grid.cells.copy()
    for (x0, y0), (x1, y1) in walls:
        inside = (centres[:, 0] > x0) & (centres[:, 0] < x1) & (centres[:, 1] > y0) & (centres[:, 1] < y1)
        cells[tuple(np.argwhere(grid.cells)[inside].T)] = False
    return FootprintGrid(cells, low, resolution)


def test_every_ee_pose_of_the_table_top_is_reached_by_a_free_ch_pose_verified_by_ik(
    kinematics, reach, table
) -> None:
    cloud, grid = table
    top = predict_feature_map("top", cloud, grid)
    ee = determine_ee_poses(top, CameraModel(60.0, 33.75, CONFIG.camera.near_m, 1.0), Occluder(cloud), LOW)
    free = FreeSpace(polygon=ROOM)
    plan = determine_ch_poses(ee.poses, grid, free, kinematics, reach)
    assert plan.complete, plan.unreached
    assigned = sorted(index for pairs in plan.assignments for index, _ in pairs)
    assert assigned == list(range(len(ee.poses)))  # each EE pose once
    for ch, pairs in zip(plan.poses, plan.assignments, strict=True):
        footprint = base_footprint_points(ch, CONFIG.base.footprint_m, 0.0, 0.05)
        assert free.is_free(footprint).all() and not grid.covers(footprint).any()
        arm = kinematics.with_base_locked(ch.as_tuple())
        for index, q in pairs:
            assert q is not None
            position, orientation = pose_error(
                arm.frame_pose(q, CONFIG.camera.frame), ee.poses[index].matrix()
            )
            assert position <= 1e-3 and orientation <= math.radians(0.5)
            for name in CONFIG.arm.joints:
                low, high = arm.joint_limits(name)
                assert low <= q[arm.q_index(name)] <= high


def test_one_ee_pose_beyond_the_front_is_reached_from_the_front_with_the_arm_towards_the_table(
    kinematics, reach, table
) -> None:
    _, grid = table
    pose = EEPose(2.5, 2.4, 1.0, 0.0, math.radians(-40), math.pi)  # 0.3 m in front of x = 2.2, looking back
    plan = determine_ch_poses([pose], grid, FreeSpace(polygon=ROOM), kinematics, reach)
    assert len(plan.poses) == 1
    ch = plan.poses[0]
    assert ch.x > 2.2 + CONFIG.base.footprint_m[0] / 2
    # The arm is mounted facing the base's -x: backing up to the table means yaw 0.
    assert math.cos(ch.theta) == pytest.approx(1.0, abs=0.1)


def test_a_table_in_a_corner_is_reached_from_its_free_sides(kinematics, reach, table) -> None:
    cloud, grid = table
    # Walls right against the table's -x and -y sides.
    free_grid = _free_grid(
        (-1.0, -1.0), (6.0, 6.0), walls=[((-1.0, -1.0), (1.0, 6.0)), ((-1.0, -1.0), (6.0, 2.0))]
    )
    sides = predict_feature_map("top", cloud, grid)
    ee = determine_ee_poses(sides, CameraModel(60.0, 33.75, CONFIG.camera.near_m, 1.0), Occluder(cloud), LOW)
    plan = determine_ch_poses(ee.poses, grid, FreeSpace(grid=free_grid), kinematics, reach)
    assert plan.poses
    for ch in plan.poses:
        assert ch.x > 1.0 and ch.y > 2.0
        assert ch.x > 2.2 or ch.y > 2.8  # beside the table's free sides, not over it


def test_a_carrier_walled_in_on_all_sides_has_no_free_ch_pose(kinematics, reach, table) -> None:
    _, grid = table
    # A niche 20 cm wider than the table all round: narrower than the base.
    niche = _free_grid((0.8, 1.8), (2.4, 3.0))
    pose = EEPose(1.6, 2.4, 1.2, 0.0, math.radians(-80), 0.0)
    with pytest.raises(ChassisError, match=r"no free chassis pose around the carrier: all .* candidates"):
        determine_ch_poses([pose], grid, FreeSpace(grid=niche), kinematics, reach)


def test_an_ee_pose_out_of_reach_is_reported_and_none_in_reach_is_an_error(kinematics, reach, table) -> None:
    _, grid = table
    high = EEPose(1.6, 2.4, 3.0, 0.0, math.radians(-80), 0.0)
    reachable = EEPose(2.5, 2.4, 1.0, 0.0, math.radians(-40), math.pi)
    plan = determine_ch_poses([reachable, high], grid, FreeSpace(polygon=ROOM), kinematics, reach)
    assert not plan.complete
    assert list(plan.unreached) == [1]
    assert plan.unreached[1].startswith("out of reach")
    with pytest.raises(ChassisError, match="no free chassis pose reaches any of the 1 EE poses"):
        determine_ch_poses([high], grid, FreeSpace(polygon=ROOM), kinematics, reach)


def test_the_fast_test_alone_assigns_without_ik(kinematics, reach, table) -> None:
    _, grid = table
    pose = EEPose(2.5, 2.4, 1.0, 0.0, math.radians(-40), math.pi)
    plan = determine_ch_poses(
        [pose], grid, FreeSpace(polygon=ROOM), kinematics, reach, ChassisOptions(verify_ik=False)
    )
    assert plan.assignments == [[(0, None)]]


def test_the_floor_polygon_is_an_even_odd_test_and_bad_free_space_is_refused() -> None:
    l_shape = FreeSpace(polygon=np.array([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]], dtype=float))
    points = np.array([[0.5, 0.5], [1.5, 0.5], [0.5, 1.5], [1.5, 1.5], [3.0, 0.5]])
    assert l_shape.is_free(points).tolist() == [True, True, True, False, False]
    with pytest.raises(ChassisError, match="give exactly one"):
        FreeSpace()
    with pytest.raises(ChassisError, match="at least 3"):
        FreeSpace(polygon=np.zeros((2, 2)))


def test_the_reach_is_measured_to_the_wrist_below_the_kinematic_bound(kinematics, reach) -> None:
    arm = kinematics.with_base_locked((0.0, 0.0, 0.0))
    assert reach.max_reach_m <= arm.reach_bound("panda_joint1", "panda_link7")
    home = arm.q(dict(zip(CONFIG.arm.joints, CONFIG.arm.home, strict=True)))
    camera = arm.frame_pose(home, CONFIG.camera.frame)
    wrist = camera[:3, :3] @ np.array(reach.wrist_in_camera) + camera[:3, 3]
    np.testing.assert_allclose(wrist, arm.frame_pose(home, "panda_link7")[:3, 3], atol=1e-9)


def test_the_folded_arm_overhangs_the_rear_of_the_base_at_its_home_configuration(reach) -> None:
    overhang = reach.overhang
    assert overhang is not None
    rear = -CONFIG.base.footprint_m[0] / 2
    # The hand of the Panda, mounted at the rear facing backwards, 0.29 m past the edge, 1 m up.
    assert overhang.x_m[1] == pytest.approx(rear) and overhang.x_m[0] < rear - 0.25
    assert 1.0 < overhang.z_m[0] < overhang.z_m[1] < 1.4


def test_a_ch_pose_whose_folded_arm_would_be_in_a_tall_carrier_is_not_free(reach) -> None:
    # A tall cabinet and a low table of the same footprint: the arm's overhang, 1 m up, passes
    # over the table's top but not into the cabinet's front.
    low, high = (1.0, 2.0, 0.0), (2.2, 2.8, 0.0)
    free = FreeSpace(polygon=ROOM)
    # The base with its arm towards the carrier only (not turned along it where that is blocked).
    options = ChassisOptions(clearances_m=(0.05,), blocked_turns_rad=())
    counts = {}
    for name, height in (("table", 0.75), ("cabinet", 1.8)):
        cloud = box_cloud(low, (high[0], high[1], height), spacing_m=0.02)
        grid = FootprintGrid.from_points(cloud, 0.05)
        plain, _ = free_ch_candidates(grid, free, CONFIG, options)
        folded, _ = free_ch_candidates(grid, free, CONFIG, options, reach.overhang, cloud)
        counts[name] = (len(plain), len(folded))
    assert counts["table"][1] == counts["table"][0] > 0
    assert counts["cabinet"][1] == 0 < counts["cabinet"][0]


def test_a_pose_alone_is_reachable_above_the_table_but_not_at_the_floor(kinematics, reach, table) -> None:
    # The fast test passes both (the wrist is within reach of a shoulder); IK tells them apart.
    from godhs_bt.planning.chassis_candidates import reach_matrix
    from godhs_bt.planning.chassis_plan import CHPlanner

    cloud, grid = table
    planner = CHPlanner(grid, FreeSpace(polygon=ROOM), kinematics, reach, scene_points=cloud)
    above = EEPose(1.6, 1.8, 1.1, 0.0, math.radians(-60), math.pi / 2)
    at_floor = EEPose(1.6, 1.7, 0.2, 0.0, math.radians(-15), math.pi / 2)
    assert planner.reachable(above)
    assert reach_matrix([at_floor], planner.free_candidates, reach, planner.options)[0].any()
    assert not planner.reachable(at_floor)
    assert not planner.plan().poses  # tested alone: nothing kept in the plan


def test_a_ch_pose_outside_the_reach_of_a_route_from_the_robot_is_not_free(table) -> None:
    # An opened door across the one passage to the far side of a carrier: the CH poses there
    # could be stood in, but no route from where the robot stands ends there.
    _, grid = table
    free_all = FreeSpace(grid=_free_grid((-2.0, -2.0), (6.0, 6.0)))
    options = ChassisOptions(clearances_m=(0.05,))
    everywhere, _ = free_ch_candidates(grid, free_all, CONFIG, options)
    cells = np.zeros((160, 160), dtype=bool)
    cells[:, :80] = True  # y below 2 m, the table's near side
    near = FreeSpace(
        grid=_free_grid((-2.0, -2.0), (6.0, 6.0)), reachable=FootprintGrid(cells, (-2.0, -2.0), 0.05)
    )
    reachable, _ = free_ch_candidates(grid, near, CONFIG, options)
    assert any(pose.y > 2.0 for pose in everywhere)
    assert reachable and all(pose.y < 2.0 for pose in reachable)
    assert {pose.as_tuple() for pose in reachable} == {p.as_tuple() for p in everywhere if p.y < 2.0}


def test_where_the_floor_before_a_tall_carrier_is_too_shallow_the_base_stands_along_it(reach) -> None:
    # A fridge-high cabinet with 1.0 m of floor before its front (a galley): the base, 0.76 m
    # long with the folded hand 0.29 m past its rear at the cabinet's height, does not fit with
    # its arm towards the cabinet; turned along it, it does.
    cloud = box_cloud((1.0, 0.05, 0.0), (1.8, 0.75, 1.8), spacing_m=0.02)
    grid = FootprintGrid.from_points(cloud, 0.05)
    galley = FreeSpace(polygon=np.array([[-1.0, 0.0], [4.0, 0.0], [4.0, 1.75], [-1.0, 1.75]]))

    def before_the_front(options: ChassisOptions) -> list:
        poses, _ = free_ch_candidates(grid, galley, CONFIG, options, reach.overhang, cloud)
        return [pose for pose in poses if 1.0 < pose.x < 1.8]

    assert not before_the_front(ChassisOptions(blocked_turns_rad=()))
    turned = before_the_front(ChassisOptions())
    assert turned
    # Along the front (heading +-x), not facing away from it (+y).
    assert all(abs(math.sin(pose.theta)) < 0.1 for pose in turned)


def test_an_opened_door_leaves_candidates_before_the_front_between_its_leaves() -> None:
    # A wardrobe's carcass and two leaves swung out 1.2 m at its front corners: the ring round
    # the footprint's rectangle runs past the leaves' edges, out of the arm's reach of the
    # inside; the recess between the leaves has candidates facing the front.
    from godhs_bt.planning.chassis_candidates import candidate_ch_poses, recess_positions

    carcass = box_cloud((0.0, 0.0, 0.0), (1.2, 0.6, 2.0), spacing_m=0.02)
    leaves = [box_cloud((x0, 0.6, 0.0), (x0 + 0.02, 1.8, 2.0), spacing_m=0.02) for x0 in (0.0, 1.18)]
    opened = FootprintGrid.from_points(np.concatenate([carcass, *leaves]), 0.05)
    offset = 0.05 + CONFIG.base.footprint_m[0] / 2
    positions, inward = recess_positions(opened, offset, 0.1)
    # Between the leaves, the base's rear the ring's clearance before the front, facing it.
    front = (np.abs(positions[:, 0] - 0.6) < 0.2) & (np.abs(positions[:, 1] - (0.6 + offset)) < 0.1)
    assert front.any() and np.allclose(inward[front], [0.0, -1.0], atol=0.2)
    # Every one stands the ring's distance off the footprint.
    centres = opened.center_of(opened.occupied())
    gaps = np.linalg.norm(positions[:, None] - centres[None], axis=-1).min(axis=1)
    assert np.all(np.abs(gaps - offset) < 0.1)
    closed = FootprintGrid.from_points(carcass, 0.05)
    assert not len(recess_positions(closed, offset, 0.1)[0])
    options = ChassisOptions(spacing_m=0.1)
    ring = len(candidate_ch_poses(closed, CONFIG.base.footprint_m[0], options))
    assert len(candidate_ch_poses(opened, CONFIG.base.footprint_m[0], options)) > ring
