"""The planner's view of a carrier the robot found itself: the GetMappedCarrier behaviour.

The pose planner takes a carrier as a :class:`~godhs_bt.planning.inspection.CarrierCloud` (M_C,
M_C* and the carrier's box) and the floor as a :class:`~godhs_bt.capabilities.FloorMap`.
GetCarrierCloud reads both from the world's model of the scene; this behaviour makes them from
what the robot mapped: the carrier list (DetectCarriers), the fused clouds (GetCarrierPCL) and
the occupancy grid, with the box estimated by :func:`~godhs_bt.mapping.carrier_box.estimate_box`.
It writes the same keys as GetCarrierCloud, so the planning stages after it run unchanged.
"""

from __future__ import annotations

import math
from typing import Any

from godhs_bt.bt.behaviour import Status
from godhs_bt.capabilities import Articulation
from godhs_bt.params import Key, Param
from godhs_bt.planning.memo import Memo

from .plan_memo import inputs_digest
from .planning import _REASON, MAP_RESOLUTION_M, _Stage, content_of, mark_contacts

# An approach pose stands near the point this far before the carrier's front [m], at least the
# second this far, and at most the third from the point: room to turn, the carrier in view.
APPROACH_M = 1.0
APPROACH_MIN_M = 0.6
APPROACH_SEARCH_M = 2.0
# How many boxes and approach poses a process remembers, by the digest of what each was made from
# (:mod:`godhs_bt.planning.memo`): a search of an explored home for another target asks for the
# same carriers' boxes on the same map (some 30 ms each) and their approaches (20 ms).
REMEMBERED = 1024
_BOXES: Memo[Any] = Memo(REMEMBERED)
_APPROACHES: Memo[Any] = Memo(REMEMBERED)


