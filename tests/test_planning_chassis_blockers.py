"""What keeps the base off the floor round a carrier: a CH stage with no pose names it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from godhs_bt.catalogue import CarrierBox
from godhs_bt.planning.chassis import ArmReach, FreeSpace
from godhs_bt.planning.chassis_blockers import OCCUPIED, point_names
from godhs_bt.planning.chassis_plan import determine_ch_poses
from godhs_bt.planning.errors import ChassisError
from godhs_bt.planning.features import FootprintGrid, box_cloud
from godhs_bt.planning.kinematics import Kinematics
from godhs_bt.planning.viewpoints import EEPose
from godhs_bt.robots.config import load_robot_config

CONFIG = load_robot_config()
RESOLUTION_M = 0.05


@pytest.fixture(scope="module")
def kinematics() -> Kinematics:
    return Kinematics(CONFIG)


@pytest.fixture(scope="module")
def reach(kinematics) -> ArmReach:
    return ArmReach.from_kinematics(kinematics)


def _room(size_m, blocked=()) -> FootprintGrid:
    """A room's free floor from (0, 0) to ``size_m``, less the boxes ((x0, y0), (x1, y1)) of ``blocked``."""
    shape = (round(size_m[0] / RESOLUTION_M), round(size_m[1] / RESOLUTION_M))
    grid = FootprintGrid(np.ones(shape, dtype=bool), (0.0, 0.0), RESOLUTION_M)
    centres = grid.center_of(np.argwhere(grid.cells)).reshape((*shape, 2))
    cells = grid.cells.copy()
    for (x0, y0), (x1, y1) in blocked:
        cells &= ~(
            (centres[..., 0] > x0) & (centres[..., 0] < x1) & (centres[..., 1] > y0) & (centres[..., 1] < y1)
        )
    return FootprintGrid(cells, (0.0, 0.0), RESOLUTION_M)


def _outline(low, high) -> np.ndarray:
    return np.array([low, (high[0], low[1]), high, (low[0], high[1])], dtype=float)


def test_a_counter_closed_in_by_its_neighbours_and_a_table_names_each(kinematics, reach) -> None:
    # A counter against the wall at y = 0, a cabinet and a fridge 5 cm either side, a table
    # 0.4 m before its front: the base has room nowhere round it.
    cloud = box_cloud((1.65, 0.05, 0.0), (2.45, 0.65, 0.9), spacing_m=0.02)
    counter = FootprintGrid.from_points(cloud, RESOLUTION_M)
    neighbours = {
        "cabinet_1": ((1.0, 0.05), (1.6, 0.65)),
        "fridge_1": ((2.5, 0.05), (3.2, 0.75)),
        "table_1": ((1.2, 1.05), (2.9, 1.85)),
    }
    free = FreeSpace(
        grid=_room((4.0, 3.0), [*neighbours.values(), ((1.65, 0.05), (2.45, 0.65))]),
        occupants={name: _outline(*box) for name, box in neighbours.items()},
    )
    box = CarrierBox((2.05, 0.35), math.pi / 2, (0.6, 0.8, 0.9), "door")
    pose = EEPose(2.05, 0.9, 1.2, 0.0, math.radians(-60), -math.pi / 2)
    with pytest.raises(ChassisError) as failed:
        determine_ch_poses([pose], counter, free, kinematics, reach, name="counter_1", box=box)
    message = str(failed.value)
    assert message.startswith("no free chassis pose around counter_1: all ")
    front = message.split("before its front the floor is taken by ", 1)[1].split(";")[0]
    assert "table_1" in front
    for name in neighbours:
        assert name in message
    assert "at its back by the wall at y = 0.00" in message
    assert failed.value.cause == "no_chassis_pose"


def test_free_poses_out_of_reach_say_how_far_and_what_takes_the_floor_near_enough(kinematics, reach) -> None:
    # A deep carrier (1 m) whose front faces a wall 0.3 m away: the base stands round its
    # other sides, out of the arm's reach of a view into its front.
    cloud = box_cloud((1.0, 0.0, 0.0), (2.0, 2.0, 0.9), spacing_m=0.02)
    carrier = FootprintGrid.from_points(cloud, RESOLUTION_M)
    free = FreeSpace(polygon=np.array([[-1.5, -1.5], [2.3, -1.5], [2.3, 3.5], [-1.5, 3.5]]))
    view = EEPose(2.2, 1.0, 0.5, 0.0, 0.0, math.pi)
    with pytest.raises(ChassisError) as failed:
        determine_ch_poses([view], carrier, free, kinematics, reach)
    message = str(failed.value)
    assert "free chassis poses round the carrier (" in message
    assert "are out of the arm's reach: the nearest needs the wrist " in message
    assert "on its +x side the floor is taken by the wall at x = 2.30" in message


def test_unnamed_floor_is_named_by_the_wall_before_it_or_where_it_lies() -> None:
    # A room of 3 x 3 m with a bed no one named in its middle.
    free = FreeSpace(grid=_room((3.0, 3.0), [((1.0, 1.0), (2.0, 2.6))]))
    behind_the_wall, under_the_bed, beside_the_cell = (-0.1, 1.5), (1.5, 1.8), (1.02, 1.5)
    names = point_names(np.array([behind_the_wall, under_the_bed, beside_the_cell]), free)
    assert names[0] == "the wall at x = 0.00"
    assert names[1] == OCCUPIED
    named = FreeSpace(grid=free.grid, occupants={"bed_1": _outline((1.0, 1.0), (2.0, 2.6))})
    assert point_names(np.array([under_the_bed, beside_the_cell]), named) == ["bed_1", "bed_1"]
