"""Whether a search's target can be seen at all: the benchmark's truth, never the robot's.

A search may fail because nothing could have found its target: an item on a top above the
highest camera the arm lifts (a shelf's top at 1.8 m, which the wrist camera would have to look
down onto), or behind a carrier's back where no base pose fits. Counted with the others, such a
search lowers every tree's success alike and says nothing of the search; so a benchmark counts
it apart, from the world's truth: :func:`target_feasibility` asks, for each item of the
target's type where the world put it, whether some collision-free pose of the base and arm has
the wrist camera see it, the carrier's door or drawer open where it has one.

How: the planner's observability sampling
(:func:`~godhs_bt.planning.observability.observable_points`) on the true carrier, as ``godhs-bt
bench planner`` measures ``coverage_of_observable``: the carrier's model surfaces every 1 cm
(the world's SceneGeometry), its feature map as PredictFeatureMap makes it, the scene's floor
plan for where the base may stand, and the camera the tree plans with (darko.yaml's, to 1.5 m).
First the feature map's points where the item lies are asked about (within :data:`NEAR_M` of its
box in the plane and :data:`NEAR_Z_M` in height): camera poses aimed at them from every
direction, kept where a free CH pose reaches them and the hand stands clear, and the ones that
see them asked of IK (:data:`IK_CHECKS`). Unseen there, the item's own box is, where it stands
out of the surface: a plant 0.3 m tall on a top at 1.8 m shows above the top's edge, from a
camera below it that sees nothing of the top. The item counts as seen when some point of
either is seen from a pose IK took, or, with the checks used up, from a pose not yet asked
(``ik_upper_bound``). Unseen by both, the planner itself is asked last: the feature planned on
the true carrier (:func:`~godhs_bt.planning.inspection.plan_feature`), whose IK-reached views
may find the narrow way in that random aims miss (under a bed's frame, from 1.4 m off).

Only the carrier hides the item (for an inside, its carcass too), not the walls or other
furniture, and the detector's least segment is not asked for: the answer errs towards seeable, so
that a search called infeasible is one no camera pose sees, to the sampling's density. Whether the
base can drive to that pose from its start, and whether the robot opens the door itself, are the
search's business (``no_route``, ``door_not_opened``), not this one's.

The truth is the world's: the scene with the target placed, built as an episode builds it but
with a fixed seed (:data:`WORLD_SEED`; another seed moves an item within its cell of the
feature's grid by a quarter of the cell's slack at most), and the sampling's seed is fixed too,
so that one (scene file, target) has one answer for every tree and seed, and a record is
reproducible. A door or drawer is opened by the world with the robot out of its way: the robot
stands before the carrier's front for the world to accept the motion and is then put off the
home while the door swings, so the door opens as far as the walls and the furniture let it.

Nothing here is on the blackboard or in a tree: the episode runner (:mod:`godhs_bt.episodes.run`)
asks it after the search, and keeps the answer once per (scene, target) in the benchmark's folder
(:func:`remembered`), so that the trees of a benchmark share it.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import math
import os
import tempfile
import time
from collections.abc import Callable, Iterator, Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from godhs_bt.caches import Caches

# Camera poses sampled per item, and how many of those that see it IK is asked about. A few
# thousand aimed at an item's few points leave no height or side of it unsampled; a pose IK
# takes settles the question, and one try mostly does, but under a bed, where only low views
# see in and IK refuses most of them, it took 34 tries to find one and 50 to refute them all.
SAMPLES = 5000
IK_CHECKS = 100
# The sampling's seed and the world's: fixed, so that an answer is the same on every rerun.
RNG_SEED = 0
WORLD_SEED = 0
# The feature map's points within this of the item's box count as where it lies [m]: the map's
# cells are 5 cm, and a thin item on a top lies between its points.
NEAR_M = 0.05
NEAR_Z_M = 0.1
# The item's own faces are sampled this far apart [m], above this many of the occluder's voxels
# over the surface it rests on.
BODY_SPACING_M = 0.02
BODY_LIFT_VOXELS = 1.5
# The faces of the item's box sampled, with their outward normals: all but the bottom.
_FACES = (
    ("+x", (1.0, 0.0, 0.0)),
    ("-x", (-1.0, 0.0, 0.0)),
    ("+y", (0.0, 1.0, 0.0)),
    ("-y", (0.0, -1.0, 0.0)),
    ("+z", (0.0, 0.0, 1.0)),
)
# How long the world is advanced at most while a door or drawer opens [ticks].
OPEN_TICKS = 600
# How far beyond the home's bounds the robot stands while a door opens [m].
OFF_HOME_M = 20.0
# What an answer depends on besides the scene and the target: a change of any is a new answer.
SETTINGS = {
    "samples": SAMPLES,
    "ik_checks": IK_CHECKS,
    "rng_seed": RNG_SEED,
    "world_seed": WORLD_SEED,
    "near_m": NEAR_M,
    "near_z_m": NEAR_Z_M,
    "body_spacing_m": BODY_SPACING_M,
    "body_lift_voxels": BODY_LIFT_VOXELS,
}


@dataclass(frozen=True)
class Look:
    """One sampling of an item: the points asked about and what the sampled poses made of them.

    Attributes:
        points: the points asked about.
        observable: how many of them some pose sees.
        camera_poses: sampled camera poses a free CH pose reaches with the hand clear.
        highest_camera_m: the highest of them [m] (None when none).
        ik_checked: poses asked of IK; ``ik_refuted``: points taken out because IK refused
            every pose asked that sees them.
        ik_upper_bound: the IK checks ran out: a point seen only by poses not asked counts as
            seen.
    """

    points: int
    observable: int
    camera_poses: int
    highest_camera_m: float | None
    ik_checked: int
    ik_refuted: int
    ik_upper_bound: bool


@dataclass(frozen=True)
class ItemView:
    """What the sampling found for one item of the target's type: where it lies on the
    feature (``place``: the feature map's points under and round it) and, for an item that
    stands higher than the carrier's surface hides, its own box (``body``: a plant on a high
    top shows above its edge though the top does not).

    Attributes:
        carrier: the scene's carrier it is on or in.
        feature: the carrier's feature.
        height_m: the height it rests at (its box's bottom) [m].
        place: the sampling of the feature's points where it lies (None when there are none).
        body: the sampling of its box's faces (None when the place was seen, or the item is
            too thin to stand out of the surface).
        planned: how many of the poses the planner itself plans for the feature on the true
            carrier (IK-reached EE poses of :func:`~godhs_bt.planning.inspection.plan_feature`)
            see its place or its body; None when the sampling saw it first.
        plan_error: why the planner planned no pose for the feature ("" when it did).
        opened: how far its door or drawer opened, when not all the way ("" when it did, when
            it has none, or when the feature is not its inside).
    """

    carrier: str
    feature: str
    height_m: float
    place: Look | None
    body: Look | None = None
    planned: int | None = None
    plan_error: str = ""
    opened: str = ""

    @property
    def looks(self) -> tuple[Look, ...]:
        return tuple(look for look in (self.place, self.body) if look is not None)

    @property
    def seen(self) -> bool:
        return any(look.observable for look in self.looks) or bool(self.planned)

    def reason(self) -> str:
        """Why no camera pose sees it, in one clause naming the feature, the carrier and the height."""
        where = f"{self.feature} of {self.carrier} at {self.height_m:.2f} m"
        looks = self.looks
        if not looks:
            return f"{where}: no point of its feature's map lies where it is"
        poses = max(look.camera_poses for look in looks)
        if poses == 0:
            why = "no camera pose aimed at it is reached by a free chassis pose with the hand clear"
        elif any(look.ik_refuted for look in looks):
            asked = sum(look.ik_checked for look in looks)
            why = f"IK refused every pose that sees it, {asked} asked"
        else:
            highest = max(look.highest_camera_m or 0.0 for look in looks)
            why = (
                f"the highest of the {poses} camera poses the arm reaches is at {highest:.2f} m; none sees it"
            )
        if self.plan_error:
            why += f"; the planner plans no pose for it: {self.plan_error}"
        elif self.planned == 0:
            why += "; nor does any of the planner's own poses for it"
        opened = f"; {self.opened}" if self.opened else ""
        return f"{where}: no camera pose sees it ({why}{opened})"

    @classmethod
    def from_dict(cls, saved: Mapping[str, Any]) -> ItemView:
        """The view ``dataclasses.asdict`` made of one."""
        looks = {name: Look(**saved[name]) if saved.get(name) else None for name in ("place", "body")}
        return cls(
            saved["carrier"],
            saved["feature"],
            saved["height_m"],
            looks["place"],
            looks["body"],
            saved.get("planned"),
            saved.get("plan_error", ""),
            saved.get("opened", ""),
        )


@dataclass(frozen=True)
class Feasibility:
    """Whether a search's target can be seen at all (see the module docstring).

    Attributes:
        feasible: some item of the target's type is seen from some pose the robot can take.
        reason: why not, one clause per item ("" when feasible).
        items: the items asked about, in the scene's order; the first seen ends the list.
        wall_s: how long the answer took [s].
    """

    feasible: bool
    reason: str
    items: tuple[ItemView, ...] = field(default_factory=tuple)
    wall_s: float = 0.0

    def record(self) -> dict[str, Any]:
        """The answer as an episode record holds it: ``feasible``, ``infeasible_reason`` when
        not, and ``feasibility``, each item's figures."""
        out: dict[str, Any] = {"feasible": self.feasible}
        if not self.feasible:
            out["infeasible_reason"] = self.reason
        out["feasibility"] = [asdict(item) for item in self.items]
        return out

    @classmethod
    def from_record(cls, saved: Mapping[str, Any], wall_s: float = 0.0) -> Feasibility:
        """The answer :meth:`record` wrote."""
        items = tuple(ItemView.from_dict(item) for item in saved.get("feasibility", ()))
        return cls(bool(saved["feasible"]), str(saved.get("infeasible_reason", "")), items, wall_s)


