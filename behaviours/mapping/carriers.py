"""The carrier list from the robot's own captures: DetectCarriers and ListCarriers.

``DetectCarriers`` runs SemSeg on a capture and folds its detections into the carrier list
(:class:`~godhs_bt.mapping.instances.CarrierMap`) and the item sightings
(:class:`~godhs_bt.mapping.instances.ItemMap`), by :class:`godhs_bt.mapping.fusion.Perception`.
``ListCarriers`` writes and logs the list as plain data (:func:`godhs_bt.mapping.records.carrier_records`),
for the search and for a person.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.capabilities import Camera
from godhs_bt.events import Map
from godhs_bt.mapping.records import carrier_records
from godhs_bt.params import Key

from .common import CARRIERS, ITEMS, SEMSEG, perception

if TYPE_CHECKING:
    from godhs_bt.mapping.fusion import Perception
    from godhs_bt.mapping.instances import CarrierMap
    from godhs_bt.sensing import CameraImages


class DetectCarriers(Behaviour):
    """SemSeg on the last capture, into the carrier list and the item sightings; SUCCESS at once.

    Carriers are told apart by where they stand, not by the world's IDs (see
    :class:`~godhs_bt.mapping.instances.CarrierMap`); SemSeg can be made fallible (``miss_rate``,
    ``label_noise``, ``min_pixels``, ``seed``). FAILURE before it starts when there is no capture.
    """

    type_id = "DetectCarriers"
    params = SEMSEG
    keys = (
        Key("images", "read", "the capture (CameraImages)", default="{images}", written_by="Capture"),
        CARRIERS,
        ITEMS,
    )
    requires = (Camera,)

    # One SemSeg for the episode, made when the node first starts: its seeded draws go on from
    # capture to capture.
    perception: Perception | None = None

    def initialise(self) -> None:
        if self.perception is None:
            self.perception = perception(
                self.capability(Camera), self.p, self.read("carriers", None), self.read("items", None)
            )

    def update(self) -> Status:
        assert self.perception is not None
        images: CameraImages = self.read("images")
        self.feedback_message = self.perception.see(images)
        self.write("carriers", self.perception.carriers)
        self.write("items", self.perception.items)
        return Status.SUCCESS


class ListCarriers(Behaviour):
    """The carrier list as plain data (ID, model, room, centre, size, footprint): SUCCESS at once.

    The search ranks these carriers (Algorithm 1, line 12); the list is written and logged, so a
    person reads in the episode log what the robot found. FAILURE before it starts when there is
    no carrier list.
    """

    type_id = "ListCarriers"
    keys = (
        Key(
            "carriers",
            "read",
            "the carrier list (CarrierMap)",
            default="{carrier_map}",
            written_by="DetectCarriers or Explore",
        ),
        Key(
            "carrier_list",
            "write",
            "the carriers: [{id, model, room, xy, size_m, footprint}]",
            default="{carrier_list}",
            log=True,
        ),
    )

    def update(self) -> Status:
        carriers: CarrierMap = self.read("carriers")
        records = carrier_records(carriers)
        self.write("carrier_list", records)
        self.events.emit(Map(node=self.name, carriers=records))
        shown = ", ".join(f"{r['id']} ({r['room'] or 'no room'})" for r in records[:6])
        self.feedback_message = f"{len(records)} carriers: {shown}" + (", ..." if len(records) > 6 else "")
        return Status.SUCCESS
