"""Carriers seen on the way: DetectNewCarriers and WatchRoomCarriers.

GODHS revises its rankings as the robot learns (paper Sec. III-C). The exploration's carrier list
is what the search starts from, but the search's own captures look at the home from closer and
from other places, and may show a carrier the exploration missed: a chair behind a table, a
nightstand only the LiDAR passed over. Two behaviours turn that into a re-ranking:

* ``DetectNewCarriers`` runs SemSeg on a capture of the search and adds to the carrier list the
  carriers it holds that are none of the list's, each with its room (the room segmentation's)
  and its cloud (the capture's points, fused as GetCarrierPCL fuses them), so that the carrier
  has a name, joins its room's list and can be planned like any other. It costs one SemSeg pass
  per capture, the same as TargetVisible's, and a fusion only when a carrier is new.
* ``WatchRoomCarriers`` waits, beside a room's ranked carriers, until the carrier list holds a
  carrier of that room the ranking has not taken in, and then gives the room's carriers again,
  with the reason, for ClassifyCarrier and SortCarriers to rank them anew: the ranked expansion
  adds the new carrier and reorders those not started. Which trees re-rank on it is the spec's
  choice (``rerank_on_new_carriers`` in trees/godhs.yaml).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.bt.skipping import UNTIL_WRITTEN
from godhs_bt.capabilities import Camera
from godhs_bt.events import NewCarrier
from godhs_bt.mapping.records import room_id
from godhs_bt.params import Key, Param

from .rooms import named_room_carriers

if TYPE_CHECKING:
    from godhs_bt.mapping.carrier_clouds import CloudEntry
    from godhs_bt.mapping.instances import CarrierInstance, CarrierMap
    from godhs_bt.mapping.rooms import RoomSegmentation
    from godhs_bt.sensing import CameraImages

# A re-ranking running beside another (the one after a carrier searched in vain, which may have
# started on the candidates from before the new carrier) can drop the new carrier from the
# ranking again; it is taken in once more, and at most this many times in all, so that a ranking
# that keeps leaving it out does not make the watch ask the model again and again.
MAX_RERANKS_PER_CARRIER = 2


class DetectNewCarriers(Behaviour):
    """SemSeg on the last capture; the carriers in it that are not in the carrier list join it.

    A carrier detection within ``known_margin_m`` of a listed carrier of its class is that carrier
    and changes nothing (the list the search ranks keeps its IDs and boxes). Any other starts a
    carrier (``chair_3``), given the room of the room segmentation whose floor lies nearest its
    centre (within ``carrier_room_m``; no room when there is none) and a cloud fused from the
    capture's points in ``clouds``, or, when it showed too little of it, the reason in
    ``skipped`` (GetMappedCarrier then fails on it with that reason, and the search moves on).
    Each new carrier is logged as a ``new_carrier`` event (ID, model, room, centre) and in
    ``found`` (every carrier found on the way so far). SUCCESS, whether or not one was new;
    FAILURE before it starts when there is no capture or no carrier list.
    """

    type_id = "DetectNewCarriers"
    params = (
        Param("min_pixels", int, "SemSeg: smaller segments are not reported", default=200, minimum=1),
        Param("max_depth_m", float, "SemSeg: farther surfaces are not detected [m]", default=4.0,
              minimum=0.2),
        Param("known_margin_m", float, "this near a listed carrier of its class, it is that carrier [m]",
              default=0.3, minimum=0.0),
        Param("carrier_room_m", float, "a carrier's centre lies at most this far from its room's floor [m]",
              default=1.0, minimum=0.0),
        Param("min_points", int, "a carrier cloud needs this many points after fusion", default=200,
              minimum=1),
        Param("voxel_m", float, "the voxel side the cloud is thinned to [m]", default=0.01, minimum=0.001),
        Param("footprint_resolution_m", float, "the footprint grid's cell [m]", default=0.05, minimum=0.005),
    )  # fmt: skip
    keys = (
        Key("images", "read", "the capture (CameraImages)", default="{images}", written_by="Capture"),
        Key(
            "carriers",
            "readwrite",
            "the carrier list (CarrierMap)",
            default="{carrier_map}",
            written_by="Explore",
        ),
        Key("rooms", "read", "the rooms (RoomSegmentation)", default="{rooms}"),
        Key("clouds", "readwrite", "carrier ID -> {cloud, footprint}", default="{carrier_clouds}"),
        Key("skipped", "readwrite", "carrier ID -> why it has no cloud", default="{skipped_carriers}"),
        Key("found", "readwrite", "the carriers found on the way so far", default="{new_carriers}", log=True),
    )
    requires = (Camera,)

    def update(self) -> Status:
        from godhs_bt.mapping.perception import SemSeg, SemSegConfig

        images: CameraImages = self.read("images")
        carriers: CarrierMap = self.read("carriers")
        camera = self.capability(Camera)
        seg = SemSeg(camera.class_of, SemSegConfig(min_pixels=self.p.min_pixels))
        detections = seg.detect(images, max_depth_m=self.p.max_depth_m)
        rooms: RoomSegmentation | None = self.read("rooms", None)

        def room_of(x: float, y: float) -> str | None:
            region = rooms.nearest_room(x, y, self.p.carrier_room_m) if rooms is not None else None
            return room_id(region.label) if region is not None else None

        found = list(self.read("found", None) or [])
        touched = carriers.add_unseen(detections, self.p.known_margin_m, room_of, growing=found)
        if not touched:
            self.feedback_message = f"no new carrier among {len(detections)} detections"
            return Status.SUCCESS
        clouds: dict[str, CloudEntry] = dict(self.read("clouds", None) or {})
        skipped: dict[str, str] = dict(self.read("skipped", None) or {})
        new = [i for i in touched if i not in found]
        shown = []
        for carrier_id in touched:
            instance = carriers.instances[carrier_id]
            # Seen again, its cloud is fused anew from every view of it so far.
            why = self._fuse(instance, clouds)
            if why:
                skipped[carrier_id] = why
            else:
                skipped.pop(carrier_id, None)
            room = instance.room or "no room"
            shown.append(
                f"{carrier_id} in {room}"
                + (" (seen again)" if carrier_id not in new else "")
                + (f" (no cloud: {why})" if why else "")
            )
            if carrier_id not in new:
                continue
            self.events.emit(
                NewCarrier(
                    node=self.name,
                    carrier=carrier_id,
                    model=instance.label,
                    room=instance.room,
                    xy=[round(float(v), 3) for v in instance.center[:2]],
                    cloud=not why,
                )
            )
        self.write("carriers", carriers)
        self.write("clouds", clouds)
        self.write("skipped", skipped)
        if new:
            self.write("found", [*found, *new])
        self.feedback_message = "carriers found on the way: " + ", ".join(shown)
        return Status.SUCCESS

    def _fuse(self, instance: CarrierInstance, clouds: dict[str, CloudEntry]) -> str:
        """Fuse the new carrier's cloud into ``clouds``; the reason when it was seen too little."""
        from godhs_bt.mapping.carrier_cloud import SparseCloudError
        from godhs_bt.mapping.carrier_clouds import cloud_entry

        try:
            clouds[instance.id] = cloud_entry(
                instance, self.p.voxel_m, self.p.min_points, self.p.footprint_resolution_m
            )
        except SparseCloudError as exc:
            return str(exc)
        return ""


