"""DetermineCHPoses and CHToEEPoses: the greedy choice of CH poses and the IK of each pair, in rounds.

The greedy choice (the paper's "one point" per EE pose connected) takes the free candidate
(:mod:`godhs_bt.planning.chassis_candidates`) reaching most EE poses not yet reached, until all
are or none adds any; each (CH, EE) pair is then verified by IK
(:class:`~godhs_bt.planning.chassis.IKVerifier`). A :class:`CHPlanner` takes EE poses in rounds,
so that the EE stage can replace the poses IK refused and have the replacements tried where
the robot stops anyway; :func:`determine_ch_poses` is one round.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from godhs_bt.planning.chassis import (
    ArmReach,
    ChassisOptions,
    CHPlan,
    CHPose,
    FreeSpace,
    IKVerifier,
    reach_reason,
    scene_obstacles,
)
from godhs_bt.planning.chassis_blockers import no_pose_reason
from godhs_bt.planning.chassis_candidates import free_ch_candidates, reach_matrix
from godhs_bt.planning.errors import ChassisError
from godhs_bt.planning.features import FootprintGrid
from godhs_bt.planning.kinematics import Kinematics
from godhs_bt.planning.own_base import BASE_HIDES_MAX, hidden_shares
from godhs_bt.planning.viewpoints import EEPose

if TYPE_CHECKING:
    from godhs_bt.catalogue import CarrierBox


def determine_ch_poses(
    ee_poses: Sequence[EEPose],
    carrier: FootprintGrid,
    free: FreeSpace,
    kinematics: Kinematics,
    reach: ArmReach | None = None,
    options: ChassisOptions | None = None,
    carrier_points: np.ndarray | None = None,
    scene_points: np.ndarray | None = None,
    known_candidates: tuple[list[CHPose], int] | None = None,
    name: str = "the carrier",
    box: CarrierBox | None = None,
) -> CHPlan:
    """DetermineCHPoses and CHToEEPoses: CH poses reaching ``ee_poses``, verified by IK.

    Args:
        ee_poses: the EE (camera) poses to reach.
        carrier: the carrier's footprint M_C* (never stood on).
        free: where the base may stand.
        kinematics: DARKO's full model.
        reach: the arm's reach (default: sampled from ``kinematics``).
        options: rings, yaws, margins and verification.
        carrier_points: the carrier's cloud and its door's sweep (N x 3), which the reach's
            folded-arm overhang keeps off (see
            :func:`~godhs_bt.planning.chassis_candidates.free_ch_candidates`); None: not tested.
        scene_points: the carrier's cloud as it stands now (M_C, its door where it is, no
            sweep), which IK solutions and the arm's moves must keep off with the walls and
            the floor (:func:`~godhs_bt.planning.chassis.scene_obstacles`); None: the scene is
            not tested.
        known_candidates: :func:`~godhs_bt.planning.chassis_candidates.free_ch_candidates` of
            these arguments, when the caller has them already (the EE stage's reach test asks
            for them too).
        name: the carrier's name, and ``box`` its box, for the messages: a failure names the
            side of the carrier where the base would stand and what takes the floor there
            (:func:`~godhs_bt.planning.chassis_blockers.no_pose_reason`).

    Raises:
        ChassisError: no EE pose, no free candidate, or no free candidate reaching any EE pose.
    """
    planner = CHPlanner(
        carrier, free, kinematics, reach, options, carrier_points, scene_points, known_candidates, name, box
    )
    planner.add(ee_poses)
    return planner.plan()


class CHPlanner:
    """DetermineCHPoses over EE poses given in rounds: :meth:`add` the first ones, then more (the
    replacements of those IK refused), and :meth:`plan` the result.

    Each round chooses greedily among the free candidates for its EE poses, after the CH poses
    chosen so far (a replacement is tried first where the robot stops anyway), and the IK at
    each CH pose goes on from the solutions found there in earlier rounds, so every move
    between two of them is tested, whatever round they came from. The arguments are those of
    :func:`determine_ch_poses`.

    Raises:
        ChassisError: no free candidate round the carrier (at construction).
    """

    def __init__(
        self,
        carrier: FootprintGrid,
        free: FreeSpace,
        kinematics: Kinematics,
        reach: ArmReach | None = None,
        options: ChassisOptions | None = None,
        carrier_points: np.ndarray | None = None,
        scene_points: np.ndarray | None = None,
        known_candidates: tuple[list[CHPose], int] | None = None,
        name: str = "the carrier",
        box: CarrierBox | None = None,
    ) -> None:
        self.options = options = options or ChassisOptions()
        if not carrier.cells.any():
            raise ChassisError("the carrier's footprint grid has no occupied cell")
        config = kinematics.config
        self.reach = reach = reach or ArmReach.from_kinematics(kinematics)
        self.carrier, self.free, self.kinematics = carrier, free, kinematics
        self.scene_points, self.carrier_points, self.name, self.box = scene_points, carrier_points, name, box
        self.free_candidates, self.candidates = known_candidates or free_ch_candidates(
            carrier, free, config, options, reach.overhang, carrier_points
        )
        if not self.free_candidates:
            why = no_pose_reason([], carrier, free, config, reach, options, carrier_points, name, box)
            raise ChassisError(
                f"no free chassis pose around {name}: all {self.candidates} candidates on rings "
                f"{', '.join(f'{c:g}' for c in options.clearances_m)} m from it are blocked: {why}"
            )
        self.ee_poses: list[EEPose] = []
        self.reaches = np.zeros((len(self.free_candidates), 0), dtype=bool)
        self.distances = np.zeros((len(self.free_candidates), 0))
        # Candidate -> its (EE index, configuration) pairs, in the order chosen.
        self.assignments: dict[int, list[tuple[int, np.ndarray | None]]] = {}
        self.unreached: dict[int, str] = {}
        self.ik_ms: list[float] = []
        self._verifier = (
            IKVerifier(kinematics, self.free_candidates, options, self.ik_ms, reach.shapes)
            if options.verify_ik
            else None
        )

    def add(self, ee_poses: Sequence[EEPose], sights: Sequence[np.ndarray] | None = None) -> list[int]:
        """Reach ``ee_poses`` (appended to those added before); the indices of those that stay unreached.

        With ``sights``, the points each EE pose is to see (N x 3 [m] each): a CH pose whose base
        would hide more than :data:`~godhs_bt.planning.own_base.BASE_HIDES_MAX` of them does not
        take that pose where another hides less (:meth:`_base_in_view`).

        Raises:
            ChassisError: no EE pose was ever added, or no free candidate reaches any EE pose
                of the first round.
        """
        first = len(self.ee_poses)
        if not ee_poses and not first:
            raise ChassisError("no EE pose to reach: plan the EE poses first")
        reaches, distances = reach_matrix(ee_poses, self.free_candidates, self.reach, self.options)
        if not first and not reaches.any():
            why = no_pose_reason(
                ee_poses, self.carrier, self.free, self.kinematics.config, self.reach, self.options,
                self.carrier_points, self.name, self.box,
            )  # fmt: skip
            raise ChassisError(
                f"no free chassis pose reaches any of the {len(ee_poses)} EE poses: "
                + (
                    why
                    or f"the nearest is {distances.min():.2f} m from a shoulder to the wrist they need, "
                    f"the arm reaches {self.options.reach_scale * self.reach.max_reach_m:.2f} m"
                )
            )
        reaches &= ~self._base_in_view(ee_poses, sights, reaches)
        self.ee_poses += list(ee_poses)
        self.reaches = np.hstack([self.reaches, reaches])
        self.distances = np.hstack([self.distances, distances])
        new = list(range(first, len(self.ee_poses)))
        # The CH poses chosen so far first, then the greedy choice for this round's EE poses.
        chosen = list(self.assignments)
        chosen += [c for c in _greedy_cover(reaches) if c not in self.assignments]
        if self._verifier is None:
            for candidate in chosen:
                self.assignments.setdefault(candidate, [])
            for ee in new:
                reaching = [c for c in chosen if self.reaches[c, ee]]
                if reaching:
                    self.assignments[reaching[0]].append((ee, None))
                else:
                    self.unreached[ee] = reach_reason(self.distances[:, ee], self.reach, self.options)
            return [ee for ee in new if ee in self.unreached]
        self._obstacles_for([int(c) for c in np.flatnonzero(reaches.any(axis=1))])
        failures = self._verifier.verify(
            self.ee_poses, new, chosen, self.reaches, self.distances, self.reach, self.assignments
        )
        self.unreached.update(failures)
        return sorted(failures)

    def _base_in_view(
        self, ee_poses: Sequence[EEPose], sights: Sequence[np.ndarray] | None, reaches: np.ndarray
    ) -> np.ndarray:
        """CH x EE: the reaching pairs whose base would hide more of the EE pose's ``sights`` than
        :data:`~godhs_bt.planning.own_base.BASE_HIDES_MAX`, where another reaching CH pose hides
        less: where every one hides as much (the floor beside a bed in a narrow gap, seen from
        over the base standing in it), the least are kept, the rest being the gap's cost."""
        if sights is None or self.reach.base_box is None:
            return np.zeros_like(reaches)
        shares = hidden_shares(self.free_candidates, ee_poses, sights, self.reach.base_box, reaches)
        least = np.where(reaches, shares, np.inf).min(axis=0, initial=np.inf)
        return np.asarray(reaches & (shares > np.maximum(BASE_HIDES_MAX, least)[None, :]))

    def reachable(self, pose: EEPose) -> bool:
        """Whether IK places the camera at ``pose`` from one of the first ``ik_tries`` free
        candidates that reach it by the fast test, the solution and the move to it from home
        free: a test of the pose alone, which the plan does not keep."""
        reaches, _ = reach_matrix([pose], self.free_candidates, self.reach, self.options)
        candidates = [int(c) for c in np.flatnonzero(reaches[:, 0])][: self.options.ik_tries]
        if not candidates or self._verifier is None:
            return bool(candidates)
        self._obstacles_for(candidates)
        return any(self._verifier.solve(c, pose, keep=False)[0] is not None for c in candidates)

    def _obstacles_for(self, candidates: Sequence[int]) -> None:
        """The scene round each of ``candidates`` that has none yet, for IK's collision test."""
        assert self._verifier is not None
        if not (self.options.scene_collision and self.scene_points is not None):
            return
        wanted = [c for c in candidates if c not in self._verifier.obstacles]
        if wanted:
            shoulders = np.array([self.reach.shoulder_in_world(self.free_candidates[c]) for c in wanted])
            obstacles = scene_obstacles(
                self.scene_points, self.carrier, self.free, shoulders, self.reach, self.options
            )
            self._verifier.obstacles.update(dict.fromkeys(wanted, obstacles))

    def plan(self) -> CHPlan:
        """The CH poses with at least one EE pose, in the order chosen, and what stayed unreached."""
        order = [c for c in self.assignments if self.assignments[c]]
        return CHPlan(
            poses=[self.free_candidates[c] for c in order],
            assignments=[self.assignments[c] for c in order],
            unreached=dict(sorted(self.unreached.items())),
            candidates=self.candidates,
            free_candidates=len(self.free_candidates),
            ik_ms=self.ik_ms,
        )


def _greedy_cover(reaches: np.ndarray) -> list[int]:
    covered = np.zeros(reaches.shape[1], dtype=bool)
    chosen: list[int] = []
    while True:
        gains = (reaches & ~covered).sum(axis=1)
        best = int(np.argmax(gains))
        if gains[best] == 0:
            return chosen
        chosen.append(best)
        covered |= reaches[best]


__all__ = ["CHPlanner", "determine_ch_poses"]
