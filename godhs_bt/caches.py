"""What a session's planners remember, and the threads they plan on: one owner for them all.

The pose planner and the route planners are pure functions of their inputs, and slow: a
feature's plan takes hundreds of milliseconds, a home's route lattice some megabytes and a
second. A search benchmark runs the same tree in the same explored home for target after target,
and asks for the same plans and routes again and again; so they are remembered, by the content
of what they were made from (:mod:`godhs_bt.planning.memo`).

They are remembered here, by a :class:`Caches` object, never by a module: a
:class:`~godhs_bt.session.Session` makes one (or is handed one) and its services carry it to every
behaviour (``self.services.caches``); the library functions that use a cache take it as an
argument. So two sessions in one process share nothing, and what a cache holds lives as long as
its owner: the episode runner hands one to every search of the same explored home, so that a
worker keeps its plans and routes from one search to the next, and drops them with the home.
Nothing is forgotten between episodes; every cache has a bound instead, below, so that a worker
running episode after episode holds no more than it did during one.

Built light: no numpy, no pinocchio, no thread until a planner first asks (the registry builds
services for every node of a spec it loads).
"""

from __future__ import annotations

import concurrent.futures
import threading
import weakref
from typing import TYPE_CHECKING

from godhs_bt.planning.memo import Memo
from godhs_bt.planning.plan_memo import PLANS, PlanMemo

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import NDArray

    from godhs_bt.capabilities import FloorMap
    from godhs_bt.catalogue import CarrierBox
    from godhs_bt.mapping.lattice import LatticePlanner
    from godhs_bt.navigation.routes import Leg, RoutePlanners
    from godhs_bt.planning.features import FootprintGrid
    from godhs_bt.planning.inspection import CarrierCloud
    from godhs_bt.planning.robot import RobotModel

# How many routes are remembered by the content of their floor map and cloud and their two ends
# (:func:`~godhs_bt.navigation.routes.content_of`): a search of an explored home for another target
# drives the routes the last one drove, and each one planned takes tens of milliseconds of a tick.
ROUTES = 4096
# The route planners' lattices by the content of the floor map and cloud they were made for (a
# few, some megabytes each), and the reachable grids by that and the start (tens of kilobytes
# each): every feature of a carrier gets a floor map object of its own (GetMappedCarrier makes
# one each time), of the same content while no contact was marked; DetermineEEPoses and
# DetermineCHPoses ask for the same grid one after the other; and a search of an explored home
# for another target asks for the grids the last one asked for, from the same poses.
LATTICES, REACHABLE = 4, 512
# How many floor maps and clouds keep the planners their routes share
# (:func:`~godhs_bt.navigation.routes.route_planners`): the carrier being inspected, and the one
# before (a route back to it after a step out).
ROUTE_PLANNERS = 2
# How many carriers' boxes and approach poses are remembered, by the digest of what each was made
# from: a search of an explored home for another target asks for the same carriers' boxes on the
# same map (some 30 ms each) and their approaches (20 ms).
CARRIERS = 1024
# The dilations' spectra (:mod:`godhs_bt.mapping.dilation`): a 20 m x 15 m floor of 5 cm cells
# has spectra of about half a megabyte.
SPECTRA = 96
# The route planners' structuring elements, by box, heading, cell size and margin: a few headings
# of two boxes, asked for on every floor map.
KERNELS = 512
# Robot models by URDF: DARKO's, and one a test or a user swaps in.
ROBOT_MODELS = 2
# The planner's threads: the EE and CH stages of one feature, and a route matrix beside them.
PLANNER_THREADS = 2


