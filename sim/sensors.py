"""DARKO's sensors in pybullet: the LiDAR on the base and the RGB-D camera on the hand.

The search needs what the real robot would perceive, not the simulator's ground
truth: the LiDAR gives ranges for mapping and for checking that a place is
reachable, the camera gives colour, depth and (as the simulator's stand-in for a
detector) a segmentation mask, and the depth image becomes a point cloud in the
world frame with one body label per point. Everything is configured by
robots/darko.yaml, so the simulated sensors have the beams, ranges, noise, image
size and intrinsics of the real ones.

The LiDAR is one batch of rays (``pybullet.rayTestBatch``) from the ``lidar_link``
pose. Rays whose nearest hit is the robot itself take their nearest other hit
instead, since a real LiDAR is mounted where it does not see the robot's parts
as obstacles (and a map with the robot in it would be wrong). A scan is
taken at once when asked: ``rate_hz`` is for whoever schedules scans, and motion
during a scan is not modelled.

The camera renders from the ``camera_optical_frame`` pose with a projection built
from the intrinsics (fx, fy, cx, cy), not from a field of view: the D435's
87 x 58 degrees at 320 x 240 pixels has fx != fy, which pybullet's
``computeProjectionMatrixFOV`` (square pixels) cannot express. Headless worlds
render with TinyRenderer (software, no display needed), worlds with a window
with the OpenGL renderer.

Intrinsics follow the OpenCV convention used by ROS and open3d: pixel (u, v) has
its centre at (u, v), so a point at optical (x, y, z) appears at
u = cx + fx x / z, v = cy + fy y / z. The renderers sample pixels elsewhere:
OpenGL at half-integer window coordinates, TinyRenderer at integers in its
bottom-up frame buffer, which pybullet flips (so a row is sampled one pixel
below its index, counted from the top). :func:`projection_matrix` shifts the
principal point by the renderer's sampling offset, so that the rendered image
and the back-projection in :func:`point_cloud` agree to a fraction of a pixel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from godhs_bt.robot import LidarConfig

if TYPE_CHECKING:
    from .world import DarkoWorld

# pybullet refuses batches of more than 16384 rays and answers only 16383 of a full one.
RAY_BATCH_SIZE = 8192
# An OpenGL camera looks down its -z axis with +y up; the optical frame looks down +z with +y down.
GL_FROM_OPTICAL = np.diag([1.0, -1.0, -1.0, 1.0])
# Where each renderer samples pixel (0, 0) in OpenGL window coordinates counted from the top-left
# corner [px] (measured for TinyRenderer: see the module docstring).
OPENGL_SAMPLE_PX = (0.5, 0.5)
TINY_RENDERER_SAMPLE_PX = (0.0, 1.0)
# Depth values within this fraction of the far plane are the background, not a surface.
_FAR_FRACTION = 1.0 - 1e-6


@dataclass
class LidarScan:
    """One LiDAR scan.

    Ranges and bodies have one row per channel (elevation) and one column per beam
    (azimuth), also for a planar LiDAR (one row).

    Attributes:
        angles_rad: azimuth of each beam in the LiDAR frame, 0 straight ahead (+x), counter-clockwise.
        elevations_rad: elevation of each channel, 0 horizontal, positive up.
        ranges_m: the measured range along each ray, noise included, within [min_range_m, max_range_m];
            ``inf`` where nothing is hit within max_range_m (REP 117's "no return").
        bodies: the pybullet body ID hit by each ray, -1 where nothing is hit; never the robot.
        world_from_lidar: the LiDAR frame's pose in the world, 4x4 homogeneous.
        min_range_m: the LiDAR's minimum range: nearer hits read as this.
        max_range_m: the LiDAR's maximum range.
        sim_time_s: the simulated time of the scan.
    """

    angles_rad: np.ndarray
    elevations_rad: np.ndarray
    ranges_m: np.ndarray
    bodies: np.ndarray
    world_from_lidar: np.ndarray
    min_range_m: float
    max_range_m: float
    sim_time_s: float


@dataclass
class CameraImages:
    """One capture of the RGB-D camera.

    Attributes:
        rgb: colour, height x width x 3, uint8.
        depth_m: metric depth along the optical axis (the optical z of each pixel's surface point),
            height x width float32; ``far_m`` where nothing is seen.
        segmentation: the pybullet body ID seen at each pixel, height x width int32; -1 for none.
        intrinsics: (fx, fy, cx, cy) [px], OpenCV convention (see the module docstring).
        world_from_optical: the camera_optical_frame's pose in the world, 4x4 homogeneous.
        near_m: the near clipping plane: nearer surfaces are not seen.
        far_m: the far clipping plane.
        sim_time_s: the simulated time of the capture.
    """

    rgb: np.ndarray
    depth_m: np.ndarray
    segmentation: np.ndarray
    intrinsics: tuple[float, float, float, float]
    world_from_optical: np.ndarray
    near_m: float
    far_m: float
    sim_time_s: float

    def point_cloud(self, stride: int = 1, max_depth_m: float | None = None) -> PointCloud:
        """The capture's point cloud in the world frame (see :func:`point_cloud`)."""
        return point_cloud(self, stride, max_depth_m)


@dataclass
class PointCloud:
    """Points seen by the camera, in the world frame.

    Attributes:
        points: N x 3 positions in the world frame [m].
        labels: the pybullet body ID each point lies on, N int32.
    """

    points: np.ndarray
    labels: np.ndarray


# -- LiDAR ------------------------------------------------------------------------------------


def lidar_rays(config: LidarConfig) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The LiDAR's beam azimuths, channel elevations and ray directions in its own frame.

    A full circle has ``beams`` azimuths evenly spaced from -pi (the last one short of +pi, which
    is the same direction); a narrower field of view spans it edge to edge. Channels span the
    vertical field of view edge to edge; one channel is horizontal.

    Returns:
        (azimuths_rad (beams,), elevations_rad (channels,), unit directions (channels, beams, 3)).
    """
    horizontal_rad = math.radians(config.horizontal_fov_deg)
    if config.horizontal_fov_deg >= 360.0:
        azimuths = -math.pi + np.arange(config.beams) * (math.tau / config.beams)
    elif config.beams > 1:
        azimuths = np.linspace(-horizontal_rad / 2, horizontal_rad / 2, config.beams)
    else:
        azimuths = np.zeros(1)
    vertical_rad = math.radians(config.vertical_fov_deg)
    if config.channels > 1:
        elevations = np.linspace(-vertical_rad / 2, vertical_rad / 2, config.channels)
    else:
        elevations = np.zeros(1)
    azimuth, elevation = np.meshgrid(azimuths, elevations)
    directions = np.stack(
        [np.cos(elevation) * np.cos(azimuth), np.cos(elevation) * np.sin(azimuth), np.sin(elevation)],
        axis=-1,
    )
    return azimuths, elevations, directions


def lidar_scan(world: DarkoWorld) -> LidarScan:
    """Scan with the LiDAR: ``beams`` x ``channels`` rays from ``lidar_link``, as in darko.yaml.

    Each range gets Gaussian noise of ``noise_std_m`` drawn from ``world.rng`` (one draw per ray,
    hit or not, so the sequence of draws does not depend on the scene and a seed gives the same
    scans), then is clipped to the LiDAR's range.
    """
    config = world.config.lidar
    azimuths, elevations, directions = lidar_rays(config)
    world_from_lidar = link_pose(world, config.frame)
    rotation, origin = world_from_lidar[:3, :3], world_from_lidar[:3, 3]
    starts = np.broadcast_to(origin, (directions.size // 3, 3))
    ends = origin + directions.reshape(-1, 3) @ rotation.T * config.max_range_m
    bodies, fractions = _cast(world, starts, ends)
    noise = world.rng.normal(0.0, config.noise_std_m, size=bodies.shape)
    measured = np.clip(fractions * config.max_range_m + noise, config.min_range_m, config.max_range_m)
    shape = directions.shape[:2]
    return LidarScan(
        angles_rad=azimuths,
        elevations_rad=elevations,
        ranges_m=np.where(bodies >= 0, measured, np.inf).reshape(shape),
        bodies=bodies.reshape(shape),
        world_from_lidar=world_from_lidar,
        min_range_m=config.min_range_m,
        max_range_m=config.max_range_m,
        sim_time_s=world.sim_time_s,
    )


def _cast(world: DarkoWorld, starts: np.ndarray, ends: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The body ID (-1 for none) and hit fraction of each ray's nearest hit other than the robot."""
    bodies = np.empty(len(starts), dtype=np.int64)
    fractions = np.empty(len(starts))
    for first in range(0, len(starts), RAY_BATCH_SIZE):
        last = min(first + RAY_BATCH_SIZE, len(starts))
        results = world.p.rayTestBatch(
            starts[first:last].tolist(),
            ends[first:last].tolist(),
            numThreads=0,  # let Bullet pick the threads; each ray's answer does not depend on them
            collisionFilterMask=~world.ROBOT_COLLISION_GROUP,  # the rays pass through the robot
            physicsClientId=world.client,
        )
        bodies[first:last] = [r[0] for r in results]
        fractions[first:last] = [r[2] for r in results]
    return bodies, fractions


# -- camera -----------------------------------------------------------------------------------


def projection_matrix(
    intrinsics: tuple[float, float, float, float],
    width_px: int,
    height_px: int,
    near_m: float,
    far_m: float,
    sample_px: tuple[float, float] = OPENGL_SAMPLE_PX,
) -> np.ndarray:
    """The OpenGL projection matrix (4x4, row-major) of a pinhole camera with these intrinsics.

    It maps OpenGL eye coordinates (looking down -z, +y up) to clip coordinates such that a
    point at optical (x, y, z) lands at pixel (cx + fx x / z, cy + fy y / z) of the image as
    pybullet returns it (row 0 at the top), in the OpenCV convention, and its depth-buffer value
    z_buffer gives back z = far * near / (far - (far - near) * z_buffer).

    Args:
        intrinsics: (fx, fy, cx, cy) [px].
        width_px: image width.
        height_px: image height.
        near_m: near clipping plane.
        far_m: far clipping plane.
        sample_px: where the renderer samples pixel (0, 0), in window coordinates from the
            top-left corner (:data:`OPENGL_SAMPLE_PX` or :data:`TINY_RENDERER_SAMPLE_PX`).
    """
    fx, fy, cx, cy = intrinsics
    cx_gl, cy_gl = cx + sample_px[0], cy + sample_px[1]
    return np.array(
        [
            [2 * fx / width_px, 0.0, 1 - 2 * cx_gl / width_px, 0.0],
            [0.0, 2 * fy / height_px, 2 * cy_gl / height_px - 1, 0.0],
            [0.0, 0.0, -(far_m + near_m) / (far_m - near_m), -2 * far_m * near_m / (far_m - near_m)],
            [0.0, 0.0, -1.0, 0.0],
        ]
    )


def capture(world: DarkoWorld) -> CameraImages:
    """Render the camera's RGB, depth and segmentation images from ``camera_optical_frame``.

    TinyRenderer when the world is headless, the OpenGL renderer when it has a window.
    """
    p, camera = world.p, world.config.camera
    width, height = camera.width_px, camera.height_px
    world_from_optical = link_pose(world, camera.frame)
    view = GL_FROM_OPTICAL @ np.linalg.inv(world_from_optical)
    renderer, sample_px = (
        (p.ER_BULLET_HARDWARE_OPENGL, OPENGL_SAMPLE_PX)
        if world.gui
        else (p.ER_TINY_RENDERER, TINY_RENDERER_SAMPLE_PX)
    )
    projection = projection_matrix(camera.intrinsics, width, height, camera.near_m, camera.far_m, sample_px)
    _, _, rgba, depth_buffer, segmentation = p.getCameraImage(
        width,
        height,
        # pybullet takes matrices as 16 numbers in column-major order.
        viewMatrix=view.flatten(order="F").tolist(),
        projectionMatrix=projection.flatten(order="F").tolist(),
        renderer=renderer,
        physicsClientId=world.client,
    )
    near, far = camera.near_m, camera.far_m
    z_buffer = np.asarray(depth_buffer, dtype=np.float64).reshape(height, width)
    depth = far * near / (far - (far - near) * z_buffer)
    return CameraImages(
        rgb=np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[:, :, :3].copy(),
        depth_m=depth.astype(np.float32),
        segmentation=np.asarray(segmentation, dtype=np.int32).reshape(height, width),
        intrinsics=camera.intrinsics,
        world_from_optical=world_from_optical,
        near_m=near,
        far_m=far,
        sim_time_s=world.sim_time_s,
    )


def point_cloud(images: CameraImages, stride: int = 1, max_depth_m: float | None = None) -> PointCloud:
    """Back-project the depth image into world-frame points, labelled with the segmentation.

    Pixels that see nothing (segmentation -1, or depth at the far plane) give no point.

    Args:
        images: a capture.
        stride: use every ``stride``-th pixel in both directions (1: every pixel).
        max_depth_m: drop pixels deeper than this (None: keep all).
    """
    if stride < 1:
        raise ValueError(f"point_cloud: stride must be at least 1, got {stride}")
    fx, fy, cx, cy = images.intrinsics
    depth = images.depth_m[::stride, ::stride].astype(np.float64)
    labels = images.segmentation[::stride, ::stride]
    height, width = images.depth_m.shape
    v, u = np.mgrid[0:height:stride, 0:width:stride]
    keep = (labels >= 0) & (depth < images.far_m * _FAR_FRACTION)
    if max_depth_m is not None:
        keep &= depth <= max_depth_m
    z = depth[keep]
    optical = np.stack([(u[keep] - cx) / fx * z, (v[keep] - cy) / fy * z, z], axis=1)
    rotation, origin = images.world_from_optical[:3, :3], images.world_from_optical[:3, 3]
    return PointCloud(points=optical @ rotation.T + origin, labels=labels[keep].astype(np.int32))


# -- frames -----------------------------------------------------------------------------------


def link_pose(world: DarkoWorld, link: str) -> np.ndarray:
    """The pose of one of the robot's links (a URDF frame) in the world, 4x4 homogeneous."""
    p = world.p
    state = p.getLinkState(
        world.robot, world.link_index(link), computeForwardKinematics=True, physicsClientId=world.client
    )
    # Entries 4 and 5 are the URDF link frame; 0 and 1 would be its centre of mass.
    pose = np.eye(4)
    pose[:3, :3] = np.reshape(p.getMatrixFromQuaternion(state[5]), (3, 3))
    pose[:3, 3] = state[4]
    return pose
