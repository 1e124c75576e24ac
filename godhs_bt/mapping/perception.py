"""SemSeg, the perception adapter: a camera capture in, detections out.

The GODHS robot finds carriers and items with a semantic segmentation network on its wrist camera.
In simulation the segmentation mask holds the world's body IDs, which a real network never sees;
this adapter is the only code that reads the world's ground truth (through
:meth:`godhs_bt.capabilities.Camera.class_of`), and it reports what a network would: a class label
per segment (a carrier's model such as ``fridge``, an item's type such as ``orange``; never a
carrier's ID), its pixel count, its 3D points in the world frame and their box. Everything
downstream (carrier instances, room typing, the search) works from these detections only, so the
same tree runs on a real robot whose detector produces them.

A real network errs, so the adapter can too, seeded so that a run is repeatable: ``miss_rate`` drops
a segment, ``label_noise`` names it as another class of ``vocabulary``, and segments below
``min_pixels`` are not reported (a network's confidence fades on small segments). Building parts
(walls, the floor), the robot itself and unnamed obstacles are never detections.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from godhs_bt.errors import GodhsError
from godhs_bt.sensing import CameraImages

# Classes a segmentation network reports that are no object to search on or for.
NOT_OBJECTS = frozenset({"wall", "floor", "darko", "nothing", "obstacle"})


class PerceptionError(GodhsError):
    """A perception setting out of range, or a capture the adapter cannot read."""


@dataclass(frozen=True)
class Detection:
    """One segment of one capture, as a semantic segmentation network reports it.

    Attributes:
        label: the class (a carrier model or an item type of the catalogue).
        pixels: how many pixels of the capture show it.
        points: its pixels' surface points in the world frame, N x 3 [m] (pixels at the far
            plane give none, so N may be below ``pixels``).
        box_min: the points' lower corner (x, y, z) [m].
        box_max: the points' upper corner (x, y, z) [m].
        sim_time_s: when the capture was taken [s].
    """

    label: str
    pixels: int
    points: np.ndarray
    box_min: np.ndarray
    box_max: np.ndarray
    sim_time_s: float

    @property
    def center(self) -> np.ndarray:
        """The box's centre (x, y, z) [m]."""
        return np.asarray((self.box_min + self.box_max) / 2.0)


@dataclass(frozen=True)
class SemSegConfig:
    """How fallible the simulated network is.

    Attributes:
        miss_rate: the share of segments not reported, 0 to 1.
        label_noise: the share of reported segments named as another class of the vocabulary, 0 to 1.
        min_pixels: segments with fewer pixels are not reported.
        seed: seeds the misses and the noise.
    """

    miss_rate: float = 0.0
    label_noise: float = 0.0
    min_pixels: int = 50
    seed: int = 0

    def __post_init__(self) -> None:
        for name in ("miss_rate", "label_noise"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise PerceptionError(f"SemSeg {name} must be between 0 and 1, got {value}")
        if self.min_pixels < 1:
            raise PerceptionError(f"SemSeg min_pixels must be at least 1, got {self.min_pixels}")


class SemSeg:
    """Turns captures into detections (see the module docstring).

    Args:
        class_of: the world's class of a segment ID (:meth:`godhs_bt.capabilities.Camera.class_of`).
        config: misses, label noise, minimum pixel count and seed.
        vocabulary: the classes a noisy label is drawn from (default: the catalogue's carrier models
            and item types).
    """

    def __init__(
        self,
        class_of: Callable[[int], str],
        config: SemSegConfig | None = None,
        vocabulary: Sequence[str] | None = None,
    ) -> None:
        self.class_of = class_of
        self.config = config or SemSegConfig()
        if vocabulary is None:
            from godhs_bt.catalogue import ITEMS, MODELS

            vocabulary = [*MODELS, *ITEMS]
        self.vocabulary = tuple(sorted(set(vocabulary)))
        self._rng = np.random.default_rng(self.config.seed)
        self.missed = 0
        self.relabelled = 0

    def detect(self, images: CameraImages, max_depth_m: float | None = None) -> list[Detection]:
        """The detections of one capture, largest segment first.

        Args:
            images: the capture.
            max_depth_m: ignore surfaces farther than this [m] (a network's range), None for all.

        Raises:
            PerceptionError: the segmentation and depth images differ in size.
        """
        if images.segmentation.shape != images.depth_m.shape:
            raise PerceptionError(
                f"a capture's segmentation is {images.segmentation.shape} and its depth "
                f"{images.depth_m.shape}: they must be the same size"
            )
        ids, counts = np.unique(images.segmentation[images.segmentation >= 0], return_counts=True)
        cloud = images.point_cloud(max_depth_m=max_depth_m)
        order = np.argsort(cloud.labels, kind="stable")
        sorted_ids = cloud.labels[order]
        # Each segment's points are a run of the sorted points: their boxes in one reduction
        # each, not two small ones per segment (a capture holds some tens of segments).
        points_by_id = cloud.points[order]
        starts = np.flatnonzero(np.diff(sorted_ids, prepend=sorted_ids[:1] - 1))
        ends = np.append(starts[1:], len(sorted_ids))
        lows = np.minimum.reduceat(points_by_id, starts) if len(starts) else np.zeros((0, 3))
        highs = np.maximum.reduceat(points_by_id, starts) if len(starts) else np.zeros((0, 3))
        run_of = {int(sorted_ids[start]): run for run, start in enumerate(starts)}
        detections = []
        for segment, pixels in sorted(zip(ids.tolist(), counts.tolist(), strict=True), key=lambda s: -s[1]):
            label = self.class_of(int(segment))
            if label in NOT_OBJECTS or pixels < self.config.min_pixels:
                continue
            # One draw per segment for each error, in a fixed order, so a seed repeats a run.
            missed = self._rng.random() < self.config.miss_rate
            noisy = self._rng.random() < self.config.label_noise
            if missed:
                self.missed += 1
                continue
            if noisy and len(self.vocabulary) > 1:
                others = [c for c in self.vocabulary if c != label]
                label = others[int(self._rng.integers(len(others)))]
                self.relabelled += 1
            run = run_of.get(int(segment))
            if run is None:
                continue  # no pixel of it within the depth range
            detections.append(
                Detection(
                    label=label,
                    pixels=int(pixels),
                    points=points_by_id[starts[run] : ends[run]].copy(),
                    box_min=lows[run],
                    box_max=highs[run],
                    sim_time_s=images.sim_time_s,
                )
            )
        return detections
