"""Inverse kinematics of DARKO's arm by Levenberg-Marquardt (paper Sec. III-B, stage 4).

The fast geometric reach test picks chassis (CH) poses; IK then decides, for each pair of a CH
pose and an EE pose, whether the arm really reaches the EE pose from there ("if numerically
stable solutions exist, the mapping is added to the dictionary P_CH^EE"; the paper cites
Nakamura's damped least squares). This module solves one such pair on the arm-only model of
:meth:`Kinematics.with_base_locked`:

* error: the SE(3) log ``e = log6(oMf^-1 oMt)`` of the transform from the frame to the target,
  a 6-vector in the frame's own axes; its Jacobian is ``-Jlog6(fMt^-1) J_local``;
* step: ``dq = -J^T (J J^T + lambda I)^-1 e`` on the arm's joints only (the fingers keep
  their seed), then projected onto the joint limits;
* damping schedule: a step that lowers ``|e|`` is taken and lambda shrinks (towards
  Gauss-Newton, fast near the solution); one that does not is refused and lambda grows
  (towards a short gradient step), until lambda passes ``max_damping`` and the seed is given up;
* seeds: the caller's, the arm's home, the model's neutral configuration, then random
  configurations within the limits from a seeded generator, so results are reproducible;
* success: position error within ``position_tolerance_m`` (1 mm) and orientation error within
  ``orientation_tolerance_rad`` (0.5 deg), both measured on the final forward kinematics, and
  no self-collision and no scene collision (:mod:`godhs_bt.planning.collision`: the arm
  against the carrier's cloud, the walls and the floor) when checkers are given, neither at
  the solution nor on the straight joint-space moves to it that the caller names.

A target farther from the arm's first joint than :meth:`Kinematics.reach_bound` is refused
before any iteration, with that reason.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from godhs_bt.planning.collision import CollisionCheck, SceneCollision
from godhs_bt.planning.errors import IKError
from godhs_bt.planning.kinematics import Kinematics, KinematicsError


@dataclass(frozen=True)
class IKOptions:
    """How hard the solver tries, and what counts as reached.

    Attributes:
        position_tolerance_m: largest position error of a solution [m].
        orientation_tolerance_rad: largest orientation error of a solution [rad].
        max_iterations: iterations per seed.
        random_seeds: random seeds after the given, home and neutral ones.
        rng_seed: seed of the generator of the random seeds.
        initial_damping: lambda at the start of each seed.
        max_damping: above this lambda the seed is stuck (a local minimum or the limits).
        stall_iterations: a seed whose squared error has not fallen by ``stall_ratio`` over
            this many iterations is stuck too (0: never given up so): pressed against a joint
            limit, LM creeps on for dozens of iterations it cannot converge in.
        stall_ratio: the fall a descent must make over ``stall_iterations``.
    """

    position_tolerance_m: float = 1e-3
    orientation_tolerance_rad: float = math.radians(0.5)
    max_iterations: int = 100
    random_seeds: int = 8
    rng_seed: int = 0
    initial_damping: float = 1e-3
    max_damping: float = 1e6
    stall_iterations: int = 10
    stall_ratio: float = 0.9

    def __post_init__(self) -> None:
        for name in ("position_tolerance_m", "orientation_tolerance_rad", "initial_damping", "max_damping"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and value > 0 and math.isfinite(value)):
                raise IKError(f"IK option {name} must be a positive number, got {value!r}")
        for name in ("max_iterations", "random_seeds", "stall_iterations"):
            value = getattr(self, name)
            least = 1 if name == "max_iterations" else 0
            if not isinstance(value, int) or value < least:
                raise IKError(f"IK option {name} must be a whole number >= {least}, got {value!r}")
        if not 0 < self.stall_ratio < 1:
            raise IKError(f"IK option stall_ratio must lie between 0 and 1, got {self.stall_ratio!r}")


@dataclass
class IKResult:
    """The outcome of one IK request.

    Attributes:
        success: the target was reached within the tolerances (and, when tested, without
            self-collision or scene collision).
        q: the configuration reached (the best attempt on failure), in the model's order.
        position_error_m: distance between the frame and the target at ``q`` [m].
        orientation_error_rad: rotation angle between the frame and the target at ``q`` [rad].
        iterations: iterations over all seeds tried.
        seeds_tried: how many seeds were started.
        reason: why the request failed; empty on success.
        self_collision_checked: whether ``q`` was tested for self-collision (False when no
            checker was given).
        scene_collision_checked: whether ``q`` was tested against the scene.
        colliding_pairs: on a collision failure, the pairs in contact (at ``q`` or on a move
            to it): two links of the robot, or a link and an obstacle (``carrier``, ...).
        collision: on a collision failure, what the arm hit: ``self`` or ``scene``.
    """

    success: bool
    q: np.ndarray
    position_error_m: float
    orientation_error_rad: float
    iterations: int
    seeds_tried: int
    reason: str = ""
    self_collision_checked: bool = False
    scene_collision_checked: bool = False
    colliding_pairs: list[tuple[str, str]] = field(default_factory=list)
    collision: str = ""


def pose_error(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """(position error [m], rotation angle [rad]) between two 4x4 poses."""
    position = float(np.linalg.norm(a[:3, 3] - b[:3, 3]))
    cos = (float(np.trace(a[:3, :3].T @ b[:3, :3])) - 1.0) / 2.0
    return position, math.acos(max(-1.0, min(1.0, cos)))


class IKSolver:
    """Levenberg-Marquardt IK of one frame of an arm-only model (see the module docstring).

    Args:
        kinematics: the model, normally ``Kinematics(config).with_base_locked(ch_pose)``.
        frame: the frame to place (default: the camera's optical frame, the EE pose of GODHS).
        joints: the joints IK moves (default: the arm's seven joints); the others keep their
            value from the seed.
        options: tolerances, iterations and seeds.
        self_collision: a checker for solutions; None skips the test (and results say so).
        scene_collision: a checker of the arm against the scene at this model's CH pose
            (:class:`~godhs_bt.planning.collision.SceneCollision`); None skips it.
        shoulder_joint: the joint whose origin :meth:`Kinematics.reach_bound` measures from.

    Raises:
        KinematicsError: an unknown frame or joint.
    """

    def __init__(
        self,
        kinematics: Kinematics,
        frame: str | None = None,
        joints: Sequence[str] | None = None,
        options: IKOptions | None = None,
        self_collision: CollisionCheck | None = None,
        shoulder_joint: str | None = None,
        scene_collision: SceneCollision | None = None,
    ) -> None:
        self.pin = kinematics.pin
        self.kinematics = kinematics
        config = kinematics.config
        self.frame = frame or config.camera.frame
        self.options = options or IKOptions()
        self.self_collision = self_collision
        self.scene_collision = scene_collision
        self._checks = [
            (kind, check) for kind, check in (("self", self_collision), ("scene", scene_collision)) if check
        ]
        self.joints = tuple(joints or config.arm.joints)
        self._frame_id = kinematics.model.getFrameId(self.frame)
        kinematics.frame_pose(kinematics.q(), self.frame)  # checks the frame's name
        self._active = np.array([kinematics.q_index(name) for name in self.joints])
        self._lower = np.array(kinematics.model.lowerPositionLimit, dtype=float)
        self._upper = np.array(kinematics.model.upperPositionLimit, dtype=float)
        self._active_lower, self._active_upper = self._lower[self._active], self._upper[self._active]
        self._local = self.pin.ReferenceFrame.LOCAL
        shoulder = shoulder_joint or self.joints[0]
        self.reach_m = kinematics.reach_bound(shoulder, self.frame)
        self._shoulder_id = kinematics.model.getJointId(shoulder)
        self._home = kinematics.q(
            {name: value for name, value in zip(config.arm.joints, config.arm.home, strict=True)}
            if set(config.arm.joints) <= set(kinematics.joint_names)
            else {}
        )

    @property
    def home(self) -> np.ndarray:
        """The arm's home configuration (darko.yaml's ``arm.home``) in the model's order, a copy."""
        return np.array(self._home, dtype=float)

    def shoulder_position(self) -> np.ndarray:
        """Where the shoulder joint's origin is in the world [m]; it does not move with the arm."""
        model, data = self.kinematics.model, self.kinematics.data
        self.pin.forwardKinematics(model, data, self.kinematics.q())
        return np.array(data.oMi[self._shoulder_id].translation)

    def random_configuration(self, rng: np.random.Generator, base: np.ndarray | None = None) -> np.ndarray:
        """A configuration with the IK joints uniform within their limits, the others from ``base``."""
        q = np.array(self._home if base is None else base, dtype=float)
        q[self._active] = rng.uniform(self._lower[self._active], self._upper[self._active])
        return q

    def solve(
        self, target: np.ndarray, seed: np.ndarray | None = None, paths_from: Sequence[np.ndarray] = ()
    ) -> IKResult:
        """Place the frame at ``target`` (4x4 world pose).

        Args:
            target: the frame's wanted pose in the world, a rigid transform.
            seed: a first configuration to start from (e.g. the arm's current one).
            paths_from: configurations the arm will move from to the solution, in a straight
                line in joint space (the world's arm trajectories): with collision checkers,
                a solution counts only when each such move is free too
                (:meth:`path_collisions`), else the next seed is tried.

        Raises:
            IKError: ``target`` is not a 4x4 rigid transform, or ``seed`` has the wrong size.
        """
        target = _checked_target(target)
        if seed is not None and len(seed) != self.kinematics.nq:
            raise KinematicsError(
                f"an IK seed has {self.kinematics.nq} values "
                f"({', '.join(self.kinematics.joint_names)}), got {len(seed)}"
            )
        distance = float(np.linalg.norm(target[:3, 3] - self.shoulder_position()))
        if distance > self.reach_m:
            return self._refused(
                seed,
                f"the target is {distance:.3f} m from {self.joints[0]}, beyond the arm's reach "
                f"bound of {self.reach_m:.3f} m to {self.frame}",
            )
        touching = self.scene_collision.wrist_pairs(target) if self.scene_collision is not None else []
        if touching:
            pairs = ", ".join(f"{a}-{b}" for a, b in touching)
            refused = self._refused(seed, f"the hand at the target collides with the scene ({pairs})")
            refused.scene_collision_checked, refused.colliding_pairs = True, touching
            refused.collision = "scene"
            return refused
        target_se3 = self.pin.SE3(target[:3, :3].copy(), target[:3, 3].copy())
        options = self.options
        rng = np.random.default_rng(options.rng_seed)
        seeds = [s for s in (seed, self._home, self.kinematics.q()) if s is not None]
        seeds += [self.random_configuration(rng, seeds[0]) for _ in range(options.random_seeds)]
        best: IKResult | None = None
        collided: IKResult | None = None
        iterations = 0
        for tried, start in enumerate(seeds, start=1):
            start = np.clip(np.array(start, dtype=float), self._lower, self._upper)
            q, used = self._descend(start, target_se3)
            iterations += used
            position, orientation = pose_error(self.kinematics.frame_pose(q, self.frame), target)
            attempt = IKResult(False, q, position, orientation, iterations, tried)
            if self._within_tolerance(position, orientation):
                attempt.self_collision_checked = self.self_collision is not None
                attempt.scene_collision_checked = self.scene_collision is not None
                attempt.collision, attempt.colliding_pairs = self._collisions(q)
                for start in paths_from if not attempt.colliding_pairs else ():
                    attempt.collision, attempt.colliding_pairs = self._path_collisions(start, q)
                    if attempt.colliding_pairs:
                        break
                if not attempt.colliding_pairs:
                    attempt.success = True
                    return attempt
                collided = collided or attempt
            elif best is None or _cost(attempt) < _cost(best):
                best = attempt
        if collided is not None:
            pairs = ", ".join(f"{a}-{b}" for a, b in collided.colliding_pairs)
            what = "the robot itself" if collided.collision == "self" else "the scene"
            collided.reason = f"every solution found, or the arm's move to it, collides with {what} ({pairs})"
            collided.iterations, collided.seeds_tried = iterations, len(seeds)
            return collided
        assert best is not None
        best.iterations, best.seeds_tried = iterations, len(seeds)
        tolerance_deg = math.degrees(options.orientation_tolerance_rad)
        tolerances = f"{options.position_tolerance_m * 1000:g} mm, {tolerance_deg:g} deg"
        best.reason = (
            f"no seed of {len(seeds)} converged: best position error {best.position_error_m * 1000:.1f} mm, "
            f"orientation {math.degrees(best.orientation_error_rad):.2f} deg (tolerances {tolerances})"
        )
        return best

    def _refused(self, seed: np.ndarray | None, reason: str) -> IKResult:
        """A failure before any iteration: the seed (or home) kept, errors unknown."""
        q = np.array(self._home if seed is None else seed, dtype=float)
        return IKResult(False, q, math.nan, math.nan, iterations=0, seeds_tried=0, reason=reason)

    def path_collisions(
        self, start: np.ndarray, goal: np.ndarray, step_rad: float = 0.05
    ) -> list[tuple[str, str]]:
        """The pairs in contact somewhere on the straight joint-space move from ``start`` to
        ``goal``, sampled at most ``step_rad`` apart on every joint (the robot's own, then the
        scene's); empty when free (or no checker)."""
        return self._path_collisions(start, goal, step_rad)[1]

    def _collisions(self, q: np.ndarray) -> tuple[str, list[tuple[str, str]]]:
        """(``self`` or ``scene``, the pairs in contact) at ``q``; ("", []) when free."""
        for kind, check in self._checks:
            if check.collides(q):
                return kind, check.colliding_pairs(q)
        return "", []

    def _path_collisions(
        self, start: np.ndarray, goal: np.ndarray, step_rad: float = 0.05
    ) -> tuple[str, list[tuple[str, str]]]:
        if not self._checks:
            return "", []
        start, goal = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
        steps = max(1, math.ceil(float(np.max(np.abs(goal - start))) / step_rad))
        for fraction in np.linspace(0.0, 1.0, steps + 1)[1:-1]:
            kind, pairs = self._collisions(start + fraction * (goal - start))
            if pairs:
                return kind, pairs
        return "", []

    def _within_tolerance(self, position: float, orientation: float) -> bool:
        return (
            position <= self.options.position_tolerance_m
            and orientation <= self.options.orientation_tolerance_rad
        )

    def _error(self, q: np.ndarray, target: Any) -> tuple[np.ndarray, Any]:
        """The SE(3) log error at ``q`` and the frame-to-target transform it came from."""
        model, data = self.kinematics.model, self.kinematics.data
        self.pin.forwardKinematics(model, data, q)
        placement = self.pin.updateFramePlacement(model, data, self._frame_id)
        frame_to_target = placement.actInv(target)
        return np.array(self.pin.log6(frame_to_target).vector), frame_to_target

    def _descend(self, q: np.ndarray, target: Any) -> tuple[np.ndarray, int]:
        """Levenberg-Marquardt from ``q``; returns the last accepted configuration and iterations.

        The loop calls pinocchio and numpy's ufuncs directly (not :meth:`Kinematics.frame_jacobian`
        nor ``np.clip``): a plan runs tens of thousands of iterations, and their checks and
        wrappers took a third of its time. The arithmetic is theirs, to the last bit.
        """
        options = self.options
        pin, model, data = self.pin, self.kinematics.model, self.kinematics.data
        active, lower, upper = self._active, self._active_lower, self._active_upper
        stall, stall_ratio = options.stall_iterations, options.stall_ratio
        damping = options.initial_damping
        error, frame_to_target = self._error(q, target)
        cost = float(error @ error)
        costs = [cost]
        iteration = 0
        for iteration in range(1, options.max_iterations + 1):
            position, orientation = _log_errors(frame_to_target)
            if self._within_tolerance(position, orientation):
                return q, iteration - 1
            if stall and len(costs) > stall and costs[-1] > stall_ratio * costs[-1 - stall]:
                return q, iteration - 1
            local = np.array(pin.computeFrameJacobian(model, data, q, self._frame_id, self._local))
            jacobian = -np.array(pin.Jlog6(frame_to_target.inverse())) @ local[:, active]
            # J J^T once per iteration: a refused step only changes the damping.
            normal = jacobian @ jacobian.T
            while True:
                step = -jacobian.T @ np.linalg.solve(normal + damping * _EYE6, error)
                candidate = q.copy()
                candidate[active] = np.minimum(np.maximum(q[active] + step, lower), upper)
                candidate_error, candidate_transform = self._error(candidate, target)
                candidate_cost = float(candidate_error @ candidate_error)
                if candidate_cost < cost:
                    q, error, cost = candidate, candidate_error, candidate_cost
                    frame_to_target = candidate_transform
                    damping = max(damping / 3.0, 1e-9)
                    costs.append(cost)
                    break
                damping *= 4.0
                if damping > options.max_damping:
                    return q, iteration
        return q, iteration


_EYE6 = np.eye(6)


def _log_errors(frame_to_target: Any) -> tuple[float, float]:
    """(position error [m], rotation angle [rad]) of a frame-to-target transform (a pinocchio SE3)."""
    # Plain floats: a call per iteration, where numpy's norm and trace cost more than the sums.
    x, y, z = frame_to_target.translation.tolist()
    rotation = frame_to_target.rotation
    cos = (float(rotation[0, 0] + rotation[1, 1] + rotation[2, 2]) - 1.0) / 2.0
    return math.sqrt(x * x + y * y + z * z), math.acos(max(-1.0, min(1.0, cos)))


def _cost(result: IKResult) -> float:
    # A metre and a radian weigh alike, as in the log error the solver descends.
    return result.position_error_m + result.orientation_error_rad


def _checked_target(target: np.ndarray) -> np.ndarray:
    array = np.asarray(target, dtype=float)
    if array.shape != (4, 4) or not np.all(np.isfinite(array)):
        raise IKError(f"an IK target must be a finite 4x4 pose, got an array of shape {array.shape}")
    rotation = array[:3, :3]
    if (
        not np.allclose(rotation.T @ rotation, np.eye(3), atol=1e-6)
        or np.linalg.det(rotation) <= 0
        or not np.allclose(array[3], [0, 0, 0, 1])
    ):
        raise IKError(
            "an IK target must be a rigid transform: orthonormal rotation, det +1, last row 0 0 0 1"
        )
    return array


__all__ = ["IKOptions", "IKResult", "IKSolver", "pose_error"]
