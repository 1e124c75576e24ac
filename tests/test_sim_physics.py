"""The physics handle: a client with named bodies, box shapes, one floor, the step, and closing."""

from __future__ import annotations

import pybullet
import pytest

from godhs_bt.errors import WorldError
from godhs_bt.sim.physics import Physics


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
