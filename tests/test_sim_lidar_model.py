"""The LiDAR's own ray caster against Bullet's rays and against the exact intersection.

Bullet's ray test is a convex cast that stops within a tolerance, so where the model and Bullet
differ by more than a millimetre the test asks a third, independent answer: the nearest exact
intersection of the ray with every collision box, sphere and cylinder of the world, in float64.
"""

from __future__ import annotations

import math

import numpy as np
import pybullet
import pytest

from godhs_bt.robots.config import load_robot_config
from godhs_bt.sim import sensors
from godhs_bt.sim.carriers import PANEL_THICKNESS_M
from godhs_bt.sim.geometry import collision_shapes
from godhs_bt.sim.lidar_model import LidarModel
from godhs_bt.sim.route import route
from godhs_bt.sim.scene import bundled_scenes, load_scene
from godhs_bt.sim.world import DarkoWorld

SAME_M = 1e-3
# The model's vertices are float32: a few micrometres at a home's scale.
EXACT_M = 1e-4
SCAN_EVERY_TICKS = 3


def exact_hit(
    world: DarkoWorld, origin: np.ndarray, ray: np.ndarray, grow_m: float = 0.0
) -> tuple[int, float]:
    """The nearest body and hit fraction of origin + t ray, t in [0, 1], over every shape grown by
    ``grow_m`` on each side (-1, 1.0: none)."""
    p, c = world.physics.p, world.physics.client
    best_body, best_t = -1, math.inf
    for index in range(p.getNumBodies(physicsClientId=c)):
        body = p.getBodyUniqueId(index, physicsClientId=c)
        if body == world.robot.body:
            continue
        for link in range(-1, p.getNumJoints(body, physicsClientId=c)):
            for shape in collision_shapes(world.physics, body, link):
                o = shape.rotation.T @ (origin - shape.center)
                d = shape.rotation.T @ ray
                t = _shape_hit(shape.geometry, _grown(shape.geometry, shape.dimensions, grow_m), o, d)
                if t < best_t:
                    best_body, best_t = body, t
    return (best_body, best_t) if best_t <= 1.0 else (-1, 1.0)


def _grown(geometry: int, dimensions: np.ndarray, grow_m: float) -> np.ndarray:
    if geometry == pybullet.GEOM_BOX:
        return dimensions + 2 * grow_m
    if geometry == pybullet.GEOM_SPHERE:
        return dimensions + grow_m
    return dimensions + np.array([2 * grow_m, grow_m, 0.0])  # a cylinder's (height, radius)


def _shape_hit(geometry: int, dimensions: np.ndarray, o: np.ndarray, d: np.ndarray) -> float:
    """Where a ray in the shape's own frame enters it (inf: never), by case, one ray at a time."""
    roots: list[float] = []
    if geometry == pybullet.GEOM_BOX:
        half = dimensions / 2
        enter, leave = -math.inf, math.inf
        for axis in range(3):
            if d[axis] == 0.0:
                if abs(o[axis]) > half[axis]:
                    return math.inf
                continue
            a, b = sorted(((-half[axis] - o[axis]) / d[axis], (half[axis] - o[axis]) / d[axis]))
            enter, leave = max(enter, a), min(leave, b)
        return enter if enter <= leave and enter >= 0 else math.inf
    if geometry == pybullet.GEOM_SPHERE:
        a, b, c = d @ d, o @ d, o @ o - dimensions[0] ** 2
        if b * b - a * c >= 0:
            roots.append((-b - math.sqrt(b * b - a * c)) / a)
    else:  # a cylinder along z: (height, radius)
        half, radius = dimensions[0] / 2, dimensions[1]
        a, b, c = d[:2] @ d[:2], o[:2] @ d[:2], o[:2] @ o[:2] - radius**2
        if a > 0 and b * b - a * c >= 0:
            t = (-b - math.sqrt(b * b - a * c)) / a
            if abs(o[2] + t * d[2]) <= half:
                roots.append(t)
        if d[2] != 0:
            for level in (-half, half):
                t = (level - o[2]) / d[2]
                if np.hypot(o[0] + t * d[0], o[1] + t * d[1]) <= radius:
                    roots.append(t)
    return min((t for t in roots if t >= 0), default=math.inf)


def scan_rays(world: DarkoWorld) -> tuple[np.ndarray, np.ndarray]:
    """The LiDAR's origin and ray ends where it is now (as :func:`godhs_bt.sim.sensors.lidar_scan`)."""
    config = world.config.lidar
    _, _, directions = sensors.lidar_rays(config)
    pose = world.robot.link_pose(config.frame)
    origin = pose[:3, 3]
    return origin, origin + directions.reshape(-1, 3) @ pose[:3, :3].T * config.max_range_m


