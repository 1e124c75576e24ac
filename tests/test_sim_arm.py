"""DARKO's arm in pybullet, in both fidelities: synchronised, speed-limited trajectories, refusals,
collisions, stopping."""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

import numpy as np
import pytest

from godhs_bt.robots.config import load_robot_config
from godhs_bt.sim.arm import ArmMotion
from godhs_bt.sim.world import DarkoWorld

# A box beside the hand's path when panda_joint1 turns from home to 1.5 rad.
SHELF = ("the shelf", (-0.5, -0.21, 1.12), (0.05, 0.05, 0.05))
# From home, bending the wrist (panda_joint6) to near its lower limit folds the hand onto the
# forearm: panda_link7 runs into panda_link5 on the way.
FOLDED = {"panda_joint6": -0.08}
REACHABLE = [0.8, -0.3, -0.5, -1.6, 0.6, 1.2, 0.3]


@pytest.fixture
def world(fidelity: str) -> Iterator[DarkoWorld]:
    with DarkoWorld(fidelity=fidelity) as w:
        yield w


def joints(world: DarkoWorld) -> np.ndarray:
    return np.array(list(world.arm_joints().values()))


def move(
    world: DarkoWorld, target: Mapping[str, Any] | Sequence[Any] | str, max_ticks: int = 300
) -> tuple[ArmMotion, list[np.ndarray]]:
    """Run an arm motion to its end; the joint positions before the first tick and after each."""
    motion = world.move_arm(target)
    samples = [joints(world)]
    while not motion.done and len(samples) <= max_ticks:
        world.advance()
        samples.append(joints(world))
    return motion, samples


def closest_m(world: DarkoWorld, link_a: str, link_b: str) -> float:
    """The distance between two of the robot's links [m], negative when they overlap, 1 m when farther."""
    p, robot = world.physics.p, world.robot.body
    points = p.getClosestPoints(
        robot,
        robot,
        1.0,
        world.robot.link_index(link_a),
        world.robot.link_index(link_b),
        physicsClientId=world.physics.client,
    )
    return min((point[8] for point in points), default=1.0)


def test_the_arm_reaches_a_target_within_tolerance(world: DarkoWorld) -> None:
    motion, samples = move(world, REACHABLE)
    assert motion.state == "succeeded", motion.reason
    assert len(samples) > 10
    assert joints(world) == pytest.approx(REACHABLE, abs=world.config.arm.joint_tolerance_rad)
    assert motion.target == dict(zip(world.config.arm.joints, REACHABLE, strict=True))
    # It stays there.
    for _ in range(10):
        world.advance()
    assert joints(world) == pytest.approx(REACHABLE, abs=world.config.arm.joint_tolerance_rad)


def test_joint_speeds_stay_within_the_scaled_limits(world: DarkoWorld) -> None:
    arm = world.config.arm
    _, samples = move(world, REACHABLE)
    per_tick = np.abs(np.diff(samples, axis=0)) / world.tick_period_s
    limits = np.array(arm.max_joint_speed_radps) * arm.speed_scale
    assert (per_tick <= limits * 1.02).all(), (per_tick / limits).max(axis=0)
    # The slowest joint sets the pace: it goes near its limit, not far below it.
    assert (per_tick / limits).max() >= 0.9