def target_feasibility(scene: Any, target: str, caches: Caches | None = None) -> Feasibility:
    """Whether ``target`` can be seen in ``scene`` (the scene with the target placed): each
    item of its type in the world's truth, until one is seen (see the module docstring).

    Args:
        scene: the episode's scene (:meth:`~godhs_bt.episodes.targets.SearchTarget.scene_with_target`).
        target: the item type searched for.
        caches: where the robot's model is kept (a new one when None).

    Raises:
        GodhsError: a carrier whose cloud or feature map cannot be made, or a world that cannot
            be built, with why.
    """
    from godhs_bt.caches import Caches
    from godhs_bt.mapping.floor import floor_grid
    from godhs_bt.planning.chassis import FreeSpace
    from godhs_bt.planning.inspection import InspectionOptions
    from godhs_bt.planning.viewpoints import CameraModel
    from godhs_bt.sim.world import DarkoWorld

    began = time.perf_counter()
    caches = caches if caches is not None else Caches()
    kinematics, reach = caches.robot_model()
    # The camera the tree plans its views with (DetermineEEPoses' default depth).
    options = InspectionOptions(CameraModel.from_config(kinematics.config))
    world = DarkoWorld(scene=scene, fidelity="kinematic", seed=WORLD_SEED)
    try:
        built = world.scene_model
        assert built is not None, "a world built from a scene has its scene model"
        bodies = [body for body, kind in built.item_types.items() if kind == target]
        if not bodies:
            return Feasibility(False, f"the scene holds no {target}", (), time.perf_counter() - began)
        free = FreeSpace(grid=floor_grid(world.floor_map(0.05)))
        # A carrier's other features before its inside, whose door stays open once opened.
        bodies.sort(key=lambda body: built.item_places[body][1] == "inside")
        views: list[ItemView] = []
        opened: dict[str, str] = {}
        for body in bodies:
            carrier, feature = built.item_places[body]
            if feature == "inside" and carrier not in opened:
                opened[carrier] = _open(world, scene, carrier)
            view = _item_view(world, body, carrier, feature, free, kinematics, reach, options)
            if feature == "inside":
                view = dataclasses.replace(view, opened=opened[carrier])
            views.append(view)
            if view.seen:
                return Feasibility(True, "", tuple(views), time.perf_counter() - began)
        reason = "; ".join(view.reason() for view in views)
        return Feasibility(False, reason, tuple(views), time.perf_counter() - began)
    finally:
        world.close()


