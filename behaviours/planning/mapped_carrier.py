"""The planner's view of a carrier the robot found itself: the GetMappedCarrier behaviour.

The pose planner takes a carrier as a :class:`~godhs_bt.planning.inspection.CarrierCloud` (M_C,
M_C* and the carrier's box) and the floor as a :class:`~godhs_bt.capabilities.FloorMap`.
GetCarrierCloud reads both from the world's model of the scene; this behaviour makes them from
what the robot mapped: the carrier list (DetectCarriers), the fused clouds (GetCarrierPCL) and
the occupancy grid, with the box estimated by :func:`~godhs_bt.mapping.carrier_box.estimate_box`
(:func:`~godhs_bt.planning.clouds.mapped_cloud`, :func:`~godhs_bt.mapping.floor.mapped_floor`).
It writes the same keys as GetCarrierCloud, so the planning stages after it run unchanged. A
carrier's box and its approach pose are remembered by the session's caches, by the content of
what they were made from.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from godhs_bt.capabilities import Articulation, Camera
from godhs_bt.errors import DoorError, GodhsError
from godhs_bt.mapping.errors import NoCloudError
from godhs_bt.params import Key, Param

from .stage import REASON, PlanningStage

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import NDArray

    from godhs_bt.capabilities import FloorMap
    from godhs_bt.catalogue import CarrierBox
    from godhs_bt.mapping.grid import OccupancyGrid
    from godhs_bt.mapping.instances import CarrierMap
    from godhs_bt.planning.inspection import CarrierCloud

    # (carrier ID, model, its fused points, the grid, how far the world has it open and the
    # corners its door may hang on, the carrier list, the contacts so far)
    MappedInputs = tuple[
        str,
        str,
        NDArray[np.float64],
        OccupancyGrid,
        tuple[float | None, tuple[float, ...]],
        CarrierMap,
        list[Sequence[float]],
    ]
    Mapped = tuple[CarrierCloud, FloorMap, list[float]]

# What writes the robot's carrier list and grid: its exploration (DetectCarriers, UpdateMap).
_EXPLORE = "explore"


class GetMappedCarrier(PlanningStage["MappedInputs", "Mapped"]):
    """M_C, M_C* and the box of a carrier of the robot's carrier list, and the map as the floor.

    The cloud is GetCarrierPCL's fusion of the captures; the box is estimated from it and the
    grid (the front faces free floor; what opens it is the model's); with ``swept`` the room its
    door or drawer needs to open joins the footprint, so that CH poses leave it free. The world's
    name for opening it (``handle``) comes from the Articulation capability, asked where the
    carrier stands. With ``opened`` (after OpenCarrier) the closed front's points leave the
    cloud and the door or drawer, as far open as the world's joint says, joins it (a double door's
    leaves one on each front corner; a single door on the corner a capture taken now shows it on,
    :func:`~godhs_bt.mapping.carrier_box.door_hinge`, or on either when the capture cannot tell:
    the hinge cannot be told from the closed cloud). ``approach`` is a
    pose before the front, facing the carrier, where the robot fits with its folded arm
    (:func:`~godhs_bt.navigation.poses.approach_pose`): a goal from which the CH routes are short.
    FAILURE with the reason when the carrier is not in the list, has no cloud (GetCarrierPCL
    skipped it: the reason it gave), its cloud holds no box, or the world opens nothing where a
    door or drawer should be.
    """

    type_id = "GetMappedCarrier"
    params = (
        Param("carrier", str, "the carrier's ID in the robot's carrier list (fridge_1)"),
        Param("swept", bool, "add the door's or drawer's sweep to the footprint, so that CH poses "
              "leave it room to open (or, open, keep off it)", default=True),
        Param("opened", bool, "the door or drawer is open now (as far as the world's joint says): its "
              "closed front leaves the cloud, the door or drawer where it stands joins it", default=False),
    )  # fmt: skip
    keys = (
        Key("carriers", "read", "the carrier list", default="{carrier_map}", written_by=_EXPLORE),
        Key("clouds", "read", "carrier ID -> {cloud, footprint} (GetCarrierPCL)", default="{carrier_clouds}"),
        Key("skipped", "read", "carrier ID -> why it has no cloud", default="{skipped_carriers}"),
        Key("grid", "read", "the occupancy grid", default="{grid}", written_by=_EXPLORE),
        Key("contacts", "read", "[x, y] points where the base touched what the map did not show "
            "(NavigateToCHPose): occupied on the floor map", default="{contacts}"),
        Key("cloud", "write", "the carrier's cloud (CarrierCloud)", default="{carrier_cloud}"),
        Key("floor", "write", "the floor map (FloorMap)", default="{floor_map}"),
        Key("opening", "write", "what opens the carrier: door, double_door, drawer, or ''",
            default="{carrier_opening}"),
        Key("approach", "write", "[x, y, yaw]: before the carrier's front, facing it, where the robot fits",
            default="{carrier_approach}"),
        Key("handle", "write", "the world's name for opening it ('' when nothing opens it)",
            default="{carrier_handle}", log=True),
        REASON,
    )  # fmt: skip
    requires = (Articulation,)

    def gather(self) -> MappedInputs:
        carriers = self.read("carriers")
        carrier = self.p.carrier
        instance = carriers.instances.get(carrier)
        if instance is None:
            known = ", ".join(sorted(carriers.instances)) or "none"
            raise GodhsError(f"no carrier {carrier} in the carrier list; it holds {known}")
        entry = (self.read("clouds", None) or {}).get(carrier)
        if entry is None:
            why = (self.read("skipped", None) or {}).get(carrier, "GetCarrierPCL did not fuse it")
            raise NoCloudError(f"{carrier} has no cloud: {why}")
        from godhs_bt.mapping.carrier_box import HINGES, door_hinge

        position: float | None = None
        hinges: tuple[float, ...] = HINGES
        if self.p.opened:
            # How far the robot opened it: the world's joint, found under the carrier's box as
            # the plan of it closed estimated it (remembered: the same points, map and model), not
            # under the points alone, which can be its front only (a wardrobe seen head-on).
            articulation = self.capability(Articulation)
            box = self._box(entry["cloud"], instance.label, self.read("grid"), carriers)
            handle = articulated_under(articulation, box)
            if handle:
                position = articulation.carrier_state(handle).position
            if position is not None and box.leaves == 1 and isinstance(self.world, Camera):
                # Where the robot opened it from, its camera sees the leaf where it hangs.
                seen = self.world.capture().point_cloud().points
                hinges = door_hinge(box, position, seen)
        contacts = list(self.read("contacts", None) or [])
        grid = self.read("grid")
        return carrier, instance.label, entry["cloud"], grid, (position, hinges), carriers, contacts

    def _box(
        self, points: NDArray[np.float64], model: str, grid: OccupancyGrid, carriers: CarrierMap
    ) -> CarrierBox:
        """The carrier's box estimated from its points and the map, remembered by the session's caches."""
        from godhs_bt.mapping.carrier_box import estimate_box
        from godhs_bt.planning.features import checked_cloud

        caches = self.services.caches
        points = checked_cloud(points)

        def box_of() -> CarrierBox:
            return estimate_box(points, model, grid, models=carriers.models)

        key = caches.plans.key("box", points, model, grid, carriers.models)
        return box_of() if key is None else caches.boxes.get_or_make(key, box_of)

    def work(self, inputs: MappedInputs) -> Mapped:
        from godhs_bt.mapping.floor import mapped_floor
        from godhs_bt.navigation.contacts import mark_contacts
        from godhs_bt.navigation.poses import approach_pose
        from godhs_bt.navigation.routes import content_of
        from godhs_bt.planning.clouds import mapped_cloud
        from godhs_bt.planning.features import checked_cloud

        caches = self.services.caches
        carrier, model, points, grid, (position, hinges), carriers, contacts = inputs
        box = self._box(points, model, grid, carriers)
        points = checked_cloud(points)
        opened = position if self.p.opened else None
        cloud = mapped_cloud(carrier, model, points, box, self.p.swept, opened, hinges)
        floor = mapped_floor(grid, carriers)
        if contacts:
            # What the base ran into since the map was made stays in the way of every plan.
            floor = mark_contacts(floor, contacts)
        approach = caches.approaches.get_or_make(
            content_of(floor, cloud, caches), lambda: approach_pose(floor, cloud, caches=caches)
        )
        return cloud, floor, list(approach)

    def done(self, result: Mapped) -> str:
        cloud, floor, approach = result
        box = cloud.box
        assert box is not None
        handle = ""
        if box.opening:
            x, y = box.center_xy
            handle = articulated_under(self.capability(Articulation), box)
        self.write("cloud", cloud)
        self.write("floor", floor)
        self.write("opening", box.opening)
        self.write("handle", handle)
        self.write("approach", approach)
        if box.opening and not handle:
            raise DoorError(f"the world opens no {box.opening} at {cloud.carrier} ({x:.2f}, {y:.2f})")
        return f"{len(cloud.points)} points, {box.opening or 'nothing'} to open, from {cloud.source}"


# Points of the mapped box's footprint a door is looked up at, per side.
DOOR_LOOKUP_GRID = 5


def articulated_under(world: Articulation, box: CarrierBox) -> str:
    """The world's articulated carrier under most of the mapped box's footprint ("" for none).

    The box is estimated from the points seen, and its centre can lie a few centimetres outside
    the real carcass (a wardrobe seen from one side, a fridge whose front the map drew thick):
    a look-up at the centre alone then finds no door. The footprint is sampled on a grid instead,
    and of the carriers found under it, the one under the most points is taken (a neighbour
    touched at the box's edge is not)."""
    import numpy as np

    half_x, half_y = box.size_m[0] / 2, box.size_m[1] / 2
    steps = np.linspace(-1.0, 1.0, DOOR_LOOKUP_GRID) * 0.9
    local = [[0.0, 0.0, 0.0]] + [[sx * half_x, sy * half_y, 0.0] for sx in steps for sy in steps]
    counts: dict[str, int] = {}
    for x, y, _ in box.to_world(np.array(local)):
        name = world.articulated_at(float(x), float(y))
        if name:
            counts[name] = counts.get(name, 0) + 1
    return max(counts, key=lambda name: counts[name]) if counts else ""


__all__ = ["GetMappedCarrier", "articulated_under"]
