"""What a world may offer the behaviours: one typed protocol per capability.

A behaviour talks to the robot only through these protocols, so the same tree
drives the pybullet DARKO, the fake world of the tests and, later, a ROS 2
robot. Each behaviour type declares the capabilities it needs
(``requires = (Base,)``) and each world type those it provides
(``provides = (Clock, Base, Arm, ...)``); loading a spec checks one against the
other, so a tree that needs a camera fails at load in a world without one, with
the file and line of the node, instead of half-way through a room.

Motions (base, arm, a carrier's door or drawer) are started by one call and
carried out by the world between ticks; the returned :class:`Motion` reports one
:class:`MotionState` and, when it did not succeed, a reason a person can read.

The capabilities (pose conventions: metres, radians, the world frame; yaw
counter-clockwise from +x):

* :class:`Clock`: the tick period and the simulated (or, on a robot, elapsed) time.
* :class:`Base`: the base's pose, a move along a path toward (x, y, yaw), stop.
* :class:`Arm`: the arm's joint state and end effector's position, a move to a joint target, stop.
* :class:`Lidar`: a scan (:class:`godhs_bt.sensing.LidarScan`).
* :class:`Camera`: RGB, depth and segmentation at the camera's pose
  (:class:`godhs_bt.sensing.CameraImages`), and what a segmentation ID is.
* :class:`Articulation`: open, close and stop a carrier's door or drawer, and its state.
* :class:`SceneGeometry`: a carrier's surfaces and box, and the floor plan: the stand-in for the
  mapping's GetCarrierPCL and explored map until they exist (see the class).
"""

from __future__ import annotations

import enum
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

if TYPE_CHECKING:
    from godhs_bt.catalogue import CarrierBox, CarrierModel
    from godhs_bt.sensing import CameraImages, LidarScan


class MotionState(str, enum.Enum):
    """The one state every motion reports."""

    RUNNING = "running"
    SUCCEEDED = "succeeded"
    # Something in the way stopped it (a wall, a door that will not swing, a joint that will not settle).
    BLOCKED = "blocked"
    # Never started: the target is unreachable, beyond a limit, inside an obstacle, out of reach.
    REFUSED = "refused"
    # It touched the scene or the robot itself and stopped there.
    COLLIDED = "collided"
    # Stopped on request, or replaced by a newer motion of the same part.
    STOPPED = "stopped"

    @property
    def done(self) -> bool:
        """Whether the motion has ended (in any way)."""
        return self is not MotionState.RUNNING


@runtime_checkable
class Motion(Protocol):
    """A motion the world carries out between ticks."""

    @property
    def state(self) -> MotionState:
        """Where the motion stands now."""
        ...

    @property
    def reason(self) -> str:
        """Why it ended, when it did not succeed ("" otherwise)."""
        ...

    @property
    def feedback(self) -> str:
        """A short progress text while it runs ("1.20 m to (3.00, 2.00)")."""
        ...


def motion_end(motion: Motion | None) -> Callable[[], bool] | None:
    """The test of ``motion``'s end, for a behaviour that follows it and does nothing else while it
    runs (what it waits for: :mod:`godhs_bt.bt.skipping`); None when no motion is running."""
    if motion is None or motion.state is not MotionState.RUNNING:
        return None
    return lambda: motion.state is not MotionState.RUNNING


@runtime_checkable
class Clock(Protocol):
    """The world's time, advanced by the runner one tick period at a time."""

    @property
    def tick_period_s(self) -> float:
        """Time between two ticks of the tree [s]."""
        ...

    @property
    def sim_time_s(self) -> float:
        """Time since the world was created [s]."""
        ...


@runtime_checkable
class Base(Protocol):
    """A mobile base that moves in the plane."""

    def base_pose(self) -> tuple[float, float, float]:
        """The base's (x [m], y [m], yaw [rad]) in the world frame."""
        ...

    def move_base(self, target: Sequence[float], path: Sequence[Sequence[float]] = ()) -> Motion:
        """Start driving to ``target`` = (x, y, yaw) through the (x, y) waypoints of ``path``."""
        ...

    def stop_base(self) -> None:
        """Stop the base where it is (a running base motion ends as stopped)."""
        ...