def _item_view(
    world: Any,
    body: int,
    carrier: str,
    feature: str,
    free: Any,
    kinematics: Any,
    reach: Any,
    options: Any,
) -> ItemView:
    """The sampling of the item ``body`` on ``feature`` of ``carrier``, as the world has it now:
    its place first, then, unseen there, its own box."""
    import numpy as np

    from godhs_bt.planning.clouds import carrier_cloud
    from godhs_bt.planning.features import FeatureMap, box_cloud, predict_feature_map

    p, client = world.physics.p, world.physics.client
    low, high = (np.asarray(corner, dtype=float) for corner in p.getAABB(body, physicsClientId=client))
    cloud = carrier_cloud(world, carrier)
    whole = predict_feature_map(feature, cloud.points, cloud.footprint, cloud.box, floor=free.grid)
    points = whole.points
    near = (
        np.all(points[:, :2] >= low[:2] - NEAR_M, axis=1)
        & np.all(points[:, :2] <= high[:2] + NEAR_M, axis=1)
        & (points[:, 2] >= low[2] - NEAR_Z_M)
        & (points[:, 2] <= high[2] + NEAR_Z_M)
    )
    height = round(float(low[2]), 3)
    place = None
    if near.any():
        part = FeatureMap(feature, points[near], whole.normals[near], whole.on_surface)
        place = _look(cloud, part, free, kinematics, reach, options)
        if place.observable:
            return ItemView(carrier, feature, height, place)
    # The surface's own cubes of the occluder stand up to a voxel proud of it, and hide what is
    # lower; above them the item's faces are free space to a ray. Not its bottom face, which
    # lies on the surface.
    sides = [box_cloud(low.tolist(), high.tolist(), BODY_SPACING_M, (face,)) for face, _ in _FACES]
    normals = np.concatenate(
        [np.tile(normal, (len(side), 1)) for side, (_, normal) in zip(sides, _FACES, strict=True)]
    )
    faces = np.concatenate(sides)
    above = faces[:, 2] > low[2] + BODY_LIFT_VOXELS * options.voxel_m
    maps = [part] if place is not None else []
    body_look = None
    if above.any():
        own = FeatureMap(feature, faces[above], normals[above], on_surface=False)
        body_look = _look(cloud, own, free, kinematics, reach, options)
        if body_look.observable:
            return ItemView(carrier, feature, height, place, body_look)
        maps.append(own)
    planned, error = _planned(cloud, feature, maps, free, kinematics, reach, options)
    return ItemView(carrier, feature, height, place, body_look, planned, error)


