"""The check that ends a search: TargetVisible, an item of the target's type among a capture's detections.

The detections are the perception adapter's (:class:`~godhs_bt.mapping.perception.SemSeg`), so
only class labels are read, never the world's instance names.
"""

from __future__ import annotations

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.capabilities import Camera
from godhs_bt.params import Key, Param


class TargetVisible(Behaviour):
    """SUCCESS when an item of the target's type is among the capture's detections (SemSeg), else FAILURE.

    Writes what was found (``{found}``: the type, its pixels and position) on success; the
    detections are the perception adapter's, so only class labels are read, never the world's
    instance names.
    """

    type_id = "TargetVisible"
    params = (
        Param("target", str, "the item class searched for (a session grounds a phrase to one)"),
        Param("min_pixels", int, "the smallest segment that counts as seen", default=20, minimum=1),
    )
    keys = (
        Key("images", "read", "the capture (CameraImages)", default="{images}"),
        Key("found", "write", "what was found: {type, pixels, position}", default="{found}", log=True),
    )
    requires = (Camera,)

    def update(self) -> Status:
        from godhs_bt.mapping.perception import SemSeg, SemSegConfig

        seg = SemSeg(self.capability(Camera).class_of, SemSegConfig(min_pixels=self.p.min_pixels))
        detections = seg.detect(self.read("images"))
        for detection in detections:
            if detection.label == self.p.target:
                position = [round(float(v), 3) for v in detection.center]
                self.write("found", {"type": self.p.target, "pixels": detection.pixels, "position": position})
                self.feedback_message = f"{self.p.target} seen ({detection.pixels} px) at {position}"
                return Status.SUCCESS
        labels = sorted({d.label for d in detections})
        self.feedback_message = f"no {self.p.target}; seen: {', '.join(labels) or 'nothing'}"
        return Status.FAILURE


__all__ = ["TargetVisible"]