class LastDigest:
    """The last floor map and cloud each thread digested, by identity, with their digest.

    A behaviour asks for its routes at each of its phases, and SortPoses for every pair of its CH
    poses, with the same objects (the planner's thread and the tick's each with their own), so the
    digest of the last pair is not worked out again. Weak references: what was digested last is
    not kept past the episode that made it.
    """

    def __init__(self) -> None:
        self._local = threading.local()

    def get(self, floor: FloorMap, cloud: CarrierCloud | None) -> str | None:
        """The digest of ``floor`` and ``cloud`` when they are this thread's last pair, else None."""
        last: tuple[weakref.ref[FloorMap], weakref.ref[CarrierCloud], str] | None = getattr(
            self._local, "pair", None
        )
        if last is not None and last[0]() is floor and last[1]() is cloud:
            return last[2]
        return None

    def put(self, floor: FloorMap, cloud: CarrierCloud | None, content: str) -> None:
        """Remember ``content`` as the digest of this thread's last pair."""
        try:
            self._local.pair = (weakref.ref(floor), weakref.ref(cloud), content)
        except TypeError:  # an object without weak references (None for no cloud) is digested each time
            self._local.pair = None


class Caches:
    """Every cache of one session's planners, and their thread pool (see the module docstring).

    Attributes:
        routes: legs of a route by the content of its floor map and cloud and its two ends.
        lattices: the margin-free lattice planners of a floor map and cloud, by content.
        reachable: the cells a route from a start can end in, by content and start.
        route_planners: what the routes on one floor map and cloud share, by content.
        plans: the EE and CH stages' plans (:class:`~godhs_bt.planning.plan_memo.PlanMemo`).
        boxes: a mapped carrier's box, by the digest of its cloud, model and map.
        approaches: a carrier's approach pose, by the content of its floor map and cloud.
        spectra: the dilations' Fourier transforms, by content and size.
        kernels: the route planners' structuring elements.
        robot_models: the robot's kinematics and reach, by URDF (:meth:`robot_model`).
        last_digest: each thread's last floor map and cloud and their digest.
    """

    def __init__(self) -> None:
        self.routes: Memo[list[Leg]] = Memo(ROUTES)
        self.lattices: Memo[list[LatticePlanner]] = Memo(LATTICES)
        self.reachable: Memo[tuple[FootprintGrid | None]] = Memo(REACHABLE)
        self.route_planners: Memo[RoutePlanners] = Memo(ROUTE_PLANNERS)
        self.plans = PlanMemo(PLANS)
        self.boxes: Memo[CarrierBox] = Memo(CARRIERS)
        self.approaches: Memo[list[float]] = Memo(CARRIERS)
        self.spectra: Memo[NDArray[np.complex64]] = Memo(SPECTRA)
        self.kernels: Memo[NDArray[np.bool_]] = Memo(KERNELS)
        self.robot_models: Memo[RobotModel] = Memo(ROBOT_MODELS)
        self.last_digest = LastDigest()
        self._pool: concurrent.futures.ThreadPoolExecutor | None = None
        self._lock = threading.Lock()

    def robot_model(self, urdf: str | None = None) -> RobotModel:
        """The robot's (Kinematics, ArmReach) (:func:`~godhs_bt.planning.robot.robot_model`),
        built on first use."""
        from godhs_bt.planning.robot import robot_model

        return self.robot_models.get_or_make(urdf, lambda: robot_model(urdf))

    def pool(self) -> concurrent.futures.ThreadPoolExecutor:
        """The planner's threads, started on first use (again after :meth:`close`)."""
        with self._lock:
            if self._pool is None:
                self._pool = concurrent.futures.ThreadPoolExecutor(
                    max_workers=PLANNER_THREADS, thread_name_prefix="godhs-plan"
                )
            return self._pool

    def close(self) -> None:
        """Shut the planner's threads down: work not started is cancelled, work under way is left
        to finish unwaited for (a thread cannot be interrupted), its result dropped. What the
        caches remember stays; a planner that asks again gets new threads."""
        with self._lock:
            pool, self._pool = self._pool, None
        if pool is not None:
            pool.shutdown(wait=False, cancel_futures=True)


__all__ = ["Caches", "LastDigest"]
