"""A carrier's :class:`~godhs_bt.planning.inspection.CarrierCloud` (M_C, M_C* and its box) from what
the world or the robot knows of it.

The pose planner takes a carrier as one CarrierCloud, wherever it came from:

* :func:`carrier_cloud`: from the world's :class:`~godhs_bt.capabilities.SceneGeometry` (the
  carrier's surfaces sampled every 1 cm, the door or drawer where it is now; see
  :mod:`godhs_bt.sim.geometry` for why not captures), the stand-in for the robot's own map;
* :func:`mapped_cloud`: from the robot's fused captures of it and the box estimated from them
  (:func:`~godhs_bt.mapping.carrier_box.estimate_box`);
* :func:`opened_cloud`: a cloud captured with its carrier shut, as the carrier stands opened.

With ``swept``, the room its door or drawer needs to open joins the footprint, where the base must
not stand, but not the points: a door half open does not hide the inside once it is open.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from godhs_bt.mapping.carrier_box import HINGES, opened_points, opening_sweep
from godhs_bt.mapping.floor import MAP_RESOLUTION_M
from godhs_bt.planning.features import FootprintGrid, checked_cloud
from godhs_bt.planning.inspection import CarrierCloud

if TYPE_CHECKING:
    from godhs_bt.capabilities import SceneGeometry
    from godhs_bt.catalogue import CarrierBox


def carrier_cloud(
    geometry: SceneGeometry, carrier: str, spacing_m: float = 0.01, swept: bool = False
) -> CarrierCloud:
    """The CarrierCloud of ``carrier`` from ``geometry``: its surfaces (M_C), their footprint (M_C*)
    and its box, the adapter from the world's CarrierSurface to the planner's CarrierCloud."""
    surface = geometry.carrier_surface(carrier, spacing_m, swept=swept)
    points = checked_cloud(surface.points)
    # The sweep widens M_C* only (where the base must not stand), not M_C: a door half open
    # does not hide the inside from a camera once it is open.
    occupied = points if surface.sweep is None else np.concatenate([points, surface.sweep])
    source = f"the {surface.model}'s model surfaces every {spacing_m:g} m"
    footprint = FootprintGrid.from_points(occupied, MAP_RESOLUTION_M)
    return CarrierCloud(carrier, points, footprint, surface.box, source, surface.sweep)


def mapped_cloud(
    carrier: str,
    model: str,
    points: NDArray[np.float64],
    box: CarrierBox,
    swept: bool,
    opened_position: float | None = None,
    hinges: tuple[float, ...] = HINGES,
) -> CarrierCloud:
    """The CarrierCloud of a carrier the robot mapped: ``points`` its fused captures (checked), ``box``
    estimated from them. With ``opened_position`` (the door or drawer as far open as the world's
    joint says, after OpenCarrier), the closed front's points leave the cloud and the door or
    drawer where it stands joins it (both leaves of a double door, each on its own corner; a
    single door on the corners of ``hinges``,
    :func:`~godhs_bt.mapping.carrier_box.door_hinge`)."""
    sweep = opening_sweep(box) if swept else None
    if opened_position is not None and box.opening:
        # The cloud was captured closed: its front (the door or the drawer's face, a handle on it)
        # no longer hides the inside, and the door or drawer stands before it now, where the IK,
        # the CH poses and the camera must reckon with it.
        points = opened_points(points, box, opened_position, hinges)
    occupied = points if sweep is None else np.concatenate([points, sweep])
    footprint = FootprintGrid.from_points(occupied, MAP_RESOLUTION_M)
    source = f"the {model}'s fused camera captures ({len(points)} points)"
    if opened_position is not None and box.leaves == 1:
        source += (
            ", its door where a capture shows it hang"
            if len(hinges) == 1
            else ", its door drawn on both front corners (no capture told its hinge)"
        )
    return CarrierCloud(carrier, points, footprint, box, source, sweep)


def opened_cloud(cloud: CarrierCloud, position: float) -> CarrierCloud:
    """``cloud``, captured with its carrier shut, as the carrier stands opened to ``position``
    (:func:`~godhs_bt.mapping.carrier_box.opened_points`): the door where it is (a double door's
    two leaves), no sweep."""
    assert cloud.box is not None, "only a cloud with a box opens"
    points = opened_points(cloud.points, cloud.box, position)
    footprint = FootprintGrid.from_points(points, cloud.footprint.resolution_m)
    return CarrierCloud(cloud.carrier, points, footprint, cloud.box, f"{cloud.source}, opened", None)


__all__ = ["carrier_cloud", "mapped_cloud", "opened_cloud"]
