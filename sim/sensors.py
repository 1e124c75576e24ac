"""DARKO's sensors in pybullet: the LiDAR on the base and the RGB-D camera on the hand.

The search needs what the real robot would perceive, not the simulator's ground
truth: the LiDAR gives ranges for mapping and for checking that a place is
reachable, the camera gives colour, depth and (as the simulator's stand-in for a
detector) a segmentation mask, and the depth image becomes a point cloud in the
world frame with one body label per point (the types of :mod:`godhs_bt.sensing`,
which a real robot's drivers produce too). Everything is configured by
robots/darko.yaml, so the simulated sensors have the beams, ranges, noise, image
size and intrinsics of the real ones.

The LiDAR's rays start at the ``lidar_link`` pose. The world casts them against its
:class:`~godhs_bt.sim.lidar_model.LidarModel` (the home's boxes, spheres and cylinders in a
caster of its own; Bullet is asked only about beams that reach a shape of another kind);
:func:`bullet_cast` asks Bullet about every ray, in batches (``pybullet.rayTestBatch``). Rays
whose nearest hit is the robot itself take their nearest other hit instead, since a real LiDAR
is mounted where it does not see the robot's parts as obstacles (and a map with the robot in it
would be wrong). The rays' mask
leaves the robot out of the answers, but Bullet applies it only after testing a
ray against each body whose own mask admits the rays' filter group: every ray
starts inside the robot, whose meshes then cost a 720-beam scan on the empty floor
0.6 ms of its 1.5 ms (and made rays through the arm twenty times dearer than the
rest of the home). During a scan the robot's mask therefore
leaves that group out (:func:`_robot_out_of_rays`), which changes no answer:
nothing moves while the rays are cast, and the mask is restored after. A scan is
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
and the back-projection in :func:`godhs_bt.sensing.point_cloud` agree to a fraction of a pixel.
"""

from __future__ import annotations

import contextlib
import functools
import math
from collections.abc import Iterator
from typing import TYPE_CHECKING

import numpy as np

from godhs_bt.robots.config import LidarConfig
from godhs_bt.sensing import CameraImages, LidarScan

from .physics import Physics
from .robot import Robot

if TYPE_CHECKING:
    from .lidar_model import LidarModel

# pybullet refuses batches of more than 16384 rays and answers only 16383 of a full one.
RAY_BATCH_SIZE = 8192
# The collision-filter group of Bullet's ray queries (btBroadphaseProxy::DefaultFilter).
RAY_FILTER_GROUP = 0x1
# An OpenGL camera looks down its -z axis with +y up; the optical frame looks down +z with +y down.
GL_FROM_OPTICAL = np.diag([1.0, -1.0, -1.0, 1.0])
# Where each renderer samples pixel (0, 0) in OpenGL window coordinates counted from the top-left
# corner [px] (measured for TinyRenderer: see the module docstring).
OPENGL_SAMPLE_PX = (0.5, 0.5)
TINY_RENDERER_SAMPLE_PX = (0.0, 1.0)


# -- LiDAR ------------------------------------------------------------------------------------


@functools.lru_cache(maxsize=8)
def lidar_rays(config: LidarConfig) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The LiDAR's beam azimuths, channel elevations and ray directions in its own frame.

    A full circle has ``beams`` azimuths evenly spaced from -pi (the last one short of +pi, which
    is the same direction); a narrower field of view spans it edge to edge. Channels span the
    vertical field of view edge to edge; one channel is horizontal. Computed once per
    configuration, since every scan casts the same rays: the arrays are read-only (each scan
    hands out its azimuths and elevations).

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
    for array in (azimuths, elevations, directions):
        array.flags.writeable = False
    return azimuths, elevations, directions