class GetMappedCarrier(_Stage):
    """M_C, M_C* and the box of a carrier of the robot's carrier list, and the map as the floor.

    The cloud is GetCarrierPCL's fusion of the captures; the box is estimated from it and the
    grid (the front faces free floor; what opens it is the model's); with ``swept`` the room its
    door or drawer needs to open joins the footprint, so that CH poses leave it free. The world's
    name for opening it (``handle``) comes from the Articulation capability, asked where the
    carrier stands. With ``opened`` (after OpenCarrier) the closed front's points leave the
    cloud and the door or drawer, as far open as the world's joint says, joins it (a door drawn
    on either front corner: its hinge cannot be told from the closed cloud). ``approach`` is a
    pose before the front, facing the carrier, where the robot fits with its folded arm
    (:func:`approach_pose`): a goal from which the CH routes are short. FAILURE with the reason
    when the carrier is not in the list, has no cloud (GetCarrierPCL skipped it: the reason it
    gave), its cloud holds no box, or the world opens nothing where a door or drawer should be.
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
        Key("carriers", "read", "the carrier list (CarrierMap)", default="{carrier_map}"),
        Key("clouds", "read", "carrier ID -> {cloud, footprint} (GetCarrierPCL)", default="{carrier_clouds}"),
        Key("skipped", "read", "carrier ID -> why it has no cloud", default="{skipped_carriers}"),
        Key("grid", "read", "the occupancy grid", default="{grid}"),
        Key("contacts", "read", "[x, y] points where the base touched what the map did not show "
            "(NavigateToCHPose): occupied on the floor map", default="{contacts}"),
        Key("cloud", "write", "the carrier's cloud (CarrierCloud)", default="{carrier_cloud}"),
        Key("floor", "write", "the floor map (FloorMap)", default="{floor_map}"),
        Key("opening", "write", "what opens the carrier: door, drawer, or ''", default="{carrier_opening}"),
        Key("approach", "write", "[x, y, yaw]: before the carrier's front, facing it, where the robot fits",
            default="{carrier_approach}"),
        Key("handle", "write", "the world's name for opening it ('' when nothing opens it)",
            default="{carrier_handle}", log=True),
        _REASON,
    )  # fmt: skip
    requires = (Articulation,)
    _no_handle = ""

    def initialise(self) -> None:
        self._inputs = self._gather()
        if isinstance(self._inputs, str):
            self._future = None
            return
        super().initialise()

    def update(self) -> Status:
        if isinstance(self._inputs, str):
            return self.refuse(self._inputs)
        status = super().update()
        if status == Status.SUCCESS and self._no_handle:
            return self.refuse(self._no_handle)
        return status

    def _gather(self) -> tuple[Any, ...] | str:
        carriers = self.read("carriers", None)
        if carriers is None:
            return f"no carrier list at {self.key_name('carriers')} (explore first)"
        carrier = self.p.carrier
        instance = carriers.instances.get(carrier)
        if instance is None:
            known = ", ".join(sorted(carriers.instances)) or "none"
            return f"no carrier {carrier} in the carrier list; it holds {known}"
        entry = (self.read("clouds", None) or {}).get(carrier)
        if entry is None:
            why = (self.read("skipped", None) or {}).get(carrier, "GetCarrierPCL did not fuse it")
            return f"{carrier} has no cloud: {why}"
        grid = self.read("grid", None)
        if grid is None:
            return f"no occupancy grid at {self.key_name('grid')} (explore first)"
        position = None
        if self.p.opened:
            # How far the robot opened it: the world's joint, found where the carrier stands.
            centre = (instance.box_min[:2] + instance.box_max[:2]) / 2
            articulation = self.capability(Articulation)
            handle = articulation.articulated_at(float(centre[0]), float(centre[1]))
            if handle is not None:
                position = articulation.carrier_state(handle).position
        contacts = list(self.read("contacts", None) or [])
        return carrier, instance.label, entry["cloud"], grid, position, carriers, contacts

    def work(self) -> Any:
        import numpy as np

        from godhs_bt.capabilities import FloorMap
        from godhs_bt.mapping.carrier_box import estimate_box, opened_points, opening_sweep
        from godhs_bt.planning.features import FootprintGrid, checked_cloud
        from godhs_bt.planning.inspection import CarrierCloud

        assert not isinstance(self._inputs, str)
        carrier, model, points, grid, position, carriers, contacts = self._inputs
        points = checked_cloud(points)

        def box_of() -> Any:
            return estimate_box(points, model, grid, models=carriers.models)

        key = inputs_digest("box", points, model, grid, carriers.models)
        box = box_of() if key is None else _BOXES.get_or_make(key, box_of)
        sweep = opening_sweep(box) if self.p.swept else None
        if self.p.opened and box.opening and position is not None:
            # The cloud was captured closed: its front (the door or the drawer's face, a handle
            # on it) no longer hides the inside, and the door or drawer stands before it now,
            # where the IK, the CH poses and the camera must reckon with it.
            points = opened_points(points, box, position)
        occupied = points if sweep is None else np.concatenate([points, sweep])
        footprint = FootprintGrid.from_points(occupied, MAP_RESOLUTION_M)
        source = f"the {model}'s fused camera captures ({len(points)} points)"
        cloud = CarrierCloud(carrier, points, footprint, box, source, sweep)
        obstacles = grid.obstacles()
        top = carrier_tops(carriers, obstacles.shape, grid.offset_cells, grid.resolution_m)
        floor = FloorMap(obstacles, grid.free() & ~obstacles, grid.offset_cells, grid.resolution_m, top)
        if contacts:
            # What the base ran into since the map was made stays in the way of every plan.
            floor = mark_contacts(floor, contacts)
        approach = _APPROACHES.get_or_make(content_of(floor, cloud), lambda: approach_pose(floor, cloud))
        return cloud, floor, list(approach)

    def done(self, result: Any) -> str:
        cloud, floor, approach = result
        handle = ""
        self._no_handle = ""
        if cloud.box.opening:
            x, y = cloud.box.center_xy
            handle = self.capability(Articulation).articulated_at(x, y) or ""
            if not handle:
                self._no_handle = (
                    f"the world opens no {cloud.box.opening} at {cloud.carrier} ({x:.2f}, {y:.2f})"
                )
        self.write("cloud", cloud)
        self.write("floor", floor)
        self.write("opening", cloud.box.opening)
        self.write("handle", handle)
        self.write("approach", approach)
        return f"{len(cloud.points)} points, {cloud.box.opening or 'nothing'} to open, from {cloud.source}"


def carrier_tops(carriers: Any, shape: tuple[int, ...], offset_cells: Any, resolution_m: float) -> Any:
    """The :attr:`~godhs_bt.capabilities.FloorMap.top_m` grid of a carrier list: in the cells of
    each carrier's footprint (the cells whose centre lies in the hull of the points seen on it),
    the top of its box [m]; NaN in every other cell. Where two overlap, the higher one."""
    import numpy as np
    from skimage.draw import polygon

    top = np.full(shape, np.nan)
    for instance in carriers.instances.values():
        hull = np.asarray(instance.footprint(), dtype=float).reshape(-1, 2)
        if len(hull) < 3:
            continue
        # Continuous cell coordinates in which cell i's centre is i (skimage fills by centres).
        cells = hull / resolution_m - np.asarray(offset_cells, dtype=float) - 0.5
        mask = np.zeros(shape, dtype=bool)
        mask[polygon(cells[:, 0], cells[:, 1], shape)] = True
        top[mask] = np.fmax(top[mask], float(instance.box_max[2]))
    return top


def approach_pose(floor: Any, cloud: Any) -> list[float]:
    """A pose facing the carrier before its front where the robot fits holding that heading with
    its folded arm, off the sweep of its door (:func:`~godhs_bt.behaviours.planning.drive_planner`
    with ``sweep``): of the cells at least
    ``APPROACH_MIN_M`` before the front and within ``APPROACH_SEARCH_M`` of the point
    ``APPROACH_M`` before it, the nearest to that point; the point itself when none fits, which
    a drive to it then refuses with the reason."""
    import numpy as np

    from .planning import drive_planner

    box = cloud.box
    cos, sin = math.cos(box.yaw_rad), math.sin(box.yaw_rad)
    facing = math.remainder(box.yaw_rad + math.pi, math.tau)
    front = box.size_m[0] / 2
    nominal = np.array(
        [box.center_xy[0] + (front + APPROACH_M) * cos, box.center_xy[1] + (front + APPROACH_M) * sin]
    )
    # A place to stand while the door opens: off its sweep.
    planner = drive_planner(floor, facing, cloud, sweep=True)
    cells = np.argwhere(planner.traversable)
    if len(cells):
        centres = planner.grid.centres_of(cells)
        ahead = (centres[:, 0] - box.center_xy[0]) * cos + (centres[:, 1] - box.center_xy[1]) * sin
        distance = np.hypot(*(centres - nominal).T)
        fits = (ahead >= front + APPROACH_MIN_M) & (distance <= APPROACH_SEARCH_M)
        if fits.any():
            x, y = centres[np.flatnonzero(fits)[np.argmin(distance[fits])]]
            return [float(x), float(y), facing]
    return [float(nominal[0]), float(nominal[1]), facing]
