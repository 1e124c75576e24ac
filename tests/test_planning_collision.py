"""Self-collision and scene collision of DARKO's arm from its URDF's collision shapes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from godhs_bt.planning.chassis import ArmReach, ChassisOptions, CHPose, FreeSpace, scene_obstacles
from godhs_bt.planning.collision import SceneCollision, SceneObstacles, SelfCollision, collision_support
from godhs_bt.planning.features import FootprintGrid, box_cloud
from godhs_bt.planning.ik import IKOptions, IKSolver, pose_error
from godhs_bt.planning.kinematics import Kinematics
from godhs_bt.robots.config import load_robot_config

CONFIG = load_robot_config()
FRAME = CONFIG.camera.frame


@pytest.fixture(scope="module")
def arm() -> Kinematics:
    return Kinematics(CONFIG).with_base_locked((0.0, 0.0, 0.0))


def test_the_installed_pinocchio_tests_collisions() -> None:
    assert collision_support() == ""


def test_home_is_free_and_adjacent_links_are_not_tested(arm) -> None:
    checker = SelfCollision(arm)
    home = arm.q(dict(zip(CONFIG.arm.joints, CONFIG.arm.home, strict=True)))
    assert checker.colliding_pairs(home) == []
    tested = {
        (checker.geometry.geometryObjects[p.first].name, checker.geometry.geometryObjects[p.second].name)
        for p in checker.geometry.collisionPairs
    }
    assert ("panda_link1_0", "panda_link2_0") not in tested
    assert ("base_link_0", "panda_hand_0") in tested
    assert checker.disabled_at_home == [("panda_leftfinger_0", "panda_rightfinger_0")]


def test_the_hand_folded_into_the_base_collides(arm) -> None:
    checker = SelfCollision(arm)
    # Shoulder forward and down, elbow folded: the hand ends inside the base's box.
    values = dict(zip(CONFIG.arm.joints, (2.9, 1.6, 0.0, -0.5, 0.0, 1.5, 0.0), strict=True))
    pairs = checker.colliding_pairs(arm.q(values))
    assert any("base_link_0" in pair for pair in pairs), pairs


BASE = (0.5, -0.2, 0.3)


@pytest.fixture(scope="module")
def placed() -> Kinematics:
    return Kinematics(CONFIG).with_base_locked(BASE)


def _home(arm: Kinematics) -> np.ndarray:
    return arm.q(dict(zip(CONFIG.arm.joints, CONFIG.arm.home, strict=True)))


def _reaching(arm: Kinematics) -> np.ndarray:
    """A free configuration with the arm stretched out behind the base, the camera 0.6 m up."""
    values = dict(zip(CONFIG.arm.joints, (0.0, 0.6, 0.0, -1.6, 0.0, 2.2, 0.8), strict=True))
    return arm.q(values)


def _solver(arm: Kinematics, cloud: np.ndarray) -> IKSolver:
    scene = SceneCollision(arm, SceneObstacles.from_points(cloud, floor_xy=BASE[:2]))
    return IKSolver(arm, self_collision=SelfCollision(arm), scene_collision=scene)


def test_an_ik_target_with_the_hand_inside_a_box_is_rejected_for_the_scene(placed) -> None:
    target = placed.frame_pose(_reaching(placed), FRAME)
    centre = target[:3, 3]
    box = box_cloud(centre - 0.12, centre + 0.12, 0.01)
    result = _solver(placed, box).solve(target)
    assert not result.success
    assert result.scene_collision_checked and result.collision == "scene"
    assert "collides with the scene" in result.reason and "carrier" in result.reason, result.reason
    assert all(obstacle == "carrier" for _, obstacle in result.colliding_pairs)


def test_a_pose_in_free_space_passes_the_scene_test(placed) -> None:
    q = _reaching(placed)
    target = placed.frame_pose(q, FRAME)
    # A box 1.5 m to the side of the target: in the scene, nowhere near the arm.
    far = box_cloud(target[:3, 3] + (-0.2, 1.5, -0.2), target[:3, 3] + (0.2, 1.9, 0.2), 0.01)
    solver = _solver(placed, far)
    assert solver.scene_collision is not None and solver.scene_collision.colliding_pairs(q) == []
    result = solver.solve(target, paths_from=[_home(placed)])
    assert result.success, result.reason
    assert result.scene_collision_checked and result.collision == ""
    position, orientation = pose_error(placed.frame_pose(result.q, FRAME), target)
    assert position <= 1e-3 and orientation <= math.radians(0.5)


def test_a_straight_move_that_sweeps_through_the_carrier_is_rejected(placed) -> None:
    start = _home(placed)
    goal = start.copy()
    joint1 = placed.q_index(CONFIG.arm.joints[0])
    goal[joint1] += 1.6
    middle = start.copy()
    middle[joint1] += 0.8
    # A small box where the camera passes half-way through the shoulder's turn, clear of both ends.
    centre = placed.frame_pose(middle, FRAME)[:3, 3]
    box = box_cloud(centre - 0.05, centre + 0.05, 0.01)
    solver = _solver(placed, box)
    scene = solver.scene_collision
    assert scene is not None
    assert not scene.collides(start) and not scene.collides(goal) and scene.collides(middle)
    pairs = solver.path_collisions(start, goal)
    assert pairs and all(obstacle == "carrier" for _, obstacle in pairs), pairs
    only_goal = IKSolver(
        placed,
        options=IKOptions(random_seeds=0),
        self_collision=solver.self_collision,
        scene_collision=scene,
    )
    result = only_goal.solve(placed.frame_pose(goal, FRAME), seed=goal, paths_from=[start])
    if result.success:
        # Another branch of the arm's IK may reach the goal round the box: its move must be free.
        assert solver.path_collisions(start, result.q) == []
    else:
        assert result.collision == "scene" and "the scene" in result.reason


def test_walls_stand_round_the_ch_poses_but_not_over_the_carrier() -> None:
    kinematics = Kinematics(CONFIG)
    reach = ArmReach.from_kinematics(kinematics, samples=500)
    table = box_cloud((1.0, 2.0, 0.0), (2.2, 2.8, 0.75), 0.01)
    footprint = FootprintGrid.from_points(table, 0.05)
    # A room from x = -2 to 6 and y = 1 to 5 on a 5 cm grid: the wall y < 1 is 1 m from the table,
    # whose footprint is blocked on the floor plan as well (as the world's floor map has it).
    cells = np.zeros((160, 100), dtype=bool)
    cells[:, 20:] = True
    cells[60:84, 40:56] = False
    free = FreeSpace(grid=FootprintGrid(cells, (-2.0, 0.0), 0.05))
    # The base faces +y, its arm (at the rear) towards the wall, the folded hand 15 cm off it.
    pose = (1.6, 1.8, math.pi / 2)
    shoulder = reach.shoulder_in_world(CHPose(*pose))
    obstacles = scene_obstacles(table, footprint, free, shoulder[None], reach, ChassisOptions())
    assert [name for name, _, _ in obstacles.shapes] == ["carrier", "walls", "floor"]
    over_table = (
        (obstacles.coarse[:, 0] > 1.0) & (obstacles.coarse[:, 0] < 2.2)
        & (obstacles.coarse[:, 1] > 2.0) & (obstacles.coarse[:, 1] < 2.8)
    )  # fmt: skip
    assert over_table.any() and obstacles.coarse[over_table, 2].max() < 0.8
    arm = kinematics.with_base_locked(pose)
    scene = SceneCollision(arm, obstacles)
    assert scene.colliding_pairs(_home(arm)) == []
    stretched = _reaching(arm)
    assert arm.frame_pose(stretched, FRAME)[1, 3] < 1.0
    pairs = scene.colliding_pairs(stretched)
    assert pairs and {obstacle for _, obstacle in pairs} == {"walls"}, pairs


def test_the_hand_test_of_an_ee_pose_culls_as_coal_finds(placed) -> None:
    target = placed.frame_pose(_reaching(placed), FRAME)
    centre = target[:3, 3]
    box = box_cloud(centre - 0.12, centre + 0.12, 0.01)
    scene = SceneCollision(placed, SceneObstacles.from_points(box, floor_xy=BASE[:2]))
    inside, beside, low = target.copy(), target.copy(), target.copy()
    beside[:3, 3] += (0.0, 0.6, 0.0)
    low[2, 3] = 0.02
    assert scene.wrist_pairs(inside) and not scene.wrist_pairs(beside)
    assert any(obstacle == "floor" for _, obstacle in scene.wrist_pairs(low))
    assert scene.wrist_free([inside, beside, low]).tolist() == [False, True, False]


def test_a_self_collision_checker_dropped_frees_its_geometry(arm) -> None:
    import gc

    def geometry_models() -> int:
        gc.collect()
        return sum(type(o).__name__ == "GeometryModel" for o in gc.get_objects())

    SelfCollision(arm)
    before = geometry_models()
    for _ in range(3):
        SelfCollision(arm)
    assert geometry_models() == before