def lidar_scan(
    physics: Physics,
    robot: Robot,
    rng: np.random.Generator,
    sim_time_s: float,
    model: LidarModel | None = None,
) -> LidarScan:
    """Scan with the LiDAR: ``beams`` x ``channels`` rays from ``lidar_link``, as in darko.yaml.

    Each range gets Gaussian noise of ``noise_std_m`` drawn from ``rng`` (one draw per ray,
    hit or not, so the sequence of draws does not depend on the scene and a seed gives the same
    scans), then is clipped to the LiDAR's range.

    Args:
        physics: the physics handle to cast the rays in.
        robot: the robot carrying the LiDAR (its rays pass through the robot).
        rng: the world's random generator.
        sim_time_s: the world's time now, stamped on the scan [s].
        model: the home's shapes in a ray caster of their own (:mod:`godhs_bt.sim.lidar_model`):
            exact ranges, where Bullet's are a convex cast's, at a fraction of the time; None:
            every ray is Bullet's.
    """
    config = robot.config.lidar
    azimuths, elevations, directions = lidar_rays(config)
    world_from_lidar = robot.link_pose(config.frame)
    rotation, origin = world_from_lidar[:3, :3], world_from_lidar[:3, 3]
    ends = origin + directions.reshape(-1, 3) @ rotation.T * config.max_range_m
    if model is not None:
        bodies, fractions = model.cast(origin, ends)
    else:
        bodies, fractions = bullet_cast(physics, robot, origin, ends)
    noise = rng.normal(0.0, config.noise_std_m, size=bodies.shape)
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
        sim_time_s=sim_time_s,
    )


def bullet_cast(
    physics: Physics, robot: Robot, origin: np.ndarray, ends: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The body ID (-1 for none) and hit fraction of each ray from ``origin`` to one of ``ends``.

    The nearest hit other than the robot's. The rays share their start, so one list of it is
    handed over as every ray's start instead of converting a copy per ray.
    """
    bodies = np.empty(len(ends), dtype=np.int64)
    fractions = np.empty(len(ends))
    start = origin.tolist()
    with _robot_out_of_rays(physics, robot):
        for first in range(0, len(ends), RAY_BATCH_SIZE):
            last = min(first + RAY_BATCH_SIZE, len(ends))
            results = physics.p.rayTestBatch(
                [start] * (last - first),
                ends[first:last].tolist(),
                numThreads=0,  # let Bullet pick the threads; each ray's answer does not depend on them
                collisionFilterMask=~physics.robot_collision_group,  # the rays pass through the robot
                physicsClientId=physics.client,
            )
            # Transposed in one go: (body, link, fraction, position, normal) per ray to one tuple per field.
            hit_bodies, _, hit_fractions, _, _ = zip(*results, strict=True)
            bodies[first:last] = hit_bodies
            fractions[first:last] = hit_fractions
    return bodies, fractions


@contextlib.contextmanager
def _robot_out_of_rays(physics: Physics, robot: Robot) -> Iterator[None]:
    """Keep Bullet from testing rays against the robot's links while they are cast (module docstring)."""
    p, c, group = physics.p, physics.client, physics.robot_collision_group
    links = range(-1, p.getNumJoints(robot.body, physicsClientId=c))
    for link in links:
        p.setCollisionFilterGroupMask(robot.body, link, group, ~RAY_FILTER_GROUP, physicsClientId=c)
    try:
        yield
    finally:
        for link in links:
            p.setCollisionFilterGroupMask(robot.body, link, group, -1, physicsClientId=c)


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


def capture(physics: Physics, robot: Robot, sim_time_s: float) -> CameraImages:
    """Render the camera's RGB, depth and segmentation images from ``camera_optical_frame``.

    TinyRenderer when the physics runs headless, the OpenGL renderer when it has a window.

    Args:
        physics: the physics handle to render.
        robot: the robot carrying the camera.
        sim_time_s: the world's time now, stamped on the images [s].
    """
    p, camera = physics.p, robot.config.camera
    width, height = camera.width_px, camera.height_px
    world_from_optical = robot.link_pose(camera.frame)
    view = GL_FROM_OPTICAL @ np.linalg.inv(world_from_optical)
    renderer, sample_px = (
        (p.ER_BULLET_HARDWARE_OPENGL, OPENGL_SAMPLE_PX)
        if physics.gui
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
        physicsClientId=physics.client,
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
        sim_time_s=sim_time_s,
    )
