"""The physics handle: a client with named bodies, box shapes, one floor, the step, resting bodies, the
kinematic step, and closing."""

from __future__ import annotations

import pybullet
import pytest

from godhs_bt.errors import WorldError
from godhs_bt.sim.kinematic import KinematicPhysics
from godhs_bt.sim.physics import Physics
from godhs_bt.sim.world import DarkoWorld

from .conftest import drive


def test_boxes_obstacles_and_one_floor() -> None:
    physics = Physics(physics_step_s=1 / 240)
    try:
        floor = physics.add_floor(((-1.0, 3.0), (-2.0, 2.0)))
        (x0, y0, z0), (x1, y1, z1) = pybullet.getAABB(floor, physicsClientId=physics.client)
        assert (x0, x1, y0, y1, z0, z1) == pytest.approx((-1.0, 3.0, -2.0, 2.0, -0.1, 0.0), abs=1e-3)
        with pytest.raises(WorldError, match="has a floor already"):
            physics.add_floor(((0.0, 1.0), (0.0, 1.0)))
        wall = physics.add_obstacle("a wall", (1.0, 0.0, 0.5), (0.1, 1.0, 0.5))
        assert physics.obstacles == {wall: "a wall"}
        collision, visual = physics.shape_array(
            [((0.1, 0.1, 0.1), (0.0, 0.0, 0.1)), ((0.1, 0.1, 0.1), (0.0, 0.0, 0.5))], (1, 1, 1, 1)
        )
        body = pybullet.createMultiBody(
            0, collision, visual, basePosition=[2, 1, 0], physicsClientId=physics.client
        )
        (_, _, low), (_, _, high) = pybullet.getAABB(body, physicsClientId=physics.client)
        assert (low, high) == pytest.approx((0.0, 0.6), abs=1e-3)
    finally:
        physics.close()


def test_a_step_integrates_and_a_closed_handle_says_so() -> None:
    physics = Physics(physics_step_s=1 / 240)
    ball = physics.box((0.0, 0.0, 1.0), (0.05, 0.05, 0.05), (1, 0, 0, 1))
    pybullet.changeDynamics(ball, -1, mass=1.0, physicsClientId=physics.client)
    for _ in range(24):
        physics.step()
    z = pybullet.getBasePositionAndOrientation(ball, physicsClientId=physics.client)[0][2]
    assert z < 1.0
    client = physics.client
    physics.close()
    physics.close()
    assert not pybullet.getConnectionInfo(client)["isConnected"]
    with pytest.raises(WorldError, match="closed"):
        physics.check_open()


def _crate(world: DarkoWorld, x: float, y: float) -> int:
    """A 0.2 kg crate on the floor (no obstacle, like a scene's item), settled and resting."""
    p, c = world.physics.p, world.physics.client
    shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=[0.1, 0.1, 0.1], physicsClientId=c)
    body = int(p.createMultiBody(0.2, shape, -1, basePosition=[x, y, 0.101], physicsClientId=c))
    for _ in range(50):
        world.physics.integrate()
    world.physics.rest(body)
    return body


def test_a_resting_body_is_static_until_the_robot_comes_near_and_rests_again_when_still() -> None:
    with DarkoWorld() as world:
        p, c = world.physics.p, world.physics.client
        crate = _crate(world, 1.2, 0.0)
        far = _crate(world, -3.0, 3.0)
        assert world.physics.resting == {crate: pytest.approx(0.2), far: pytest.approx(0.2)}
        assert p.getDynamicsInfo(crate, -1, physicsClientId=c)[0] == 0.0
        before = p.getBasePositionAndOrientation(crate, physicsClientId=c)[0]
        # The base drives through where the crate is: it is woken and pushed, as a dynamic body.
        motion, _ = drive(world, (2.5, 0.0, 0.0))
        assert motion.state == "succeeded", motion.reason
        after = p.getBasePositionAndOrientation(crate, physicsClientId=c)[0]
        assert after[0] > before[0] + 0.5
        assert far in world.physics.resting
        # Once the base has left and the crate is still, it rests again where it lies.
        drive(world, (-1.0, -3.0, 0.0))
        for _ in range(20):
            world.advance()
        assert world.physics.resting == {crate: pytest.approx(0.2), far: pytest.approx(0.2)}
        assert p.getBasePositionAndOrientation(crate, physicsClientId=c)[0] == pytest.approx(after, abs=0.01)


def test_the_kinematic_handle_steps_without_integrating() -> None:
    physics = KinematicPhysics(physics_step_s=1 / 240)
    try:
        p, c = physics.p, physics.client
        shape = p.createCollisionShape(p.GEOM_SPHERE, radius=0.1, physicsClientId=c)
        ball = p.createMultiBody(1.0, shape, -1, basePosition=[0, 0, 1], physicsClientId=c)
        for _ in range(10):
            physics.step()
        assert p.getBasePositionAndOrientation(ball, physicsClientId=c)[0] == pytest.approx((0, 0, 1))
        physics.integrate()  # settling a scene still integrates
        assert p.getBasePositionAndOrientation(ball, physicsClientId=c)[0][2] < 1.0
    finally:
        physics.close()
