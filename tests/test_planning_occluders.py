"""The floor map's cells that hide a carrier from the camera (godhs_bt.planning.occluders)."""

from __future__ import annotations

import numpy as np

from godhs_bt.capabilities import FloorMap
from godhs_bt.catalogue import CarrierBox
from godhs_bt.mapping.carrier_box import opened_points
from godhs_bt.mapping.floor import cell_centres
from godhs_bt.planning.features import box_cloud
from godhs_bt.planning.inspection import CarrierCloud
from godhs_bt.planning.occluders import sight_columns


def test_the_map_cells_of_a_door_seen_closed_do_not_wall_off_the_opened_front() -> None:
    # A cabinet at (2, 2) facing +x, its door opened; the robot's captures saw its front and one
    # side, and its map, made with the door closed, has the front face occupied, and a wall 1 m
    # before it.
    box = CarrierBox((2.0, 2.0), 0.0, (0.6, 0.8, 0.9), opening="door")
    closed = box_cloud((1.7, 1.6, 0.0), (2.3, 2.4, 0.9), 0.02, ("+x", "-y"))
    cloud = CarrierCloud.from_points("cabinet", opened_points(closed, box, 1.5, hinges=(-1.0,)), box=box)
    shape, r = (80, 80), 0.05
    floor = FloorMap(np.zeros(shape, dtype=bool), np.ones(shape, dtype=bool), (0, 0), r)
    centres = cell_centres(floor)
    x, y = centres[..., 0], centres[..., 1]
    front = (np.abs(x - 2.325) < 0.03) & (np.abs(y - 2.0) < 0.4)  # the closed door's cells
    wall = (np.abs(x - 3.325) < 0.03) & (np.abs(y - 2.0) < 0.4)
    floor.occupied[front | wall] = True
    low, side, _ = sight_columns(floor, cloud, cloud.points, 1.5)
    columns = low + side / 2
    assert len(columns) == int(wall.sum())
    assert (np.abs(columns[:, 0] - 3.325) < 0.03).all()
