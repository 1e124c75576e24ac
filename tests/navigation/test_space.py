"""Where the robot fits (godhs_bt.navigation.space): what the base and the folded arm keep off."""

from __future__ import annotations

import numpy as np
import pytest

from godhs_bt.caches import Caches
from godhs_bt.capabilities import FloorMap
from godhs_bt.mapping.floor import cell_centres
from godhs_bt.navigation.space import drive_obstacles, drive_space
from godhs_bt.planning.clouds import carrier_cloud
from godhs_bt.sim.world import DarkoWorld


def test_the_map_s_cells_on_a_carrier_s_faces_are_the_carrier_s_for_the_folded_arm(
    world: DarkoWorld, caches: Caches
) -> None:
    # The floor map rounds the flat's bathroom cabinet (front to +x, its back at x = 3.05 on the
    # wall) out by a cell where its cloud's footprint does not, and knows no height there. Those
    # cells are the cabinet's, which the folded arm passes over, not something tall; behind its
    # back face they are the wall's.
    from scipy import ndimage

    cloud = carrier_cloud(world, "bathroom_cabinet")
    r = 0.05
    offset = (40, -100)  # cells: x from 2 m, y from -5 m
    probe = FloorMap(np.zeros((60, 50), dtype=bool), np.ones((60, 50), dtype=bool), offset, r)
    centres = cell_centres(probe)
    carrier = cloud.footprint.covers(centres.reshape(-1, 2)).reshape(60, 50)
    occupied = ndimage.binary_dilation(carrier)
    floor = FloorMap(occupied, ~occupied, offset, r)
    _, tall = drive_obstacles(floor, cloud, caches.robot_model().reach.overhang)

    ring = occupied & ~carrier
    assert cloud.box is not None and cloud.box.yaw_rad == pytest.approx(0.0)
    back = centres[..., 0] < cloud.box.center_xy[0] - cloud.box.size_m[0] / 2
    assert (ring & ~back).any() and (ring & back).any()
    assert not tall[ring & ~back].any()
    assert tall[ring & back].all()


def test_the_structuring_elements_and_spectra_are_the_caches_and_give_the_same_space(
    world: DarkoWorld, caches: Caches
) -> None:
    # The route planners dilate the same masks by the same boxes over and over: the second time
    # from the caches, to the same cells, and caches of their own give them too.
    floor, cloud = world.floor_map(0.05), carrier_cloud(world, "shoe_shelf")
    first = drive_space(floor, 0.3, cloud, caches=caches)
    kernels, spectra = len(caches.kernels), caches.spectra.hits
    again = drive_space(floor, 0.3, cloud, caches=caches)
    assert len(caches.kernels) == kernels and caches.spectra.hits > spectra
    assert np.array_equal(first, again)
    assert np.array_equal(first, drive_space(floor, 0.3, cloud, caches=Caches()))
