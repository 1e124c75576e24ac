"""DARKO's LiDAR and camera in a real pybullet world: ranges, noise, images, intrinsics, point clouds."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterator

import numpy as np
import pybullet
import pytest

from godhs_bt.errors import WorldError
from godhs_bt.robots.config import RobotConfig, load_robot_config
from godhs_bt.sensing import point_cloud
from godhs_bt.sim.sensors import OPENGL_SAMPLE_PX, TINY_RENDERER_SAMPLE_PX, projection_matrix
from godhs_bt.sim.world import DarkoWorld

LIDAR_XYZ_M = (0.30, 0.0, 0.62)  # lidar_link at the home base pose (robots/darko.urdf)


@pytest.fixture
def world() -> Iterator[DarkoWorld]:
    with DarkoWorld() as w:
        yield w


def with_lidar(**changes: float) -> RobotConfig:
    config = load_robot_config()
    return dataclasses.replace(config, lidar=dataclasses.replace(config.lidar, **changes))


def with_camera(**changes: object) -> RobotConfig:
    config = load_robot_config()
    return dataclasses.replace(config, camera=dataclasses.replace(config.camera, **changes))


def set_arm(world: DarkoWorld, positions: list[float]) -> None:
    for name, value in zip(world.config.arm.joints, positions, strict=True):
        pybullet.resetJointState(
            world.robot.body, world.robot.joint_index(name), value, physicsClientId=world.physics.client
        )


def camera_pose(world: DarkoWorld) -> np.ndarray:
    return world.robot.link_pose(world.config.camera.frame)


def project(images, point: np.ndarray) -> tuple[float, float]:
    """The pixel (u, v) where the intrinsics put a world point."""
    fx, fy, cx, cy = images.intrinsics
    optical_from_world = np.linalg.inv(images.world_from_optical)
    x, y, z = optical_from_world[:3, :3] @ point + optical_from_world[:3, 3]
    return cx + fx * x / z, cy + fy * y / z


# -- LiDAR ------------------------------------------------------------------------------------


def test_beams_facing_a_wall_measure_its_distance(world: DarkoWorld) -> None:
    wall = world.add_box("a wall", (2.5, 0.0, 0.5), (0.2, 1.0, 0.5))  # its face at x = 2.3
    scan = world.lidar_scan()
    lidar = world.config.lidar
    assert scan.angles_rad.shape == (lidar.beams,)
    assert scan.ranges_m.shape == scan.bodies.shape == (lidar.channels, lidar.beams)
    assert scan.world_from_lidar[:3, 3] == pytest.approx(LIDAR_XYZ_M, abs=1e-6)
    facing = np.abs(scan.angles_rad) < math.radians(20)
    assert facing.sum() > 70
    expected = (2.3 - LIDAR_XYZ_M[0]) / np.cos(scan.angles_rad[facing])
    assert np.all(scan.bodies[0, facing] == wall)
    assert np.abs(scan.ranges_m[0, facing] - expected).max() < 5 * lidar.noise_std_m
    # The noise is there, at about its standard deviation.
    assert np.std(scan.ranges_m[0, facing] - expected) == pytest.approx(lidar.noise_std_m, rel=0.3)
    assert scan.angles_rad[lidar.beams // 2] == 0.0
    assert np.all(np.diff(scan.angles_rad) > 0) and scan.angles_rad[-1] < math.pi


def test_ranges_are_clipped_to_the_lidar_range_and_misses_are_inf() -> None:
    # A large noise, so that readings near both limits cross them.
    config = with_lidar(noise_std_m=0.2)
    lidar = config.lidar
    with DarkoWorld(config, floor_m=((-2.0, 30.2), (-2.0, 2.0))) as world:  # the east wall 29.9 m ahead
        # Above the base, its face 0.1 m to the LiDAR's left.
        near = world.add_box("a near box", (0.3, 0.2, 0.65), (0.15, 0.1, 0.05))
        scan = world.lidar_scan()
        hits = np.isfinite(scan.ranges_m)
        ranges = scan.ranges_m[hits]
        assert np.all((ranges >= lidar.min_range_m) & (ranges <= lidar.max_range_m))
        assert ranges.max() == lidar.max_range_m
        assert np.median(scan.ranges_m[scan.bodies == near]) == lidar.min_range_m
    with DarkoWorld(walls=False) as world:
        scan = world.lidar_scan()
        assert np.all(np.isinf(scan.ranges_m)) and np.all(scan.bodies == -1)


def test_the_noise_is_deterministic_per_seed() -> None:
    scans = []
    for seed in (7, 7, 8):
        with DarkoWorld(seed=seed) as world:
            world.add_box("a box", (2.0, 1.0, 0.5), (0.3, 0.3, 0.5))
            scans.append(world.lidar_scan())
    assert np.array_equal(scans[0].ranges_m, scans[1].ranges_m)
    assert not np.array_equal(scans[0].ranges_m, scans[2].ranges_m)
    assert np.array_equal(scans[0].bodies, scans[2].bodies)


def test_the_robot_is_never_hit_and_rays_pass_its_parts(world: DarkoWorld) -> None:
    box = world.add_box("a box behind", (-2.2, 0.0, 0.5), (0.2, 0.5, 0.5))  # face at x = -2.0
    # Straight back, the LiDAR's first hit is the arm's base.
    backwards = (LIDAR_XYZ_M[0] - 30.0, *LIDAR_XYZ_M[1:])
    assert (
        pybullet.rayTest(LIDAR_XYZ_M, backwards, physicsClientId=world.physics.client)[0][0]
        == world.robot.body
    )
    scan = world.lidar_scan()
    assert scan.angles_rad[0] == -math.pi
    assert scan.bodies[0, 0] == box
    assert scan.ranges_m[0, 0] == pytest.approx(2.0 + LIDAR_XYZ_M[0], abs=0.05)
    assert world.robot.body not in scan.bodies


def test_scanning_leaves_the_robots_contacts_and_motion_as_they_were() -> None:
    # A scan keeps rays off the robot by changing its collision mask for the time of the cast.
    poses = {}
    for scanning in (True, False):
        with DarkoWorld(start=(9.5, 0.0, 0.0)) as world:
            world.add_box("a crate", (11.0, 0.0, 0.3), (0.1, 0.3, 0.3))
            motion = world.move_base((11.5, 0.0, 0.0))
            trace = []
            while not motion.done:
                world.advance()
                trace.append(world.base_pose())
                if scanning:
                    world.lidar_scan()
            assert motion.state == "blocked" and "a crate" in motion.reason
            poses[scanning] = trace
    assert poses[True] == poses[False]


def test_a_multi_channel_lidar_looks_past_the_base_at_the_floor() -> None:
    config = with_lidar(channels=16, beams=90)
    with DarkoWorld(config) as world:
        scan = world.lidar_scan()
        assert scan.ranges_m.shape == (16, 90)
        assert scan.elevations_rad[0] == pytest.approx(-math.radians(22.5))
        assert world.robot.body not in scan.bodies
        # The lowest channel reaches the floor beyond the base, 0.62 / sin(22.5 deg) away.
        down = scan.ranges_m[0][scan.bodies[0] == world.physics.floor]
        assert len(down) > 60
        assert np.median(down) == pytest.approx(0.62 / math.sin(math.radians(22.5)), abs=0.03)


# -- camera -----------------------------------------------------------------------------------


def test_the_images_have_the_size_and_intrinsics_of_darko_yaml(world: DarkoWorld) -> None:
    images = world.capture()
    camera = world.config.camera
    shape = (camera.height_px, camera.width_px)
    assert images.rgb.shape == (*shape, 3) and images.rgb.dtype == np.uint8
    assert images.depth_m.shape == shape and images.depth_m.dtype == np.float32
    assert images.segmentation.shape == shape and images.segmentation.dtype == np.int32
    assert images.intrinsics == camera.intrinsics
    fx, fy, _, _ = images.intrinsics
    assert fx != pytest.approx(fy, rel=0.05)  # the D435's pixels at 320x240 are not square
    assert images.world_from_optical == pytest.approx(camera_pose(world))
    assert (images.near_m, images.far_m) == (camera.near_m, camera.far_m)
    assert images.sim_time_s == world.sim_time_s
    assert (images.rgb > 0).any()


def test_the_projection_matrix_follows_the_intrinsics() -> None:
    width, height, near, far = 320, 240, 0.1, 10.0
    intrinsics = (170.0, 210.0, 150.0, 130.0)
    fx, fy, cx, cy = intrinsics
    rng = np.random.default_rng(0)
    optical = np.column_stack([rng.uniform(-1, 1, 50), rng.uniform(-1, 1, 50), rng.uniform(0.2, 9.0, 50)])
    for sample_px in (OPENGL_SAMPLE_PX, TINY_RENDERER_SAMPLE_PX):
        projection = projection_matrix(intrinsics, width, height, near, far, sample_px)
        # Optical to OpenGL eye coordinates: y up, looking down -z.
        eye = np.column_stack([optical[:, 0], -optical[:, 1], -optical[:, 2], np.ones(50)])
        clip = eye @ projection.T
        ndc = clip[:, :3] / clip[:, 3:]
        # Window coordinates from the top-left corner, less where pixel (0, 0) is sampled.
        u = (ndc[:, 0] + 1) / 2 * width - sample_px[0]
        v = (1 - ndc[:, 1]) / 2 * height - sample_px[1]
        assert u == pytest.approx(cx + fx * optical[:, 0] / optical[:, 2])
        assert v == pytest.approx(cy + fy * optical[:, 1] / optical[:, 2])
        z_buffer = (ndc[:, 2] + 1) / 2
        assert far * near / (far - (far - near) * z_buffer) == pytest.approx(optical[:, 2])
    # With square pixels and the principal point at OpenGL's image centre it is pybullet's own.
    f = height / 2 / math.tan(math.radians(30))
    ours = projection_matrix((f, f, width / 2 - 0.5, height / 2 - 0.5), width, height, near, far)
    theirs = pybullet.computeProjectionMatrixFOV(60.0, width / height, near, far)
    assert ours.flatten(order="F") == pytest.approx(np.array(theirs))


def test_a_point_appears_at_the_pixel_the_intrinsics_give(world: DarkoWorld) -> None:
    # At home the camera looks straight down at the floor behind the base.
    pose = camera_pose(world)
    assert pose[:3, 2] == pytest.approx([0.0, 0.0, -1.0], abs=1e-3)
    # A thin plate, so that no side of it shows.
    center = pose[:3, 3] + [-0.3, 0.3, 0.0]  # away from the base and to the left
    center[2] = 0.2
    marker = world.add_box("a marker", center, (0.02, 0.02, 0.001))
    images = world.capture()
    rows, cols = np.nonzero(images.segmentation == marker)
    u, v = project(images, center)
    assert cols.mean() == pytest.approx(u, abs=1.0)
    assert rows.mean() == pytest.approx(v, abs=1.0)
    assert v > images.intrinsics[3] and u < images.intrinsics[2]  # away from the base is down the image


def test_a_flat_face_has_its_depth_and_a_centred_box_is_centred(world: DarkoWorld) -> None:
    pose = camera_pose(world)
    fx, fy, _, _ = world.config.camera.intrinsics
    top_m = 0.3
    distance_m = pose[2, 3] - top_m
    # Edges midway between pixel centres: the top covers 2 * 20 + 1 columns and 2 * 15 + 1 rows.
    half_x_m, half_y_m = 15.5 / fy * distance_m, 20.5 / fx * distance_m  # image rows along world x
    box = world.add_box("a box", (pose[0, 3], pose[1, 3], top_m / 2), (half_x_m, half_y_m, top_m / 2))
    images = world.capture()
    mask = images.segmentation == box
    assert box in images.segmentation and world.robot.body in images.segmentation
    assert np.abs(images.depth_m[mask] - distance_m).max() < 0.01
    rows, cols = np.nonzero(mask)
    _, _, cx, cy = images.intrinsics
    assert (cols.min(), cols.max()) == (cx - 20, cx + 20)
    assert (rows.min(), rows.max()) == (cy - 15, cy + 15)
    # Nothing seen is the far plane, and the floor is seen at its depth too.
    floor = images.segmentation == world.physics.floor
    assert np.median(images.depth_m[floor]) == pytest.approx(pose[2, 3], abs=0.02)


def test_a_box_seen_obliquely_gives_a_cloud_of_its_extent(world: DarkoWorld) -> None:
    # Tilt the hand 0.6 rad away from the base, so that the camera sees a box's top and one side.
    home = list(world.config.arm.home)
    home[5] += 0.6
    set_arm(world, home)
    pose = camera_pose(world)
    axis, origin = pose[:3, 2], pose[:3, 3]
    ground = origin - origin[2] / axis[2] * axis  # where the optical axis meets the floor
    half = np.array([0.1, 0.15, 0.15])
    center = np.array([ground[0], ground[1], half[2]])
    box = world.add_box("a box", center, half)
    images = world.capture()
    # The whole box is in the image.
    corners = center + half * np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    for corner in corners:
        u, v = project(images, corner)
        assert 0 <= u < images.rgb.shape[1] and 0 <= v < images.rgb.shape[0]
    cloud = point_cloud(images)
    points = cloud.points[cloud.labels == box]
    assert len(points) > 1000
    # It shows its top and the side facing the camera, and those span the whole box.
    assert points.min(axis=0) == pytest.approx(center - half, abs=0.02)
    assert points.max(axis=0) == pytest.approx(center + half, abs=0.02)
    assert set(np.unique(cloud.labels)) <= {box, world.physics.floor, world.robot.body}
    floor = cloud.points[cloud.labels == world.physics.floor]
    assert np.abs(floor[:, 2]).max() < 0.01


def test_the_godhs_field_of_view_narrows_the_footprint() -> None:
    widths, lengths = {}, {}
    for fov in ("d435_depth", "godhs"):
        with DarkoWorld(with_camera(fov=fov)) as world:
            images = world.capture()
            camera = world.config.camera
            assert images.rgb.shape == (camera.height_px, camera.width_px, 3)
            assert images.intrinsics == camera.intrinsics
            pose = camera_pose(world)
            height_m = pose[2, 3]
            floor = point_cloud(images).points
            floor = floor[np.abs(floor[:, 2]) < 0.01]
            # The camera looks straight down; image columns run along world y, rows along x
            # (the base on the upper side hides the floor there).
            hfov, vfov = (math.radians(a) for a in camera.fov_deg)
            widths[fov] = np.ptp(floor[:, 1])
            lengths[fov] = pose[0, 3] - floor[:, 0].min()
            assert widths[fov] == pytest.approx(2 * height_m * math.tan(hfov / 2), abs=0.02)
            assert lengths[fov] == pytest.approx(height_m * math.tan(vfov / 2), abs=0.02)
    assert widths["godhs"] < 0.7 * widths["d435_depth"]
    assert lengths["godhs"] < 0.6 * lengths["d435_depth"]


def test_stride_and_max_depth_thin_the_cloud(world: DarkoWorld) -> None:
    images = world.capture()
    full = point_cloud(images)
    assert len(full.points) == np.count_nonzero(images.segmentation >= 0)
    assert len(point_cloud(images, stride=2).points) == pytest.approx(len(full.points) / 4, rel=0.02)
    near = point_cloud(images, max_depth_m=0.8)  # the base's top, not the floor
    assert 0 < len(near.points) < len(full.points)
    assert set(np.unique(near.labels)) == {world.robot.body}
    with pytest.raises(ValueError, match="stride"):
        point_cloud(images, stride=0)


def test_bodies_have_labels(world: DarkoWorld) -> None:
    box = world.add_box("the sofa", (3.0, 0.0, 0.4), (0.4, 0.9, 0.4))
    assert world.label_of(box) == "the sofa"
    assert world.label_of(world.robot.body) == "darko"
    assert world.label_of(world.physics.floor) == "floor"
    assert world.label_of(-1) == "nothing"
    assert world.label_of(999) == "body 999"


def test_a_closed_world_has_no_sensors() -> None:
    world = DarkoWorld(walls=False)
    world.close()
    for sense in (world.lidar_scan, world.capture):
        with pytest.raises(WorldError, match="closed"):
            sense()