def compare(world: DarkoWorld, model: LidarModel) -> tuple[int, int]:
    """Cast the scan both ways; every beam equals Bullet's within SAME_M or the exact intersection
    within EXACT_M, or, for a ray that grazes an edge within EXACT_M (float32 decides on which side
    it passes), the exact intersection with every shape grown or shrunk by EXACT_M within SAME_M.
    Returns (beams, beams that differ from Bullet's)."""
    origin, ends = scan_rays(world)
    bodies, fractions = model.cast(origin, ends)
    bullet_bodies, bullet_fractions = sensors.bullet_cast(world.physics, world.robot, origin, ends)
    length = world.config.lidar.max_range_m
    differ = np.nonzero((bodies != bullet_bodies) | (np.abs(fractions - bullet_fractions) * length > SAME_M))[
        0
    ]
    for beam in differ:
        body, t = exact_hit(world, origin, ends[beam] - origin)
        said = (bodies[beam], fractions[beam] * length)
        if said == (body, pytest.approx(t * length, abs=EXACT_M)):
            continue
        grazed = [exact_hit(world, origin, ends[beam] - origin, grow) for grow in (EXACT_M, -EXACT_M)]
        assert any(said == (b, pytest.approx(f * length, abs=SAME_M)) for b, f in grazed), (
            f"beam {beam}: the model says {world.label_of(bodies[beam])} at {said[1]:.5f} m, "
            f"Bullet {world.label_of(bullet_bodies[beam])} at {bullet_fractions[beam] * length:.5f} m, "
            f"the exact intersection {world.label_of(body)} at {t * length:.5f} m"
        )
    return len(bodies), len(differ)


@pytest.mark.parametrize(
    ("name", "fidelity"), [*((name, "kinematic") for name in sorted(bundled_scenes())), ("studio", "dynamic")]
)
def test_every_beam_over_a_route_is_bullets_or_exact(name: str, fidelity: str) -> None:
    scene = load_scene(bundled_scenes()[name])
    stops = route(scene, 4, load_robot_config().base.footprint_m)
    with DarkoWorld(scene=scene, fidelity=fidelity) as world:
        model = LidarModel(world.physics, world.robot)
        beams = differ = ticks = 0
        for stop in stops:
            motion = world.move_base(stop)
            while not motion.done:
                world.advance()
                ticks += 1
                if ticks % SCAN_EVERY_TICKS == 0:
                    counted = compare(world, model)
                    beams, differ = beams + counted[0], differ + counted[1]
        assert ticks > 50 and model.fixed and model.movable
        # Bullet's own misses are the exception, not the rule.
        assert differ / beams < 0.05, f"{differ} of {beams} beams differ from Bullet's"


def test_a_door_opening_is_cast_where_it_is() -> None:
    with DarkoWorld() as world:
        model = LidarModel(world.physics, world.robot)
        # A cabinet facing the robot, its door towards it.
        world.add_hinged_box("a cabinet", (1.6, 0.0), (0.5, 0.8, 1.0), yaw=math.pi, reach_m=5.0)
        origin, ends = scan_rays(world)
        ahead = np.argmin(np.abs(sensors.lidar_rays(world.config.lidar)[0]))
        closed = model.cast(origin, ends)[1][ahead] * world.config.lidar.max_range_m
        motion = world.open_carrier("a cabinet")
        while not motion.done:
            world.advance()
            compare(world, model)
        assert motion.state.value == "succeeded"
        opened = model.cast(origin, ends)[1][ahead] * world.config.lidar.max_range_m
        # Straight ahead the closed door's face was the first hit, a panel in front of the box; open,
        # the ray meets the inside.
        assert closed == pytest.approx(1.6 - 0.25 - PANEL_THICKNESS_M - origin[0], abs=1e-4)
        assert opened > closed + 0.01


def test_bodies_added_after_a_scan_are_cast_and_curved_shapes_exactly() -> None:
    with DarkoWorld() as world:
        model = LidarModel(world.physics, world.robot)
        compare(world, model)
        p, c = world.physics.p, world.physics.client
        sphere = p.createMultiBody(
            0, p.createCollisionShape(p.GEOM_SPHERE, radius=0.2, physicsClientId=c), -1, [2.0, 0.0, 0.62],
            physicsClientId=c,
        )  # fmt: skip
        cylinder = p.createMultiBody(
            0, p.createCollisionShape(p.GEOM_CYLINDER, radius=0.15, height=1.0, physicsClientId=c), -1,
            [0.3, 2.0, 0.5], physicsClientId=c,
        )  # fmt: skip
        origin, ends = scan_rays(world)
        azimuths = sensors.lidar_rays(world.config.lidar)[0]
        bodies, fractions = model.cast(origin, ends)
        ahead, left = np.argmin(np.abs(azimuths)), np.argmin(np.abs(azimuths - math.pi / 2))
        length = world.config.lidar.max_range_m
        assert bodies[ahead] == sphere and fractions[ahead] * length == pytest.approx(
            2.0 - 0.2 - origin[0], abs=1e-5
        )
        assert bodies[left] == cylinder and fractions[left] * length == pytest.approx(2.0 - 0.15, abs=1e-5)
        compare(world, model)


def test_a_shape_the_model_does_not_cast_is_left_to_bullet() -> None:
    with DarkoWorld() as world:
        p, c = world.physics.p, world.physics.client
        capsule = p.createMultiBody(
            0, p.createCollisionShape(p.GEOM_CAPSULE, radius=0.2, height=0.8, physicsClientId=c), -1,
            [2.0, 0.5, 0.62], physicsClientId=c,
        )  # fmt: skip
        model = LidarModel(world.physics, world.robot)
        origin, ends = scan_rays(world)
        bodies, fractions = model.cast(origin, ends)
        assert model.others == [(capsule, -1)]
        bullet_bodies, bullet_fractions = sensors.bullet_cast(world.physics, world.robot, origin, ends)
        assert (bodies == capsule).sum() > 5
        assert np.array_equal(bodies, bullet_bodies)
        assert np.abs(fractions - bullet_fractions).max() * world.config.lidar.max_range_m < SAME_M
