"""The robot's carrier list: carrier instances built from detections.

A detector names classes, not pieces of furniture: two fridges are two ``fridge`` detections, and one
table seen from five places is five. :class:`CarrierMap` turns detections of the carrier models into
instances with stable IDs (``table_1``, ``table_2`` in the order they were first found): a detection
joins the instance of its class whose 3D box it overlaps (within ``merge_margin_m``), or starts a new
one, and an instance seen again gathers the new points, so its box and footprint grow to the whole
piece as the robot sees more of it. Two instances that come to overlap are merged (the older ID
stays). This list, not the scene file, is what the search ranks.

Two pieces of one model side by side (a run of counters, two shelves back to back) have boxes that
touch, and box overlap alone would make them one carrier, centred between them, matching neither.
The detector tells them apart, though, whenever both are in one capture: two detections of one
capture are never folded into one instance, and two instances once detected apart are never merged.

Box overlap also splits a piece the robot only ever saw in parts: a table glimpsed twice through a
doorway, its east edge from one place and a west leg from another, gives two ``table`` instances
with its unseen middle between them. Once the map is complete, :meth:`CarrierMap.join_unseparated`
joins such parts, by what the map holds between them: two pieces stand apart when the camera saw
bare floor between them (off-plane free cells: nothing in the obstacle band there) or a wall runs
across the gap (occupied cells of the LiDAR's plane that cut one box off from the other); a gap
with neither was never seen, so nothing tells the parts apart. Two shelves side by side, each seen
only at its far end, look the same, though; what tells them apart is that one shelf is not that
long. So parts are joined only into a piece no longer than pieces of their model come: the
catalogue's typical size (a detector's class prior) by :data:`LARGEST_PIECE_FACTOR`. Instances
told apart in one capture stay apart here too.

Each instance keeps its points (voxel-thinned, so a long exploration does not pile up copies), its
box, its footprint (the points' 2D convex hull, from scipy) and its room, given by a function from a
position to a room ID (a room segmentation), when there is one.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from godhs_bt.mapping.perception import Detection, PerceptionError
from godhs_bt.mapping.voxels import first_per_voxel

if TYPE_CHECKING:
    from godhs_bt.catalogue import CarrierModel
    from godhs_bt.mapping.grid import OccupancyGrid

RoomOf = Callable[[float, float], "str | None"]

# Pieces of one model vary around its typical size: the bundled homes' tables are up to a third
# longer than the catalogue's. Parts are joined into a piece at most this many times the
# typical longest side.
LARGEST_PIECE_FACTOR = 1.5


@dataclass
class CarrierInstance:
    """One piece of furniture the robot has detected.

    Attributes:
        id: the stable ID, ``<model>_<n>``.
        label: the carrier model (the detections' class).
        points: the points seen on it so far, N x 3 in the world frame [m], voxel-thinned.
        box_min: their lower corner (x, y, z) [m].
        box_max: their upper corner (x, y, z) [m].
        detections: how many detections it gathered.
        first_seen_s: the time of its first detection [s].
        room: the room it stands in (by its footprint's centre), None before rooms are known.
    """

    id: str
    label: str
    points: np.ndarray
    box_min: np.ndarray
    box_max: np.ndarray
    detections: int = 1
    first_seen_s: float = 0.0
    room: str | None = None
    _footprint: np.ndarray | None = field(default=None, repr=False)

    @property
    def center(self) -> np.ndarray:
        """The box's centre (x, y, z) [m]."""
        return np.asarray((self.box_min + self.box_max) / 2.0)

    def footprint(self) -> np.ndarray:
        """The points' 2D convex hull on the floor, M x 2 [m] counter-clockwise (the box's corners
        when the points are too few or collinear for a hull)."""
        if self._footprint is None:
            self._footprint = _hull(self.points[:, :2], self.box_min[:2], self.box_max[:2])
        return self._footprint


class CarrierMap:
    """Detections of carrier models, merged into instances (see the module docstring).

    Args:
        carrier_models: the classes that are carriers (default: those of ``models``); other
            detections (items) are left to the caller.
        merge_margin_m: boxes this close or overlapping belong to one instance [m].
        voxel_m: the cell size points are thinned to [m].
        typical_size_m: each model's typical longest side on the floor [m] (default: the
            models'), which :meth:`join_unseparated` keeps a joined piece within; a model
            without one is never joined.
        models: the carrier classes with their models, as the detector knows them
            (:meth:`godhs_bt.capabilities.Camera.carrier_classes`; default: the catalogue's), which
            say what a carrier of a class opens with and where on it things can be (:attr:`models`).
    """

    def __init__(
        self,
        carrier_models: Iterable[str] | None = None,
        merge_margin_m: float = 0.05,
        voxel_m: float = 0.02,
        typical_size_m: dict[str, float] | None = None,
        models: Mapping[str, CarrierModel] | None = None,
    ) -> None:
        if models is None:
            from godhs_bt.catalogue import MODELS

            models = MODELS
        self.models: dict[str, CarrierModel] = dict(models)
        if carrier_models is None:
            carrier_models = self.models
        if typical_size_m is None:
            typical_size_m = {name: max(model.size_m[:2]) for name, model in self.models.items()}
        self.typical_size_m = dict(typical_size_m)
        if merge_margin_m < 0 or voxel_m <= 0:
            raise PerceptionError(
                f"CarrierMap needs merge_margin_m >= 0 and voxel_m > 0, got {merge_margin_m} and {voxel_m}"
            )
        self.carrier_models = frozenset(carrier_models)
        self.merge_margin_m = merge_margin_m
        self.voxel_m = voxel_m
        self.instances: dict[str, CarrierInstance] = {}
        self._counts: dict[str, int] = {}
        # Pairs of instances detected apart in one capture: never merged.
        self._apart: set[frozenset[str]] = set()

    def update(self, detections: Iterable[Detection], room_of: RoomOf | None = None) -> list[str]:
        """Fold detections into the instances; returns the IDs of the instances they touched.

        Args:
            detections: one capture's detections (other classes than carriers are skipped).
            room_of: the room ID at a floor position (x, y), to assign the touched instances a room.
        """
        touched: dict[str, None] = {}
        for detection in detections:
            if detection.label not in self.carrier_models or len(detection.points) == 0:
                continue
            touched[self._fold(detection, taken=set(touched))] = None
        for instance_id in list(touched):
            if instance_id not in self.instances:  # merged into an older one meanwhile
                touched.pop(instance_id)
        # Told apart in one capture, so two pieces for good, however close they stand.
        self._apart.update(frozenset((a, b)) for a in touched for b in touched if a < b)
        if room_of is not None:
            self.assign_rooms(room_of, touched)
        return list(touched)

    def add_unseen(
        self,
        detections: Iterable[Detection],
        near_m: float,
        room_of: RoomOf | None = None,
        growing: Iterable[str] = (),
    ) -> list[str]:
        """Add the carriers of ``detections`` that are none of the instances; returns the IDs of
        the instances started or grown.

        A detection whose box comes within ``near_m`` of an instance of its class is that instance
        seen again and is left out, so that the instances a search is ranking keep their IDs,
        points and boxes (folding it in could merge two of them). The margin is wider than
        ``merge_margin_m``: a part of a known piece the exploration did not see (a table's far
        end) is that piece, not a new one. Only the instances of ``growing`` (those this added
        before) gather the detections near them, as :meth:`update` folds them: one capture
        rarely shows all of a piece. The others start instances (two of one capture stay two),
        given their room by ``room_of``.
        """
        if near_m < 0:
            raise PerceptionError(f"add_unseen needs near_m >= 0, got {near_m}")
        grow = set(growing)
        kept = []
        for d in detections:
            if d.label not in self.carrier_models or not len(d.points):
                continue
            near = [c.id for c in self.instances.values() if c.label == d.label and _within(c, d, near_m)]
            if all(i in grow for i in near):
                kept.append(d)
        if not kept:
            return []
        before = {i: c.detections for i, c in self.instances.items()}
        # Folded as update folds, but within near_m: a kept detection lies that near none but
        # instances it may grow.
        margin, self.merge_margin_m = self.merge_margin_m, near_m
        try:
            self.update(kept, room_of)
        finally:
            self.merge_margin_m = margin
        return [i for i, c in self.instances.items() if before.get(i) != c.detections]

    def join_unseparated(self, grid: OccupancyGrid) -> list[tuple[str, str]]:
        """Join instances of one model that nothing on ``grid`` tells apart (see the module docstring).

        Two instances of one model, never detected apart in one capture and side by side in height,
        are one piece when their common box is no longer on the floor than
        ``LARGEST_PIECE_FACTOR`` times the model's typical size and, in that box's rectangle on
        the floor, outside their own boxes, no cell is off-plane free (bare floor seen) and the
        cells the LiDAR's plane holds occupied do not cut one box off from the other
        (4-connected). The older ID stays.

        Returns:
            The (kept, joined) ID pairs, in the order joined.
        """
        from scipy import ndimage

        bare = grid.off_plane_free()
        walls = grid.occupied()
        joined: list[tuple[str, str]] = []
        merged = True
        while merged:  # a join grows a box, which may bring a third part within reach
            merged = False
            ids = list(self.instances)
            for n, a in enumerate(ids):
                for b in ids[n + 1 :]:
                    keep, part = self.instances[a], self.instances[b]
                    if keep.label != part.label or frozenset((a, b)) in self._apart:
                        continue
                    if keep.box_min[2] > part.box_max[2] or part.box_min[2] > keep.box_max[2]:
                        continue
                    sides = np.maximum(keep.box_max, part.box_max) - np.minimum(keep.box_min, part.box_min)
                    largest = LARGEST_PIECE_FACTOR * self.typical_size_m.get(keep.label, 0.0)
                    if float(max(sides[0], sides[1])) > largest:
                        continue
                    if _separated(grid, bare, walls, keep, part, ndimage.label):
                        continue
                    self._absorb(keep, part)
                    joined.append((a, b))
                    merged = True
                    break
                if merged:
                    break
        return joined

    def _absorb(self, keep: CarrierInstance, part: CarrierInstance) -> None:
        keep.points = self._thin(np.concatenate([keep.points, part.points]))
        keep.box_min = np.minimum(keep.box_min, part.box_min)
        keep.box_max = np.maximum(keep.box_max, part.box_max)
        keep.detections += part.detections
        keep.first_seen_s = min(keep.first_seen_s, part.first_seen_s)
        keep._footprint = None
        del self.instances[part.id]
        # What was told apart from the part is told apart from the piece it belongs to.
        for pair in [p for p in self._apart if part.id in p]:
            self._apart.discard(pair)
            (other,) = pair - {part.id}
            if other != keep.id:
                self._apart.add(frozenset((keep.id, other)))

    def assign_rooms(self, room_of: RoomOf, ids: Iterable[str] | None = None) -> None:
        """Give instances (all by default) the room at their footprint's centre."""
        for instance_id in self.instances if ids is None else ids:
            instance = self.instances[instance_id]
            x, y = instance.center[:2]
            instance.room = room_of(float(x), float(y))

    def in_room(self, room: str) -> list[CarrierInstance]:
        """The instances in ``room``, in the order found."""
        return [c for c in self.instances.values() if c.room == room]

    def _fold(self, detection: Detection, taken: set[str]) -> str:
        # Not an instance another detection of this capture is (the network told the two apart),
        # and of the rest the one it overlaps most, with those not told apart from that one.
        matches = [
            c
            for c in self.instances.values()
            if c.label == detection.label and c.id not in taken and self._near(c, detection)
        ]
        if matches:
            order = {instance_id: rank for rank, instance_id in enumerate(self.instances)}
            best = max(matches, key=lambda c: (_overlap(c, detection), -order[c.id]))
            matches = [
                c for c in matches if c is best or frozenset((c.id, best.id)) not in self._apart
            ]  # still oldest first
        if not matches:
            count = self._counts.get(detection.label, 0) + 1
            self._counts[detection.label] = count
            instance_id = f"{detection.label}_{count}"
            self.instances[instance_id] = CarrierInstance(
                id=instance_id,
                label=detection.label,
                points=self._thin(detection.points),
                box_min=detection.box_min.copy(),
                box_max=detection.box_max.copy(),
                first_seen_s=detection.sim_time_s,
            )
            return instance_id
        keep, *others = matches  # the oldest (dicts keep insertion order)
        points = [keep.points, detection.points, *(o.points for o in others)]
        keep.points = self._thin(np.concatenate(points))
        keep.box_min = np.minimum.reduce([keep.box_min, detection.box_min, *(o.box_min for o in others)])
        keep.box_max = np.maximum.reduce([keep.box_max, detection.box_max, *(o.box_max for o in others)])
        keep.detections += 1 + sum(o.detections for o in others)
        keep._footprint = None
        for other in others:
            del self.instances[other.id]
        return keep.id

    def _near(self, instance: CarrierInstance, detection: Detection) -> bool:
        margin = self.merge_margin_m
        return bool(
            np.all(detection.box_min <= instance.box_max + margin)
            and np.all(instance.box_min <= detection.box_max + margin)
        )

    def _thin(self, points: np.ndarray) -> np.ndarray:
        # One point per voxel (the first): a cheap voxel filter, in the voxel grid of the world frame
        # so that thinning the same points twice changes nothing.
        return np.asarray(points[first_per_voxel(points, self.voxel_m)])


@dataclass
class ItemSighting:
    """Where the robot has seen an item of one type (items are not told apart, only counted).

    Attributes:
        label: the item type (the detections' class).
        center: the mean centre of its detections (x, y, z) [m].
        detections: how many detections it gathered.
        room: the room it lies in, None before rooms are known.
    """

    label: str
    center: np.ndarray
    detections: int = 1
    room: str | None = None


class ItemMap:
    """Detections of items, merged by type and place: the objects a room is typed by besides its carriers.

    InferRoom (Algorithm 1, line 5) asks which room type the objects seen in a room suggest; an
    item on a carrier (a towel, a pot) says as much about a room as the carrier does. Detections
    of one type whose centres lie within ``merge_distance_m`` are one sighting.

    Args:
        carrier_models: the classes that are carriers, left to :class:`CarrierMap` (default: the
            catalogue's models).
        merge_distance_m: detections of one type this close are one sighting [m].
    """

    def __init__(self, carrier_models: Iterable[str] | None = None, merge_distance_m: float = 0.5) -> None:
        if carrier_models is None:
            from godhs_bt.catalogue import MODELS

            carrier_models = MODELS
        if merge_distance_m < 0:
            raise PerceptionError(f"ItemMap needs merge_distance_m >= 0, got {merge_distance_m}")
        self.carrier_models = frozenset(carrier_models)
        self.merge_distance_m = merge_distance_m
        self.sightings: list[ItemSighting] = []

    def update(self, detections: Iterable[Detection]) -> int:
        """Fold the item detections in; returns how many new sightings they made."""
        new = 0
        for detection in detections:
            if detection.label in self.carrier_models or len(detection.points) == 0:
                continue
            center = detection.center
            near = [
                s
                for s in self.sightings
                if s.label == detection.label
                and float(np.linalg.norm(s.center - center)) <= self.merge_distance_m
            ]
            if near:
                sighting = near[0]
                sighting.center = (sighting.center * sighting.detections + center) / (sighting.detections + 1)
                sighting.detections += 1
            else:
                self.sightings.append(ItemSighting(detection.label, center))
                new += 1
        return new

    def assign_rooms(self, room_of: RoomOf) -> None:
        """Give every sighting the room at its centre."""
        for sighting in self.sightings:
            sighting.room = room_of(float(sighting.center[0]), float(sighting.center[1]))

    def in_room(self, room: str) -> list[ItemSighting]:
        """The sightings in ``room``, in the order found."""
        return [s for s in self.sightings if s.room == room]


def _separated(
    grid: OccupancyGrid,
    bare: np.ndarray,
    walls: np.ndarray,
    a: CarrierInstance,
    b: CarrierInstance,
    label: Callable[..., tuple[np.ndarray, int]],
) -> bool:
    """Whether ``grid`` shows bare floor between the boxes of ``a`` and ``b``, or a wall across."""

    def cells(low: np.ndarray, high: np.ndarray) -> tuple[slice, slice]:
        (i0, j0), (i1, j1) = (
            grid.cell_of(float(low[0]), float(low[1])),
            grid.cell_of(float(high[0]), float(high[1])),
        )
        nx, ny = grid.shape
        return slice(max(i0, 0), min(i1 + 1, nx)), slice(max(j0, 0), min(j1 + 1, ny))

    union = np.zeros(grid.shape, dtype=bool)
    union[cells(np.minimum(a.box_min, b.box_min), np.maximum(a.box_max, b.box_max))] = True
    own_a, own_b = np.zeros_like(union), np.zeros_like(union)
    own_a[cells(a.box_min, a.box_max)] = True
    own_b[cells(b.box_min, b.box_max)] = True
    if not (own_a.any() and own_b.any()):  # off the map: nothing seen between them either way
        return True
    gap = union & ~own_a & ~own_b
    if (gap & bare).any():
        return True
    components, _ = label(union & ~(gap & walls))
    return not (set(np.unique(components[own_a])) & set(np.unique(components[own_b]))) - {0}


def _within(instance: CarrierInstance, detection: Detection, margin_m: float) -> bool:
    """Whether the boxes of an instance and a detection come within ``margin_m`` of each other."""
    return bool(
        np.all(detection.box_min <= instance.box_max + margin_m)
        and np.all(instance.box_min <= detection.box_max + margin_m)
    )


def _overlap(instance: CarrierInstance, detection: Detection) -> float:
    """The volume the boxes of an instance and a detection share [m³] (0 when they only touch)."""
    sides = np.minimum(instance.box_max, detection.box_max) - np.maximum(instance.box_min, detection.box_min)
    return float(np.prod(np.clip(sides, 0.0, None)))


def _hull(xy: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    corners = np.array([[low[0], low[1]], [high[0], low[1]], [high[0], high[1]], [low[0], high[1]]])
    if len(xy) < 3 or np.linalg.matrix_rank(xy - xy.mean(axis=0)) < 2:
        return corners
    from scipy.spatial import ConvexHull, QhullError

    try:
        hull = ConvexHull(xy)
    except QhullError:
        return corners
    return np.asarray(xy[hull.vertices])
