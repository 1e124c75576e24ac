"""Articulated carriers in the pybullet world: cabinets with a hinged door, a double door or a drawer.

GODHS searches inside carriers, and a closed door or drawer hides what is in there: the robot
has to open it first, and a search tree has to know when that failed and why. A carrier here
is one static multibody: a hollow shell (floor, top, back and two sides as separate collision
shapes, so that the inside can hold items) and its moving links: a door on a revolute hinge, a
double door's two leaves on hinges at the two edges of the face (each half the face wide, so
that each sweeps half as far before it), or a drawer on a prismatic joint. Closed is joint
position 0; open is a positive angle [rad] or travel [m]. The leaves of a double door open and
close together, as one motion; the carrier's position is its less open leaf's.

Each joint is driven by a position motor whose commanded velocity pybullet clamps to the
carrier's speed, so it moves at a steady, known rate, at most ``speed * tick_period_s`` per
tick, and a force limit lets anything in its way stop it. A per-tick controller
(:meth:`Carriers.control`) ends the motion when every joint is within tolerance of the goal, or
as blocked when one has stopped short of it for :data:`STALL_TICKS` ticks, naming what it touches.

Reach stands in for the arm until grasping a handle exists: a carrier opens or closes only when
the base (x, y) is within ``reach_m`` of its handles (a double door has one on each leaf),
checked when the motion starts; farther, the motion is refused. The carrier is also an obstacle
of the physics handle, so the base stops against its shell and its open door.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Literal

from godhs_bt.capabilities import CarrierJoint, MotionState
from godhs_bt.errors import WorldError

from .physics import BoxPart, Physics
from .robot import Robot

Goal = Literal["open", "closed"]
Part = Literal["door", "double_door", "drawer"]

PANEL_THICKNESS_M = 0.02
# The door's bottom edge clears the floor, so floor friction never holds it.
FLOOR_GAP_M = 0.01
# The handle sits this far in from the door's free edge (a drawer's is in the middle of its front).
HANDLE_INSET_M = 0.05
DEFAULT_REACH_M = 1.2
DOOR_MASS_KG = 4.0
DOOR_TORQUE_NM = 30.0
DOOR_TOLERANCE_RAD = 0.01
DRAWER_MASS_KG = 3.0
DRAWER_FORCE_N = 60.0
DRAWER_TOLERANCE_M = 0.003
# A joint that moves less than STALL_FRACTION of its speed per tick for STALL_TICKS ticks in a
# row is blocked. The motor reaches full speed within the first tick, so only an obstacle (or
# the last millimetres of the approach, which the tolerance covers) makes it that slow.
STALL_FRACTION = 0.1
STALL_TICKS = 3
# The first moving link's joint index: a door's or a drawer's only one, a double door's left leaf.
JOINT = 0

# The yaw of each face's outward normal in the box's frame (+x is the front).
FACES = {"front": 0.0, "left": math.pi / 2, "back": math.pi, "right": -math.pi / 2}
HINGES = ("left", "right")
_SHELL_RGBA = (0.6, 0.45, 0.3, 1.0)
_MOVING_RGBA = (0.72, 0.56, 0.38, 1.0)


@dataclass
class Carrier:
    """An articulated carrier: a cabinet with one door, a double door or one drawer.

    Attributes:
        name: its name, also its name among the obstacles.
        part: "door" (a revolute joint), "double_door" (two revolute joints, the leaves hinged
            on the left and on the right) or "drawer" (a prismatic joint).
        body: the pybullet body ID.
        open_position: the joint position when open [rad for a door, m for a drawer]; closed is 0.
        speed: the joint speed [rad/s for a door, m/s for a drawer].
        tolerance: how close to the goal counts as there [rad or m].
        effort: the motor's force limit [N·m for a door, N for a drawer].
        reach_m: how far from the handles the base may be to open or close it.
        handles_in_link: each moving link's handle in that link's frame [m], in joint order.
        leaves: the name of each moving link in messages, in joint order ("" for a lone one).
        motion: the current or last motion of the joints.
    """

    name: str
    part: Part
    body: int
    open_position: float
    speed: float
    tolerance: float
    effort: float
    reach_m: float
    handles_in_link: tuple[tuple[float, float, float], ...]
    leaves: tuple[str, ...] = ("",)
    motion: CarrierMotion | None = None

    @property
    def joints(self) -> range:
        """The joint indices of its moving links (a double door's left leaf first)."""
        return range(len(self.handles_in_link))

    @property
    def unit(self) -> str:
        """The unit of the joint position: "rad" for a door, "m" for a drawer."""
        return "m" if self.part == "drawer" else "rad"

    @property
    def what(self) -> str:
        """The part as a message names it: "door", "double door" or "drawer"."""
        return self.part.replace("_", " ")

    def position_of(self, goal: Goal) -> float:
        """The joint position of ``goal``."""
        return self.open_position if goal == "open" else 0.0


@dataclass
class CarrierMotion:
    """One motion of a carrier's joint towards open or closed.

    Attributes:
        carrier: the carrier moving.
        goal: "open" or "closed".
        state: where the motion stands.
        reason: why it ended, when it did not get there.
        feedback: where the joint is while it runs.
        last_positions: each joint's position at the previous tick, once the motion has run a tick.
        stalled_ticks: per joint, consecutive ticks in which it barely moved short of the goal.
    """

    carrier: Carrier
    goal: Goal
    state: MotionState = MotionState.RUNNING
    reason: str = ""
    feedback: str = ""
    last_positions: tuple[float, ...] | None = None
    stalled_ticks: list[int] = field(default_factory=list)

    @property
    def target(self) -> float:
        """The joint position of the goal [rad or m]."""
        return self.carrier.position_of(self.goal)

    @property
    def done(self) -> bool:
        return self.state.done


@dataclass(frozen=True)
class _Link:
    """A moving link of a carrier as pybullet builds it: its (collision, visual) shapes, its
    joint's place relative to the shell's centre [m], the joint's type and axis, its mass [kg]."""

    shapes: tuple[int, int]
    position: tuple[float, float, float]
    joint_type: int
    axis: tuple[float, float, float]
    mass_kg: float


# -- the carriers of a world --------------------------------------------------------------------


class Carriers(Mapping[str, Carrier]):
    """The articulated carriers in a physics client, by name: built, moved and watched here.

    Args:
        physics: the physics handle; every carrier becomes one of its obstacles.
        robot: the robot, whose base must be within reach of a handle, and which is named
            when it blocks a door.
        tick_period_s: the time between two calls of :meth:`control` [s].
    """

    def __init__(self, physics: Physics, robot: Robot, tick_period_s: float) -> None:
        self.physics = physics
        self.robot = robot
        self.tick_period_s = tick_period_s
        self._carriers: dict[str, Carrier] = {}

    def __getitem__(self, name: str) -> Carrier:
        return self._carriers[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._carriers)

    def __len__(self) -> int:
        return len(self._carriers)

    # -- building -------------------------------------------------------------------------------

    def add_hinged_box(
        self,
        name: str,
        center: Sequence[float],
        size_m: Sequence[float],
        yaw: float = 0.0,
        door: str = "front",
        hinge: str = "left",
        open_angle_rad: float = 1.6,
        speed_radps: float = 0.8,
        reach_m: float = DEFAULT_REACH_M,
    ) -> Carrier:
        """Add a cabinet standing on the floor with a door on a vertical hinge; returns the carrier.

        Args:
            name: the carrier's name (unique among the carriers).
            center: (x, y) of the box's footprint centre [m].
            size_m: (length along the box's x, width along its y, height) [m].
            yaw: the box's heading; its front faces +x rotated by ``yaw`` [rad].
            door: the face the door covers: front, back, left or right.
            hinge: the door's hinged edge as seen facing the door: left or right.
            open_angle_rad: how far the door swings out when open.
            speed_radps: how fast the door swings.
            reach_m: how far from the handle the base may be to open or close the door.

        Raises:
            WorldError: naming a bad name, size, face, hinge or joint setting.
        """
        _check_choice("hinge", hinge, HINGES)
        return self._add_doors(
            name, center, size_m, yaw, door, (hinge,), open_angle_rad, speed_radps, reach_m
        )

    def add_double_door_box(
        self,
        name: str,
        center: Sequence[float],
        size_m: Sequence[float],
        yaw: float = 0.0,
        door: str = "front",
        open_angle_rad: float = 1.6,
        speed_radps: float = 0.8,
        reach_m: float = DEFAULT_REACH_M,
    ) -> Carrier:
        """Add a cabinet standing on the floor with a double door: two leaves, each half the face
        wide, hinged at its left and right edges, opening together; returns the carrier.

        Each leaf sweeps a quarter disc of half the face's width before it, where a single door
        sweeps one of the whole width: a base can stand before a wide cabinet and open it.

        Args:
            name: the carrier's name (unique among the carriers).
            center: (x, y) of the box's footprint centre [m].
            size_m: (length along the box's x, width along its y, height) [m].
            yaw: the box's heading; its front faces +x rotated by ``yaw`` [rad].
            door: the face the leaves cover: front, back, left or right.
            open_angle_rad: how far each leaf swings out when open.
            speed_radps: how fast the leaves swing.
            reach_m: how far from the handles the base may be to open or close the doors.

        Raises:
            WorldError: naming a bad name, size, face or joint setting.
        """
        return self._add_doors(name, center, size_m, yaw, door, HINGES, open_angle_rad, speed_radps, reach_m)

    def _add_doors(
        self,
        name: str,
        center: Sequence[float],
        size_m: Sequence[float],
        yaw: float,
        door: str,
        hinges: Sequence[str],
        open_angle_rad: float,
        speed_radps: float,
        reach_m: float,
    ) -> Carrier:
        """A cabinet whose face is covered by one leaf per hinge, side by side, each as wide as
        the face shared among them."""
        self._check_new(name, center)
        _check_choice("door", door, FACES)
        _check_range(f"{name}: open_angle_rad", open_angle_rad, 0.0, math.pi)
        _check_range(f"{name}: speed_radps", speed_radps, 0.0, math.inf)
        _check_range(f"{name}: reach_m", reach_m, 0.0, math.inf)
        depth, width, height = _box_size(name, size_m, door)
        p, c, t = self.physics.p, self.physics.client, PANEL_THICKNESS_M
        leaf = width / len(hinges)
        links: list[_Link] = []
        handles: list[tuple[float, float, float]] = []
        for hinge in hinges:
            # Seen facing the door, the left edge is at -y in the face's frame (+x out of the face);
            # a leaf lies along +y from a left hinge and opens outward, which is a turn about -z.
            side = 1.0 if hinge == "left" else -1.0
            half = [t / 2, leaf / 2, height / 2 - FLOOR_GAP_M / 2]
            offset = [t / 2, side * leaf / 2, 0.0]
            collision = p.createCollisionShape(
                p.GEOM_BOX, halfExtents=half, collisionFramePosition=offset, physicsClientId=c
            )
            visual = p.createVisualShape(
                p.GEOM_BOX,
                halfExtents=half,
                visualFramePosition=offset,
                rgbaColor=list(_MOVING_RGBA),
                physicsClientId=c,
            )
            links.append(
                _Link(
                    (collision, visual), (depth / 2, -side * width / 2, FLOOR_GAP_M / 2),
                    p.JOINT_REVOLUTE, (0.0, 0.0, -side), DOOR_MASS_KG,
                )
            )  # fmt: skip
            handles.append((t, side * (leaf - HANDLE_INSET_M), 0.0))
        body = self._multibody(center, yaw + FACES[door], (depth, width, height), links)
        carrier = Carrier(
            name=name,
            part="door" if len(hinges) == 1 else "double_door",
            body=body,
            open_position=float(open_angle_rad),
            speed=float(speed_radps),
            tolerance=DOOR_TOLERANCE_RAD,
            effort=DOOR_TORQUE_NM,
            reach_m=float(reach_m),
            handles_in_link=tuple(handles),
            leaves=("",) if len(hinges) == 1 else tuple(f"{hinge} leaf" for hinge in hinges),
        )
        return self._register(carrier)

    def add_drawer_box(
        self,
        name: str,
        center: Sequence[float],
        size_m: Sequence[float],
        yaw: float = 0.0,
        drawer: str = "front",
        open_travel_m: float = 0.35,
        speed_mps: float = 0.2,
        reach_m: float = DEFAULT_REACH_M,
    ) -> Carrier:
        """Add a cabinet standing on the floor with one drawer filling a face; returns the carrier.

        Args:
            name: the carrier's name (unique among the carriers).
            center: (x, y) of the box's footprint centre [m].
            size_m: (length along the box's x, width along its y, height) [m].
            yaw: the box's heading; its front faces +x rotated by ``yaw`` [rad].
            drawer: the face the drawer pulls out of: front, back, left or right.
            open_travel_m: how far the drawer pulls out when open; at most the drawer's depth.
            speed_mps: how fast the drawer slides.
            reach_m: how far from the handle the base may be to open or close the drawer.

        Raises:
            WorldError: naming a bad name, size, face or joint setting.
        """
        self._check_new(name, center)
        _check_choice("drawer", drawer, FACES)
        depth, width, height = _box_size(name, size_m, drawer)
        p, t = self.physics.p, PANEL_THICKNESS_M
        # The tray fills the shell's inside, less a gap on every side so that it slides clear of it.
        gap = 2 * t
        tray_depth, tray_width, tray_height = depth - 2 * t - gap, width - 2 * t - gap, height - 2 * t - gap
        _check_range(f"{name}: open_travel_m", open_travel_m, 0.0, tray_depth)
        _check_range(f"{name}: speed_mps", speed_mps, 0.0, math.inf)
        _check_range(f"{name}: reach_m", reach_m, 0.0, math.inf)
        # In the drawer's frame, at the middle of the box's open face with +x pulling out.
        bottom = -tray_height / 2
        parts: list[BoxPart] = [
            ((t / 2, width / 2, height / 2 - t / 2), (t / 2, 0.0, 0.0)),  # the front, covering the face
            ((tray_depth / 2, tray_width / 2, t / 2), (-tray_depth / 2, 0.0, bottom + t / 2)),
            ((t / 2, tray_width / 2, tray_height / 2), (-tray_depth + t / 2, 0.0, 0.0)),
            ((tray_depth / 2, t / 2, tray_height / 2), (-tray_depth / 2, -tray_width / 2 + t / 2, 0.0)),
            ((tray_depth / 2, t / 2, tray_height / 2), (-tray_depth / 2, tray_width / 2 - t / 2, 0.0)),
        ]
        tray = _Link(
            self.physics.shape_array(parts, _MOVING_RGBA), (depth / 2, 0.0, 0.0),
            p.JOINT_PRISMATIC, (1.0, 0.0, 0.0), DRAWER_MASS_KG,
        )  # fmt: skip
        body = self._multibody(center, yaw + FACES[drawer], (depth, width, height), [tray])
        carrier = Carrier(
            name=name,
            part="drawer",
            body=body,
            open_position=float(open_travel_m),
            speed=float(speed_mps),
            tolerance=DRAWER_TOLERANCE_M,
            effort=DRAWER_FORCE_N,
            reach_m=float(reach_m),
            handles_in_link=((t, 0.0, 0.0),),
        )
        return self._register(carrier)

    def _check_new(self, name: str, center: Sequence[float]) -> None:
        self.physics.check_open()
        if not isinstance(name, str) or not name:
            raise WorldError(f"a carrier's name must be non-empty text, got {name!r}")
        if name in self._carriers:
            raise WorldError(f"there is already a carrier called '{name}'")
        if not (
            isinstance(center, Sequence)
            and len(center) == 2
            and all(
                isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in center
            )
        ):
            raise WorldError(f"{name}: center must be [x, y] in metres, got {center!r}")

    def _multibody(
        self,
        center: Sequence[float],
        face_yaw: float,
        size: tuple[float, float, float],
        links: Sequence[_Link],
    ) -> int:
        """The static shell, open at the face towards +x of its frame (heading ``face_yaw``), and its
        moving links, each jointed to the shell.

        ``size`` is (depth, width, height) in that frame; a link's position is its joint's place
        relative to the shell's centre.
        """
        p, c, t = self.physics.p, self.physics.client, PANEL_THICKNESS_M
        hx, hy, hz = (s / 2 for s in size)
        shell = self.physics.shape_array(
            [
                ((hx, hy, t / 2), (0.0, 0.0, -hz + t / 2)),  # floor
                ((hx, hy, t / 2), (0.0, 0.0, hz - t / 2)),  # top
                ((t / 2, hy, hz), (-hx + t / 2, 0.0, 0.0)),  # back
                ((hx, t / 2, hz), (0.0, -hy + t / 2, 0.0)),  # sides
                ((hx, t / 2, hz), (0.0, hy - t / 2, 0.0)),
            ],
            _SHELL_RGBA,
        )
        count = len(links)
        return int(
            p.createMultiBody(
                0, shell[0], shell[1],
                basePosition=[float(center[0]), float(center[1]), hz],
                baseOrientation=p.getQuaternionFromEuler([0.0, 0.0, face_yaw]),
                linkMasses=[link.mass_kg for link in links],
                linkCollisionShapeIndices=[link.shapes[0] for link in links],
                linkVisualShapeIndices=[link.shapes[1] for link in links],
                linkPositions=[list(link.position) for link in links],
                linkOrientations=[[0, 0, 0, 1]] * count, linkInertialFramePositions=[[0, 0, 0]] * count,
                linkInertialFrameOrientations=[[0, 0, 0, 1]] * count, linkParentIndices=[0] * count,
                linkJointTypes=[link.joint_type for link in links],
                linkJointAxis=[list(link.axis) for link in links], physicsClientId=c,
            )
        )  # fmt: skip

    def _register(self, carrier: Carrier) -> Carrier:
        self._carriers[carrier.name] = carrier
        self.physics.obstacles[carrier.body] = carrier.name
        # Held closed: without a motor the joint would swing freely when the base brushes it.
        self._command(carrier, 0.0)
        return carrier

    # -- moving ---------------------------------------------------------------------------------

    def carrier(self, name: str) -> Carrier:
        """The carrier called ``name``; WorldError lists the known ones otherwise."""
        self.physics.check_open()
        try:
            return self._carriers[name]
        except (KeyError, TypeError):
            raise WorldError(f"the world has no carrier {name!r}", choices=self._carriers) from None

    def position(self, name: str) -> float:
        """The joint position of the carrier ``name``: 0 closed [rad for a door, m for a drawer]; a
        double door's is its less open leaf's, so that open means both leaves are."""
        return min(self.positions(self.carrier(name)))

    def positions(self, carrier: Carrier) -> list[float]:
        """Each moving link's joint position, in joint order [rad or m]."""
        p, c = self.physics.p, self.physics.client
        return [float(p.getJointState(carrier.body, joint, physicsClientId=c)[0]) for joint in carrier.joints]

    def state(self, name: str) -> CarrierJoint:
        """The state of the carrier ``name``'s door or drawer."""
        carrier = self.carrier(name)
        return CarrierJoint(
            carrier=name,
            part=carrier.part,
            position=self.position(name),
            open_position=carrier.open_position,
            unit=carrier.unit,
        )

    def handles_xy(self, carrier: Carrier) -> list[tuple[float, float]]:
        """Where the handles are now, (x, y) in the world [m], in joint order; they move with the
        door's leaves or the drawer."""
        p, c = self.physics.p, self.physics.client
        handles = []
        for joint, in_link in zip(carrier.joints, carrier.handles_in_link, strict=True):
            state = p.getLinkState(carrier.body, joint, computeForwardKinematics=True, physicsClientId=c)
            handle, _ = p.multiplyTransforms(state[4], state[5], list(in_link), [0, 0, 0, 1])
            handles.append((float(handle[0]), float(handle[1])))
        return handles

    def start(self, name: str, goal: Goal) -> CarrierMotion:
        """Start moving the carrier ``name`` towards ``goal``; :meth:`control` advances it every tick.

        A carrier already at the goal has succeeded at once, wherever the base is: there is
        nothing to do. Otherwise the base must be within reach of every handle (both leaves of a
        double door), or the motion is refused with the distance and the reach. A motion still
        running on the carrier is stopped first.
        """
        carrier = self.carrier(name)
        self.stop(name, reason=f"superseded by a motion to {goal}")
        motion = CarrierMotion(carrier, goal)
        carrier.motion = motion
        if self._there(carrier, self.positions(carrier), motion.target):
            motion.state = MotionState.SUCCEEDED
            return motion
        base_xy = self.robot.joint_positions(self.robot.config.base.joints[:2])
        distance = max(math.dist(base_xy, handle) for handle in self.handles_xy(carrier))
        if distance > carrier.reach_m:
            motion.state = MotionState.REFUSED
            motion.reason = (
                f"the {name} {carrier.what} is {distance:.2f} m from the base; reach is {carrier.reach_m:g} m"
            )
        self._report(carrier)
        return motion

    def stop(self, name: str, reason: str = "stopped on request") -> None:
        """Stop the carrier ``name`` where it is, ending its running motion (if any) with ``reason``."""
        carrier = self.carrier(name)
        motion = carrier.motion
        if motion is not None and not motion.done:
            motion.state, motion.reason = MotionState.STOPPED, reason
            self._hold(carrier)

    def moving_bodies(self) -> list[int]:
        """The bodies of the carriers whose door or drawer is moving."""
        return [c.body for c in self._carriers.values() if c.motion is not None and not c.motion.done]

    # -- the world's extension points ----------------------------------------------------------

    def control(self) -> None:
        """The per-tick controller: advance each running carrier motion; end it when every joint is
        there, or as blocked when one has stalled short of it."""
        dt = self.tick_period_s
        for carrier in self._carriers.values():
            motion = carrier.motion
            if motion is None or motion.done:
                continue
            now = self.positions(carrier)
            if self._there(carrier, now, motion.target):
                motion.state = MotionState.SUCCEEDED
                self._command(carrier, motion.target)
                continue
            if motion.last_positions is not None:
                stalled = motion.stalled_ticks or [0] * len(now)
                for k, (position, last) in enumerate(zip(now, motion.last_positions, strict=True)):
                    # A leaf that got there waits for the other; only one short of the goal stalls.
                    slow = abs(position - last) < STALL_FRACTION * carrier.speed * dt
                    short = abs(position - motion.target) > carrier.tolerance
                    stalled[k] = stalled[k] + 1 if slow and short else 0
                motion.stalled_ticks = stalled
                blocked = [k for k, ticks in enumerate(stalled) if ticks >= STALL_TICKS]
                if blocked:
                    motion.state = MotionState.BLOCKED
                    motion.reason = "; ".join(
                        self._stopped_short(carrier, k, now[k], motion) for k in blocked
                    )
                    # Held where it stopped, so it does not keep pushing against what is in the way.
                    self._hold(carrier)
                    continue
            motion.last_positions = tuple(now)
            self._command(carrier, motion.target)

    def report(self) -> None:
        """Update each running carrier motion's feedback: where its joint is, of where it goes."""
        for carrier in self._carriers.values():
            self._report(carrier)

    def _there(self, carrier: Carrier, positions: Sequence[float], target: float) -> bool:
        return all(abs(position - target) <= carrier.tolerance for position in positions)

    def _stopped_short(self, carrier: Carrier, joint: int, position: float, motion: CarrierMotion) -> str:
        """Why a motion ended blocked at ``joint``: where it stopped, short of what, and what it touches."""
        leaf = carrier.leaves[joint]
        what = f"{carrier.what}'s {leaf}" if leaf else carrier.what
        return (
            f"the {carrier.name} {what} stopped at {position:.2f} {carrier.unit}, short of "
            f"{motion.goal} at {motion.target:.2f} {carrier.unit}{self._blocker(carrier, joint)}"
        )

    def _report(self, carrier: Carrier) -> None:
        motion = carrier.motion
        if motion is None or motion.done:
            return
        now = self.position(carrier.name)
        motion.feedback = f"{carrier.name} {carrier.what} at {now:.2f} of {motion.target:.2f} {carrier.unit}"

    def _blocker(self, carrier: Carrier, joint: int) -> str:
        """The names of what the moving link of ``joint`` touches, as ": blocked by ...", or "" if
        nothing named."""
        p, c = self.physics.p, self.physics.client
        touching = p.getContactPoints(bodyA=carrier.body, linkIndexA=joint, physicsClientId=c)
        names: list[str] = []
        for contact in touching or []:
            other = contact[2]
            name = "DARKO" if other == self.robot.body else self.physics.obstacles.get(other)
            if name is not None and name not in names:
                names.append(name)
        return f": blocked by {', '.join(names)}" if names else ""

    def _hold(self, carrier: Carrier) -> None:
        """Hold every joint where it is now."""
        for joint, position in zip(carrier.joints, self.positions(carrier), strict=True):
            self._command_joint(carrier, joint, position)

    def _command(self, carrier: Carrier, target: float) -> None:
        """Drive every joint towards ``target`` at no more than the carrier's speed."""
        for joint in carrier.joints:
            self._command_joint(carrier, joint, target)

    def _command_joint(self, carrier: Carrier, joint: int, target: float) -> None:
        """Drive one joint towards ``target`` at no more than the carrier's speed."""
        p = self.physics.p
        p.setJointMotorControl2(
            carrier.body, joint, p.POSITION_CONTROL, targetPosition=target, maxVelocity=carrier.speed,
            force=carrier.effort, physicsClientId=self.physics.client,
        )  # fmt: skip


# -- checks -----------------------------------------------------------------------------------


def _check_choice(what: str, value: str, choices: Collection[str]) -> None:
    if value not in choices:
        raise WorldError(f"a carrier's {what} must be one of {', '.join(choices)}, got {value!r}", choices)


def _check_range(what: str, value: float, low: float, high: float) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (low < value <= high):
        shown = f"({low:g}, {high:g}]" if math.isfinite(high) else f"more than {low:g}"
        raise WorldError(f"{what} must be a number {shown}, got {value!r}")


def _box_size(name: str, size_m: Sequence[float], face: str) -> tuple[float, float, float]:
    """(depth behind the face, width of the face, height) [m] of a box of ``size_m``."""
    smallest = 4 * PANEL_THICKNESS_M + 0.05
    if not (
        isinstance(size_m, Sequence)
        and len(size_m) == 3
        and all(isinstance(v, (int, float)) and not isinstance(v, bool) and v >= smallest for v in size_m)
    ):
        raise WorldError(
            f"{name}: size_m must be [length, width, height], each at least {smallest:g} m, got {size_m!r}"
        )
    length, width, height = (float(v) for v in size_m)
    # A side face looks across the box's length; the front and back across its width.
    return (width, length, height) if face in ("left", "right") else (length, width, height)
