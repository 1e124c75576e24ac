"""What the mapping behaviours share: their declarations, their SemSeg, and the status of a step.

Several of them take the same parameters (the grid's cell, SemSeg's fallibility) and the same
keys (the grid, M_S, the carrier list, the item sightings), declared here once so that a spec
names each the same way on every node. The mapping library's work is stepped once per tick and
reports a :class:`~godhs_bt.navigation.following.Progress`, which :data:`STATUS` turns into the
node's status.
"""

from __future__ import annotations

import dataclasses
from types import SimpleNamespace
from typing import TYPE_CHECKING, Any, ClassVar, Protocol, TypeVar

from godhs_bt.bt.behaviour import Status
from godhs_bt.capabilities import Camera
from godhs_bt.navigation.following import Progress
from godhs_bt.params import Key, Param

if TYPE_CHECKING:
    from godhs_bt.mapping.fusion import Perception
    from godhs_bt.mapping.instances import CarrierMap, ItemMap

STATUS = {
    Progress.RUNNING: Status.RUNNING,
    Progress.SUCCEEDED: Status.SUCCESS,
    Progress.FAILED: Status.FAILURE,
}

RESOLUTION = Param("resolution_m", float, "the grid's cell size [m]", default=0.05, minimum=0.01)
SEMSEG = (
    Param(
        "miss_rate", float, "SemSeg: the share of segments not reported", default=0.0, minimum=0, maximum=1
    ),
    Param(
        "label_noise", float, "SemSeg: the share named as another class", default=0.0, minimum=0, maximum=1
    ),
    Param("min_pixels", int, "SemSeg: smaller segments are not reported", default=50, minimum=1),
    Param("seed", int, "SemSeg: seeds the misses and the noise", default=0),
    Param(
        "max_depth_m",
        float,
        "SemSeg: surfaces farther than this are not detected [m]",
        default=6.0,
        minimum=0.2,
    ),
    Param(
        "merge_margin_m",
        float,
        "carriers of one model whose boxes come this close are one carrier [m]",
        default=0.02,
        minimum=0.0,
    ),
)
GRID = Key(
    "grid", "readwrite", "the occupancy grid (OccupancyGrid), replaced at every update", default="{grid}"
)
SCENE_MAP = Key("scene_map", "readwrite", "the scene map M_S (OccupancyGrid)", default="{scene_map}")
CARRIERS = Key("carriers", "readwrite", "the carrier list (CarrierMap)", default="{carrier_map}")
ITEMS = Key("items", "readwrite", "the item sightings (ItemMap)", default="{items_seen}")


class _Dataclass(Protocol):
    """Any dataclass (what dataclasses.fields takes), said without the type checker's private stubs."""

    __dataclass_fields__: ClassVar[dict[str, Any]]


Settings = TypeVar("Settings", bound=_Dataclass)


def settings(kind: type[Settings], params: SimpleNamespace) -> Settings:
    """The library's settings ``kind`` (a dataclass) from the node's parameters of the same names."""
    return kind(**{f.name: getattr(params, f.name) for f in dataclasses.fields(kind)})


def perception(
    camera: Camera, params: SimpleNamespace, carriers: CarrierMap | None, items: ItemMap | None
) -> Perception:
    """SemSeg as the node's ``SEMSEG`` parameters set it, extending ``carriers`` and ``items``."""
    from godhs_bt.mapping.fusion import Perception
    from godhs_bt.mapping.perception import SemSegConfig

    config = SemSegConfig(
        miss_rate=params.miss_rate,
        label_noise=params.label_noise,
        min_pixels=params.min_pixels,
        seed=params.seed,
    )
    return Perception(camera, config, params.max_depth_m, params.merge_margin_m, carriers, items)