@runtime_checkable
class Arm(Protocol):
    """A manipulator driven in joint space."""

    def arm_joints(self) -> dict[str, float]:
        """The arm's joint positions by joint name [rad]."""
        ...

    def ee_position(self) -> tuple[float, float, float]:
        """The end effector's (x, y, z) in the world frame [m]."""
        ...

    def move_arm(self, target: Mapping[str, float] | Sequence[float] | str) -> Motion:
        """Start moving to ``target``: {joint: rad} (the others stay), all positions in order, or a name."""
        ...

    def stop_arm(self) -> None:
        """Stop the arm where it is (a running arm motion ends as stopped)."""
        ...


@runtime_checkable
class Lidar(Protocol):
    """A scanning range sensor on the robot."""

    def lidar_scan(self) -> LidarScan:
        """One scan, taken now."""
        ...


@runtime_checkable
class Camera(Protocol):
    """An RGB-D camera with a segmentation output (the simulator's stand-in for a detector)."""

    def capture(self) -> CameraImages:
        """RGB, depth and segmentation images at the camera's pose now."""
        ...

    def label_of(self, segment_id: int) -> str:
        """What a segmentation (or scan) ID shows: a carrier's or an item's label, "floor", "nothing"."""
        ...

    def class_of(self, segment_id: int) -> str:
        """The class a semantic segmentation network would name a segment ID: a carrier's model
        ("fridge", never a carrier's ID), an item's type, "wall", "floor", "darko" or "nothing".

        Only a perception adapter (:class:`godhs_bt.mapping.perception.SemSeg`) reads it: the
        search knows carriers by what it detected, never by the world's names.
        """
        ...

    def carrier_classes(self) -> Mapping[str, CarrierModel]:
        """The classes ``class_of`` names that are carriers, each with its model (features, typical
        size, opening): the catalogue's and those a scene declares.

        A detector's label set, as a network's class list would be: it says what a class is, never
        where anything is.
        """
        ...


@dataclass(frozen=True)
class CarrierJoint:
    """The state of a carrier's door or drawer.

    Attributes:
        carrier: the carrier's name.
        part: "door" (revolute), "double_door" (two revolute leaves, opening together) or
            "drawer" (prismatic).
        position: the joint's position now; 0 is closed [rad for a door, m for a drawer]; a
            double door's is its less open leaf's.
        open_position: the position at which it counts as open.
        unit: "rad" or "m".
    """

    carrier: str
    part: str
    position: float
    open_position: float
    unit: str


@runtime_checkable
class Articulation(Protocol):
    """Carriers with a door or a drawer the robot can open and close."""

    def open_carrier(self, name: str) -> Motion:
        """Start opening the carrier ``name``'s door or drawer."""
        ...

    def close_carrier(self, name: str) -> Motion:
        """Start closing the carrier ``name``'s door or drawer."""
        ...

    def stop_carrier(self, name: str) -> None:
        """Stop the carrier ``name``'s door or drawer where it is."""
        ...

    def carrier_state(self, name: str) -> CarrierJoint:
        """The state of the carrier ``name``'s door or drawer."""
        ...

    def articulated_at(self, x: float, y: float) -> str | None:
        """The name the world opens by of the carrier with a door or drawer standing at (x, y) [m],
        or None: how a carrier the robot found on its own map is handed to ``open_carrier``."""
        ...


@dataclass(frozen=True)
class CarrierSurface:
    """A carrier's surface points and its box, as the pose planner needs them.

    Attributes:
        carrier: the carrier's name.
        model: its model (``fridge``).
        points: N x 3 points on its surfaces in the world frame, door or drawer where they are now [m].
        box: its box (centre, heading, size, opening, panels, shelf levels, drawer travel), in the
            planner's own type, which predicts its inside from it.
        sweep: M x 3 points on its door or drawer at positions from closed to open (asked with
            ``swept``), the room it needs to open; None when not asked.
    """

    carrier: str
    model: str
    points: Any
    box: CarrierBox
    sweep: Any = None