def _planned(
    cloud: Any, feature: str, maps: list[Any], free: Any, kinematics: Any, reach: Any, options: Any
) -> tuple[int, str]:
    """How many of the EE poses the planner plans for ``feature`` and IK reaches see a point of
    ``maps``, and why it planned none ("" when it did). A second witness where the sampling saw
    nothing: the planner's rings of views stand where the arm reaches, and a view through the
    narrow gap under a bed's frame, 1.4 m off, is one of them that random aims rarely hit."""
    from godhs_bt.errors import GodhsError
    from godhs_bt.planning.inspection import feature_occluder, plan_feature
    from godhs_bt.planning.viewpoints import feature_in_view

    try:
        plan = plan_feature(cloud, feature, free, kinematics, reach, options, floor=free.grid)
    except GodhsError as exc:
        return 0, str(exc)
    reached = sorted({index for pairs in plan.ch.assignments for index, _ in pairs})
    occluder = feature_occluder(cloud, feature, options.voxel_m)
    seeing = 0
    for pose in (plan.ee.poses[index] for index in reached):
        for feature_map in maps:
            in_view = feature_in_view(feature_map, options.camera, [pose.matrix()])[0]
            visible = occluder.unoccluded(pose.position, feature_map.points[in_view], feature_map.on_surface)
            if visible.any():
                seeing += 1
                break
    return seeing, ""


