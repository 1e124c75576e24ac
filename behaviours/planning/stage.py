"""The shape every planning stage shares: inputs gathered in the tick, work done on the planner's
threads, results written in the tick, and every failure a reason.

A stage is one step of the pose planner (a carrier's cloud, its feature map, EE poses, CH poses,
their order). Its work is a library call (:mod:`godhs_bt.planning`, :mod:`godhs_bt.navigation`):
the stage gathers the call's inputs from the blackboard and the world (:meth:`PlanningStage.gather`),
runs it (:meth:`PlanningStage.work`, on the session's planner threads for the slow ones, so that a
tick never waits: RUNNING until it is done) and writes what it made (:meth:`PlanningStage.done`).
A :class:`~godhs_bt.errors.GodhsError` at any of the three (an empty cloud, a feature no pose can
see, no free CH pose, IK failing everywhere) ends the stage with FAILURE, the reason as its
feedback, an ``error`` event in the log and the reason on the blackboard (``{plan_reason}``), so
that a search can move on to the next feature.
"""

from __future__ import annotations

from concurrent.futures import Future
from typing import ClassVar, Generic, TypeVar

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.errors import GodhsError
from godhs_bt.events import Error
from godhs_bt.params import Key, Param
from godhs_bt.vocabulary import FailureCause

Inputs = TypeVar("Inputs")
Result = TypeVar("Result")

# What writes the planner's inputs: the world's model of the scene, or the robot's own map.
_CLOUD_WRITERS = "GetCarrierCloud or GetMappedCarrier"

REASON = Key(
    "reason", "write", "why the plan failed, for the search to move on", default="{plan_reason}", log=True
)
CLOUD = Key(
    "cloud",
    "read",
    "the carrier's cloud (CarrierCloud)",
    default="{carrier_cloud}",
    written_by=_CLOUD_WRITERS,
)
FLOOR = Key("floor", "read", "the floor map (FloorMap)", default="{floor_map}", written_by=_CLOUD_WRITERS)

CAMERA_PARAMS = (
    Param(
        "fov_deg",
        list,
        "[horizontal, vertical] field of view to plan for (deg); [] for darko.yaml's",
        default=[],
    ),
    Param("max_depth_m", float, "the farthest a feature point counts as seen (m)", default=1.5, minimum=0.1),
)


class PlanningStage(Behaviour, Generic[Inputs, Result]):
    """A planning stage (see the module docstring): RUNNING while its work runs, SUCCESS when it
    wrote the result, FAILURE with the reason. Not registered itself.

    Subclasses give :meth:`gather`, :meth:`work` and :meth:`done`; ``background`` False runs the
    work in the tick (a stage that takes milliseconds).
    """

    background: ClassVar[bool] = True
    _future: Future[Result] | None = None
    _inputs: tuple[Inputs] | None = None
    _refusal: GodhsError | None = None

    def gather(self) -> Inputs:
        """The work's inputs, read in the tick when the stage starts.

        Raises:
            GodhsError: the stage cannot start; the message is its reason.
        """
        raise NotImplementedError

    def work(self, inputs: Inputs) -> Result:
        """The library call, on a planner thread when ``background``.

        Raises:
            GodhsError: the plan failed; the message is its reason.
        """
        raise NotImplementedError

    def done(self, result: Result) -> str:
        """Write ``result`` to the blackboard, in the tick; returns the feedback message.

        Raises:
            GodhsError: the result does not do (written all the same); the message is the reason.
        """
        raise NotImplementedError

    def initialise(self) -> None:
        self._future, self._inputs, self._refusal = None, None, None
        try:
            inputs = self.gather()
        except GodhsError as exc:
            self._refusal = exc
            return
        self._inputs = (inputs,)
        if self.background:
            self._future = self.services.caches.pool().submit(self.work, inputs)
            # The runner paces the world's time by pending work as by a pending query (llm_time):
            # by default a robot waits as long for its planner as the planner takes.
            self.services.pending_queries.add(self._future)
            self.services.pending_planning.add(self._future)

    def update(self) -> Status:
        if self._refusal is not None:
            return self.refuse(str(self._refusal), self._refusal.cause)
        future = self._future
        if self.background and (future is None or not future.done()):
            self.feedback_message = "planning"
            return Status.RUNNING
        try:
            if future is not None:
                self.services.pending_queries.discard(future)
                self.services.pending_planning.discard(future)
                self._future = None
                result = future.result()
            else:
                assert self._inputs is not None
                result = self.work(self._inputs[0])
            self.feedback_message = self.done(result)
        except GodhsError as exc:
            return self.refuse(str(exc), exc.cause)
        finally:
            self._release()
        return Status.SUCCESS

    def _release(self) -> None:
        """Let go of the inputs the work was given: the behaviour stays in the tree for the rest of
        the episode, one per carrier feature, and would hold every feature's cloud, floor map and
        plans (some megabytes each) to its end."""
        self._inputs = None

    def refuse(self, reason: str, cause: FailureCause | None = None) -> Status:
        """FAILURE with ``reason`` as the feedback, on the blackboard and as an error event (of
        ``cause``, when known)."""
        self.feedback_message = reason
        self.write("reason", f"{self.name}: {reason}")
        self.events.emit(Error(node=self.name, message=reason, cause=cause))
        return Status.FAILURE

    def terminate(self, new_status: Status) -> None:
        if self._future is not None:
            # The thread cannot be interrupted; its result is dropped.
            self._future.cancel()
            self.services.pending_queries.discard(self._future)
            self.services.pending_planning.discard(self._future)
            self._future = None
        self._release()


__all__ = ["CAMERA_PARAMS", "CLOUD", "FLOOR", "REASON", "PlanningStage"]