class WatchRoomCarriers(Behaviour):
    """RUNNING until the carrier list holds a carrier of the room that its ranking has not taken in;
    then SUCCESS with the room's carriers in ``ids`` and the reason (``new carrier seen: chair_3``).

    A carrier of the room is taken in when it is in the ranking, was searched, or was classified
    as no carrier for the target (in ``ids`` but not in ``candidates``). One the ranking lost to a
    re-ranking beside this one is taken in again, at most ``MAX_RERANKS_PER_CARRIER`` times in
    all. FAILURE when the room is not named (NameRooms first).
    """

    type_id = "WatchRoomCarriers"
    params = (Param("room", str, "the room's name (kitchen_1)"),)
    keys = (
        Key("index", "read", "room name -> {id, type, goal}", default="{room_index}"),
        Key("carriers", "read", "the carrier list (CarrierMap)", default="{carrier_map}"),
        Key("ids", "readwrite", "the room's carrier IDs (RoomCarriers)", default="{room_carriers}", log=True),
        Key("candidates", "read", "those classified as carriers for the target", default="{room_candidates}"),
        Key("ranking", "read", "the room's carriers in search order", default="{carrier_ranking}"),
        Key("searched", "read", "the carriers searched without success", default="{searched_carriers}"),
        Key("reason", "write", "why the room's carriers are ranked again", default="{new_carriers_reason}"),
    )  # fmt: skip

    # Carrier ID -> how many times a re-ranking took it in.
    _taken: dict[str, int] | None = None

    def initialise(self) -> None:
        # Kept from one watch to the next: the node is built once per room.
        if self._taken is None:
            self._taken = {}

    def awaits(self) -> Callable[[], bool] | None:
        """It reads only the blackboard, which no one writes while the tree is not ticked."""
        return UNTIL_WRITTEN

    def update(self) -> Status:
        entry, room = named_room_carriers(self, self.p.room)
        if entry is None:
            return Status.FAILURE
        ids = list(self.read("ids", None) or [])
        candidates = set(self.read("candidates", None) or [])
        accounted = set(self.read("ranking", None) or []) | set(self.read("searched", None) or [])
        accounted |= {i for i in ids if i not in candidates}
        taken = self._taken
        assert taken is not None
        new = [i for i in room if i not in accounted and taken.get(i, 0) < MAX_RERANKS_PER_CARRIER]
        if not new:
            self.feedback_message = f"watching {self.p.room} for carriers not seen before ({len(room)} known)"
            return Status.RUNNING
        for carrier_id in new:
            taken[carrier_id] = taken.get(carrier_id, 0) + 1
        self.write("ids", [*ids, *(i for i in room if i not in ids)])
        self.write("reason", "new carrier seen: " + ", ".join(new))
        self.feedback_message = f"{self.p.room}: new carrier seen: {', '.join(new)}"
        return Status.SUCCESS