def _look(cloud: Any, feature_map: Any, free: Any, kinematics: Any, reach: Any, options: Any) -> Look:
    """:func:`~godhs_bt.planning.observability.observable_points` of ``feature_map``, in figures."""
    from godhs_bt.planning.observability import observable_points

    found = observable_points(
        cloud, feature_map, free, kinematics, reach, options, samples=SAMPLES, rng_seed=RNG_SEED,
        ik_budget=IK_CHECKS,
    )  # fmt: skip
    return Look(
        len(feature_map),
        int(found.observable.sum()),
        found.reachable,
        round(found.highest_m, 3) if math.isfinite(found.highest_m) else None,
        found.ik_checked,
        found.ik_refuted,
        found.ik_checked >= IK_CHECKS,
    )


def _open(world: Any, scene: Any, carrier: str) -> str:
    """Open ``carrier``'s door or drawer as far as it goes; how far, in words ("" without one).

    The world opens a door only for a robot within reach of its handles: the robot is put at
    the middle of the carrier's front, where they are, for the world to accept the motion, then
    off the home, so that it stands in no door's way.
    """
    from godhs_bt.capabilities import MotionState

    model = scene.carrier(carrier)
    if not model.model.opening:
        return ""
    config = world.config
    x, y, yaw = (float(v) for v in model.pose)
    front = float(model.size_m[0]) / 2
    world.robot.reset_joints(config.base.joints, [x + front * math.cos(yaw), y + front * math.sin(yaw), yaw])
    motion = world.open_carrier(carrier)
    (_, x1), (_, y1) = scene.bounds_m
    world.robot.reset_joints(config.base.joints, [x1 + OFF_HOME_M, y1 + OFF_HOME_M, 0.0])
    for _ in range(OPEN_TICKS):
        if motion.state.done:
            break
        world.advance()
    state = world.carrier_state(carrier)
    if motion.state is MotionState.SUCCEEDED:
        return ""
    short = f"its {state.part} opened to {state.position:.2f} of {state.open_position:.2f} {state.unit}"
    return f"{short}: {motion.reason}" if motion.reason else short


# -- the answers kept -------------------------------------------------------------------------

# The answers this process found or read, by their key's ID: a worker runs the trees of one
# search one after another.
_KNOWN: dict[str, Feasibility] = {}


def remembered(key: Mapping[str, Any], folder: Path | None, find: Callable[[], Feasibility]) -> Feasibility:
    """The answer of ``key`` (what it depends on: the scene as placed, the target, the code,
    :data:`SETTINGS`): this process's, or the one kept in ``folder`` (``ID.json``), or ``find()``'s,
    then kept in both. Two workers asking at once (the trees of one search) take turns on the
    folder's lock of the answer, so that the second reads what the first found; the file is
    written atomically, so that no reader sees half of it."""
    from godhs_bt.episodes.explored import key_id

    ident = key_id(key)
    if ident in _KNOWN:
        return _KNOWN[ident]
    found: Feasibility | None = None
    if folder is None:
        found = find()
    else:
        path = folder / f"{ident}.json"
        with _locked(folder / f"{ident}.lock"):
            found = _read(path, key)
            if found is None:
                found = find()
                _write(path, key, found)
    _KNOWN[ident] = found
    return found


@contextlib.contextmanager
def _locked(path: Path) -> Iterator[None]:
    """Hold an exclusive lock on ``path`` (made when missing) while the block runs: ``flock``,
    which the system lets go of when its process ends, so that a killed worker leaves no lock
    held. Where there is no ``fcntl`` (Windows), no lock: two workers may then both find an
    answer, the same one."""
    try:
        import fcntl
    except ImportError:
        yield
        return
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("a") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def _read(path: Path, key: Mapping[str, Any]) -> Feasibility | None:
    try:
        saved = json.loads(path.read_text(encoding="utf-8"))
        if saved.get("key") != json.loads(json.dumps(key, default=str)):
            return None
        return Feasibility.from_record(saved["answer"], float(saved.get("wall_s", 0.0)))
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return None


def _write(path: Path, key: Mapping[str, Any], found: Feasibility) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".part")
    try:
        with os.fdopen(handle, "w", encoding="utf-8") as out:
            json.dump(
                {"key": key, "answer": found.record(), "wall_s": round(found.wall_s, 2)}, out, default=str
            )
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


__all__ = ["SETTINGS", "Feasibility", "ItemView", "Look", "remembered", "target_feasibility"]