@dataclass(frozen=True)
class FloorMap:
    """A floor plan on the mapping lattice: which cells are occupied and which are free floor.

    Attributes:
        occupied: bool grid indexed [i, j] (walls, carriers).
        free: bool grid of the same shape (floor inside a room and clear of both).
        offset_cells: the lattice index of cell (0, 0) (cell (i, j) spans
            ``[(offset + i) * resolution, (offset + i + 1) * resolution)``).
        resolution_m: the side of a cell [m].
        top_m: float grid of the same shape: the height of the top of what occupies each cell,
            where the robot knows it (the carriers it mapped), NaN elsewhere; None: known nowhere.
            What reaches the folded arm's height blocks it, what is lower it passes over [m].
        unmarked: the map before the robot's contacts were marked on it, None when none were:
            the marks are short-lived evidence, given up when they close the only way.
    """

    occupied: Any
    free: Any
    offset_cells: tuple[int, int]
    resolution_m: float
    top_m: Any = None
    unmarked: Any = None


@runtime_checkable
class SceneGeometry(Protocol):
    """What the pose planner reads about carriers and the floor, until mapping provides it.

    GODHS plans a feature's poses from the carrier's cloud M_C and footprint M_C*, which the
    mapping's GetCarrierPCL will take from the robot's own captures, and drives on the map the
    exploration built. Neither exists yet, so a world offers both from its model of the scene:
    the carrier's surfaces sampled like a dense depth cloud, and the floor plan. Only the
    planning behaviours' GetCarrierCloud and the map they drive on read it, so that replacing it
    with the mapping's output changes one behaviour, not the planner.
    """

    def carrier_surface(self, name: str, spacing_m: float, swept: bool = False) -> CarrierSurface:
        """The carrier ``name``'s surfaces sampled every ``spacing_m``, and its box; with ``swept``,
        its door or drawer at positions from closed to open too (``sweep``): the room it needs."""
        ...

    def floor_map(self, resolution_m: float) -> FloorMap:
        """The floor plan at ``resolution_m`` per cell."""
        ...


@dataclass(frozen=True)
class ItemClass:
    """What a perception's class list says of one item class besides its name.

    Attributes:
        category: its group (one of :data:`godhs_bt.catalogue.ITEM_CATEGORIES`: clothes, tools, ...).
        like: names of things it is kept like (a scene's ``like:`` hints); empty for most.
    """

    category: str = "other"
    like: tuple[str, ...] = ()


@runtime_checkable
class ItemClasses(Protocol):
    """A perception that recognises a closed set of item classes (a segmentation network's list).

    Not a capability a tree asks for: a session reads it to ground the target before the search
    starts (:mod:`godhs_bt.reasoning.phrases`), so that a phrase no class matches fails at once
    instead of after a whole search. A world without it has an open-vocabulary perception, which
    takes any phrase.
    """

    def item_classes(self) -> Mapping[str, ItemClass]:
        """Every item class the perception names, with its group and the names of things it is
        kept like."""
        ...


CAPABILITIES: tuple[type, ...] = (Clock, Base, Arm, Lidar, Camera, Articulation, SceneGeometry)


def capability_names(capabilities: Sequence[type]) -> list[str]:
    """The names of ``capabilities``, as messages and ``godhs-bt nodes`` print them."""
    return [c.__name__ for c in capabilities]


__all__ = [
    "CAPABILITIES",
    "Arm",
    "Articulation",
    "Base",
    "Camera",
    "CarrierJoint",
    "CarrierSurface",
    "Clock",
    "FloorMap",
    "ItemClass",
    "ItemClasses",
    "Lidar",
    "Motion",
    "MotionState",
    "SceneGeometry",
    "capability_names",
    "motion_end",
]