def test_all_joints_start_and_arrive_together(world: DarkoWorld) -> None:
    start = joints(world)
    motion, samples = move(world, REACHABLE)
    assert motion.state == "succeeded"
    travel = np.array(REACHABLE) - start
    progress = (np.array(samples) - start) / travel  # 0 at the start, 1 at the target, per joint
    spread = progress.max(axis=1) - progress.min(axis=1)
    assert spread.max() <= 0.02
    # Every joint moves from the first tick and none is done before the last ticks.
    assert (progress[1] > 0).all()
    assert (progress[len(samples) // 2] < 0.9).all()


def test_a_partial_target_keeps_the_other_joints(world: DarkoWorld) -> None:
    before = world.arm_joints()
    motion, _ = move(world, {"panda_joint1": 0.5, "panda_joint7": 0.0})
    assert motion.state == "succeeded"
    after = world.arm_joints()
    tolerance = world.config.arm.joint_tolerance_rad
    assert after["panda_joint1"] == pytest.approx(0.5, abs=tolerance)
    assert after["panda_joint7"] == pytest.approx(0.0, abs=tolerance)
    for name in ("panda_joint2", "panda_joint3", "panda_joint4", "panda_joint5", "panda_joint6"):
        assert after[name] == pytest.approx(before[name], abs=tolerance)


def test_home_is_a_named_target(world: DarkoWorld) -> None:
    move(world, REACHABLE)
    motion, _ = move(world, "home")
    assert motion.state == "succeeded"
    assert joints(world) == pytest.approx(world.config.arm.home, abs=world.config.arm.joint_tolerance_rad)


@pytest.mark.parametrize(
    ("target", "words"),
    [
        ({"panda_joint4": 0.5}, "panda_joint4 = 0.5 rad is beyond its limits [-3.1416, 0.0]"),
        ([0.0, 0.0, 0.0, -1.0, 0.0, 4.0, 0.0], "panda_joint6 = 4 rad is beyond its limits [-0.0873, 3.8223]"),
        ({"elbow": 0.5}, "the arm has no joint 'elbow'; valid choices: panda_joint1, panda_joint2,"),
        ([0.0] * 6, "an arm target lists 7 joint positions (panda_joint1, "),
        ({"panda_joint1": "left"}, "panda_joint1 = 'left' is not a joint position"),
        ({"panda_joint1": float("nan")}, "panda_joint1 = nan is not a joint position"),
        ("stow", "the arm has no configuration named 'stow'; valid choices: home"),
        (42, "an arm target is a list of 7 joint positions"),
    ],
)
def test_a_target_the_arm_cannot_take_is_refused_with_the_reason(
    world: DarkoWorld, target: Any, words: str
) -> None:
    before = joints(world)
    motion = world.move_arm(target)
    assert motion.state == "refused"
    assert words in motion.reason
    for _ in range(5):
        world.advance()
    assert joints(world) == pytest.approx(before, abs=1e-3)


def test_a_box_in_the_path_stops_the_arm_with_its_name(world: DarkoWorld) -> None:
    name, center, half = SHELF
    world.add_box(name, center, half)
    motion, _ = move(world, {"panda_joint1": 1.5})
    assert motion.state == "collided"
    assert motion.reason == "panda_hand touches the shelf"
    stopped_at = joints(world)[0]
    assert 0.05 < stopped_at < 1.0
    # Stopped where it touched: it neither goes on nor pushes into the box.
    for _ in range(10):
        world.advance()
    assert joints(world)[0] == pytest.approx(stopped_at, abs=0.01)


def test_after_a_collision_the_arm_moves_away_but_not_further_in(world: DarkoWorld) -> None:
    name, center, half = SHELF
    world.add_box(name, center, half)
    motion, _ = move(world, {"panda_joint1": 1.5})
    assert motion.state == "collided"
    further, _ = move(world, {"panda_joint1": 1.5})
    assert further.state == "collided" and "the shelf" in further.reason
    back, _ = move(world, "home")
    assert back.state == "succeeded", back.reason


def test_folding_the_arm_into_itself_stops_it_with_a_self_collision(world: DarkoWorld) -> None:
    # The target itself is in collision: panda_link5 and panda_link7 overlap there.
    with DarkoWorld(walls=False) as probe:
        probe.robot.reset_joints(["panda_joint6"], [FOLDED["panda_joint6"]])
        assert closest_m(probe, "panda_link5", "panda_link7") < -0.005
    assert closest_m(world, "panda_link5", "panda_link7") > 0.01  # not at home
    motion, _ = move(world, FOLDED)
    assert motion.state == "collided"
    assert motion.reason == "self-collision: panda_link5 touches panda_link7"
    # It stopped on touching, before the links sank into each other.
    assert -0.01 < closest_m(world, "panda_link5", "panda_link7") <= 0.0
    assert world.arm_joints()["panda_joint6"] > 0.05
    # And it can unfold again.
    back, _ = move(world, "home")
    assert back.state == "succeeded", back.reason


def test_leaning_the_arm_onto_the_base_is_a_self_collision(world: DarkoWorld) -> None:
    motion, _ = move(world, {"panda_joint2": 1.5})
    assert motion.state == "collided"
    assert motion.reason.startswith("self-collision: panda_") and motion.reason.endswith("touches base_link")


def test_the_home_pose_has_no_self_contacts_and_neighbours_are_not_checked(world: DarkoWorld) -> None:
    for _ in range(3):
        world.advance()
    assert world.arm.contacts() == {}
    names = {(world.arm.link_names[a], world.arm.link_names[b]) for a, b in world.arm.self_pairs}
    assert ("panda_link5", "panda_link7") in names
    assert ("base_link", "panda_hand") in names
    assert ("panda_link3", "panda_link4") not in names  # joined by panda_joint4
    assert ("panda_link7", "panda_hand") not in names  # joined through panda_link8
    assert ("panda_leftfinger", "panda_rightfinger") not in names  # touching by design


def test_self_contacts_are_those_of_every_pair_measured(world: DarkoWorld) -> None:
    # contacts() measures only the pairs whose bounding boxes overlap; over random configurations
    # (many of them folding the arm into itself) it finds every self-contact measuring all finds.
    p, c, robot = world.physics.p, world.physics.client, world.robot.body
    arm = world.arm
    low, high = np.array([arm.limits_rad[n] for n in arm.joints]).T
    rng = np.random.default_rng(7)
    touching = 0
    for _ in range(60):
        world.robot.reset_joints(arm.joints, rng.uniform(low, high).tolist())
        world.physics.step()
        found = {key for key in arm.contacts() if key[1] == robot}
        every = set()
        for a, b in arm.self_pairs:
            if p.getClosestPoints(robot, robot, 0.0, a, b, physicsClientId=c):
                every.add((a, robot, b) if a in arm.arm_links else (b, robot, a))
        assert found == every
        touching += bool(every)
    assert touching >= 5  # the check saw self-contacts, not only free configurations


def test_stop_arm_holds_it_where_it_is(world: DarkoWorld) -> None:
    motion = world.move_arm({"panda_joint1": 2.0})
    for _ in range(10):
        world.advance()
    world.stop_arm()
    assert motion.state == "stopped" and motion.reason == "stopped on request"
    for _ in range(5):
        world.advance()
    then = joints(world)
    for _ in range(10):
        world.advance()
    assert joints(world) == pytest.approx(then, abs=0.01)
    assert 0.1 < then[0] < 1.9


def test_a_new_motion_replaces_the_running_one(world: DarkoWorld) -> None:
    first = world.move_arm({"panda_joint1": 2.0})
    for _ in range(5):
        world.advance()
    second, _ = move(world, {"panda_joint1": -0.5})
    assert first.state == "stopped" and "replaced" in first.reason
    assert second.state == "succeeded"


def test_a_motion_that_cannot_settle_ends_with_the_reason() -> None:
    # Dynamic only: the kinematic arm sets its joints, so it always settles.
    config = load_robot_config()
    exact = dataclasses.replace(config, arm=dataclasses.replace(config.arm, joint_tolerance_rad=0.0))
    with DarkoWorld(exact) as world:
        motion, _ = move(world, {"panda_joint1": 0.3})
    assert motion.state == "blocked"
    assert "did not settle" in motion.reason and "after the trajectory ended" in motion.reason


def test_the_base_drives_while_the_arm_holds_and_both_move_at_once(world: DarkoWorld) -> None:
    base = world.move_base((2.0, 0.0, 0.0))
    for _ in range(300):
        if base.done:
            break
        world.advance()
    assert base.state == "succeeded"
    assert joints(world) == pytest.approx(world.config.arm.home, abs=world.config.arm.joint_tolerance_rad)
    base = world.move_base((0.0, 1.0, 0.5))
    arm = world.move_arm(REACHABLE)
    for _ in range(300):
        if base.done and arm.done:
            break
        world.advance()
    assert base.state == "succeeded" and arm.state == "succeeded"


def test_the_arm_is_deterministic() -> None:
    runs = []
    for _ in range(2):
        with DarkoWorld(seed=1) as w:
            move(w, REACHABLE)
            runs.append(joints(w).tolist())
    assert runs[0] == runs[1]
