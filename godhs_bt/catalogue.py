"""What a scene may contain: room types, carrier models with their features, and item types.

A carrier is furniture that can hold things; its features are where an item can be:
``top`` (what one reaches from above, also the open interior of a bathtub or a
sink, as the GODHS prompt says), ``bottom`` (the floor under it), ``sides`` (the
floor along its sides) and ``inside`` (behind a door or in a drawer, or between
the levels of a shelf). The scene loader checks a scene against this
catalogue; the models that build the bodies in pybullet use the same entries.

Sizes are defaults in metres, (length along the model's x axis, width along its
y axis, height); the front of a model faces its +x axis. Item sizes are the
size of the primitive that stands for the item (a sphere's diameter, a box's
edges, a cylinder's diameter and height).

:class:`CarrierBox` is the box of one carrier as its model builds it (its walls, boards and
opening), in the world: what the scene's ground truth, the pose planner and the map's box
estimates all describe a carrier with.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from godhs_bt.errors import CatalogueError

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import NDArray

ROOM_TYPES = (
    "corridor",
    "hall",
    "living_room",
    "kitchen",
    "dining_room",
    "bedroom",
    "study",
    "office",
    "bathroom",
    "restroom",
    "laundry_room",
    "storage_room",
    "garage",
    "kids_room",
)


@dataclass(frozen=True)
class CarrierModel:
    """A kind of furniture.

    Attributes:
        name: the model's name in scene files.
        features: the features items can be on or in.
        size_m: default (length, width, height) [m].
        opening: what closes its front (one of :data:`OPENINGS`): "door" (one door hinged at a
            front corner), "double_door" (two doors, each half the width, hinged at the two front
            corners), "drawer" (a drawer in the front) or "" (open).
        built_as: the catalogue model whose body it is built with; empty for the catalogue's own
            (a scene's declared models borrow one, see :func:`declared_model`).
    """

    name: str
    features: tuple[str, ...]
    size_m: tuple[float, float, float]
    opening: str = ""
    built_as: str = ""

    @property
    def body(self) -> str:
        """The name of the model whose body this model has (its own for the catalogue's)."""
        return self.built_as or self.name


# The openings a carrier model may have; "" is an open model (no door, no drawer).
OPENINGS = ("door", "double_door", "drawer", "")
# How many hinged leaves close the front of each opening with doors. A leaf sweeps a quarter disc
# as wide as itself before the front: a single 1.2 m leaf sweeps 1.2 m out, further than DARKO can
# stand and still look in, so wide carriers have two leaves, as real counters and wardrobes do.
_DOOR_LEAVES = {"door": 1, "double_door": 2}


def door_leaves(opening: str) -> int:
    """How many hinged leaves an opening has: 1 for a door, 2 for a double door, 0 otherwise."""
    return _DOOR_LEAVES.get(opening, 0)


_MODELS = (
    CarrierModel("table", ("top", "bottom"), (1.2, 0.8, 0.75)),
    CarrierModel("coffee_table", ("top", "bottom"), (1.0, 0.6, 0.45)),
    CarrierModel("counter", ("top", "inside", "sides"), (0.6, 1.2, 0.9), "double_door"),
    CarrierModel("kitchen_cabinet", ("top", "inside", "sides"), (0.6, 0.8, 0.9), "door"),
    CarrierModel("fridge", ("top", "inside", "sides"), (0.7, 0.7, 1.8), "door"),
    CarrierModel("shelf", ("top", "inside", "sides"), (0.35, 0.8, 1.8)),
    CarrierModel("wardrobe", ("top", "inside"), (0.6, 1.2, 2.0), "double_door"),
    CarrierModel("bed", ("top", "bottom", "sides"), (2.0, 1.6, 0.5)),
    CarrierModel("sofa", ("top", "bottom", "sides"), (0.9, 2.0, 0.85)),
    CarrierModel("desk", ("top", "bottom"), (0.7, 1.4, 0.75)),
    CarrierModel("nightstand", ("top", "inside"), (0.4, 0.45, 0.55), "drawer"),
    CarrierModel("tv_stand", ("top", "inside"), (0.45, 1.6, 0.5)),
    CarrierModel("bathtub", ("top", "sides"), (0.75, 1.7, 0.55)),
    CarrierModel("sink", ("top",), (0.5, 0.6, 0.85)),
    CarrierModel("toilet", ("top", "sides"), (0.7, 0.4, 0.8)),
    CarrierModel("chair", ("top", "bottom"), (0.5, 0.5, 0.9)),
    CarrierModel("dresser", ("top", "inside"), (0.5, 1.0, 0.9), "drawer"),
)

MODELS: dict[str, CarrierModel] = {model.name: model for model in _MODELS}


def declared_model(
    name: str, features: tuple[str, ...], size_m: tuple[float, float, float], opening: str
) -> CarrierModel:
    """A carrier model a scene declares, built with the body of the catalogue model it is most like.

    A model with a door, a double door or a drawer is a cabinet of its own size either way (the
    body follows the opening: a kitchen cabinet's, a counter's, a dresser's); an open model with an
    inside is built as a shelf (boards about 0.4 m apart, open at the front), any other open model
    as a table (a top on four legs, free underneath).
    """
    if opening:
        built_as = {"door": "kitchen_cabinet", "double_door": "counter"}.get(opening, "dresser")
    else:
        built_as = "shelf" if "inside" in features else "table"
    return CarrierModel(name, features, size_m, opening, built_as)


# The category of an item type that names no group (a scene's own, declared without one): nothing
# to go by for a reasoner, which the queries then leave out.
UNGROUPED = "other"
# The groups item types belong to, so that a reader (and a test) can see what the catalogue covers.
ITEM_CATEGORIES = (
    "food",
    "packaged_food",
    "kitchenware",
    "tools",
    "toiletries",
    "clothes",
    "electronics",
    "toys",
    "stationery",
    "household",
    UNGROUPED,
)
# The shapes an item's primitive can have, with how many sizes [m] each takes.
ITEM_SHAPES = {"sphere": 1, "box": 3, "cylinder": 2}


@dataclass(frozen=True)
class ItemType:
    """A kind of item and the primitive that stands for it.

    Attributes:
        name: the item's label in scene files and segmentation.
        shape: "sphere", "box" or "cylinder".
        size_m: sphere (diameter,), box (x, y, z), cylinder (diameter, height) [m].
        rgba: its colour.
        category: its group (one of ITEM_CATEGORIES; UNGROUPED for a scene's own that names none).
        like: names of things it is kept like, as a scene declares them (``like: [stuffed_toy]``),
            for a reasoner that knows the name no better; empty for the catalogue's.
    """

    name: str
    shape: str
    size_m: tuple[float, ...]
    rgba: tuple[float, float, float, float]
    category: str
    like: tuple[str, ...] = ()


def _group(
    category: str, *items: tuple[str, str, tuple[float, ...], tuple[float, float, float, float]]
) -> list[ItemType]:
    return [ItemType(name, shape, size, rgba, category) for name, shape, size, rgba in items]


# Names follow the data sets the offline prior is derived from (Housekeep's object names, AI2-THOR's
# object types) wherever they name the thing, so that the prior has evidence of its own for it; the
# others take proxies in godhs_bt.reasoning.prior_tables (ITEM_PROXIES, THOR_PROXIES).
_ITEMS = (
    *_group(
        "food",
        ("orange", "sphere", (0.075,), (1.0, 0.55, 0.0, 1.0)),
        ("apple", "sphere", (0.075,), (0.8, 0.1, 0.1, 1.0)),
        ("banana", "box", (0.18, 0.04, 0.04), (0.95, 0.85, 0.2, 1.0)),
        ("milk", "box", (0.07, 0.07, 0.2), (0.95, 0.95, 0.95, 1.0)),
        ("egg_carton", "box", (0.3, 0.1, 0.07), (0.85, 0.75, 0.6, 1.0)),
        ("cheese", "box", (0.12, 0.08, 0.05), (1.0, 0.85, 0.3, 1.0)),
        ("butter", "box", (0.12, 0.06, 0.04), (1.0, 0.95, 0.6, 1.0)),
        ("tomato", "sphere", (0.065,), (0.85, 0.1, 0.05, 1.0)),
        ("bread", "box", (0.25, 0.12, 0.1), (0.8, 0.6, 0.3, 1.0)),
        ("egg", "sphere", (0.05,), (0.95, 0.9, 0.8, 1.0)),
        ("lettuce", "sphere", (0.15,), (0.45, 0.75, 0.3, 1.0)),
        ("potato", "sphere", (0.07,), (0.7, 0.55, 0.35, 1.0)),
        ("lemon", "sphere", (0.06,), (1.0, 0.95, 0.2, 1.0)),
        ("pear", "sphere", (0.07,), (0.7, 0.8, 0.3, 1.0)),
        ("strawberry", "sphere", (0.03,), (0.9, 0.1, 0.15, 1.0)),
    ),
    *_group(
        "packaged_food",
        ("cereal", "box", (0.2, 0.07, 0.3), (0.9, 0.7, 0.2, 1.0)),
        ("cracker_box", "box", (0.16, 0.06, 0.21), (0.85, 0.2, 0.15, 1.0)),
        ("sugar_box", "box", (0.09, 0.04, 0.18), (0.95, 0.95, 0.8, 1.0)),
        ("pudding_box", "box", (0.09, 0.04, 0.12), (0.6, 0.35, 0.2, 1.0)),
        ("gelatin_box", "box", (0.08, 0.03, 0.07), (0.9, 0.2, 0.3, 1.0)),
        ("cake_mix", "box", (0.12, 0.05, 0.18), (0.95, 0.6, 0.7, 1.0)),
        ("tomato_soup_can", "cylinder", (0.07, 0.1), (0.8, 0.15, 0.1, 1.0)),
        ("master_chef_can", "cylinder", (0.1, 0.14), (0.2, 0.3, 0.7, 1.0)),
        ("potted_meat_can", "box", (0.1, 0.05, 0.08), (0.3, 0.4, 0.8, 1.0)),
        ("candy_bar", "box", (0.13, 0.04, 0.015), (0.5, 0.25, 0.1, 1.0)),
        ("chocolate_box", "box", (0.2, 0.15, 0.04), (0.45, 0.2, 0.1, 1.0)),
        ("sparkling_water", "cylinder", (0.08, 0.3), (0.6, 0.85, 0.95, 1.0)),
        ("mustard_bottle", "cylinder", (0.06, 0.19), (0.95, 0.8, 0.1, 1.0)),
        ("jar", "cylinder", (0.08, 0.12), (0.8, 0.5, 0.3, 1.0)),
        ("wine_bottle", "cylinder", (0.08, 0.3), (0.35, 0.05, 0.15, 1.0)),
        ("coffee_pod", "cylinder", (0.04, 0.03), (0.6, 0.45, 0.3, 1.0)),
    ),
    *_group(
        "kitchenware",
        ("bottle", "cylinder", (0.07, 0.25), (0.2, 0.5, 0.3, 1.0)),
        ("cup", "cylinder", (0.08, 0.1), (0.9, 0.9, 0.85, 1.0)),
        ("mug", "cylinder", (0.09, 0.1), (0.3, 0.4, 0.7, 1.0)),
        ("bowl", "cylinder", (0.16, 0.07), (0.9, 0.9, 0.9, 1.0)),
        ("plate", "cylinder", (0.24, 0.02), (0.95, 0.95, 0.95, 1.0)),
        ("pot", "cylinder", (0.22, 0.15), (0.4, 0.4, 0.45, 1.0)),
        ("knife", "box", (0.22, 0.03, 0.015), (0.7, 0.7, 0.75, 1.0)),
        ("fork", "box", (0.19, 0.025, 0.01), (0.75, 0.75, 0.8, 1.0)),
        ("spoon", "box", (0.18, 0.035, 0.01), (0.75, 0.75, 0.8, 1.0)),
        ("spatula", "box", (0.3, 0.07, 0.01), (0.15, 0.15, 0.15, 1.0)),
        ("pan", "cylinder", (0.26, 0.05), (0.2, 0.2, 0.22, 1.0)),
        ("teapot", "cylinder", (0.18, 0.15), (0.85, 0.85, 0.8, 1.0)),
        ("chopping_board", "box", (0.35, 0.25, 0.02), (0.75, 0.6, 0.4, 1.0)),
        ("salt_shaker", "cylinder", (0.04, 0.09), (0.95, 0.95, 0.95, 1.0)),
        ("water_bottle", "cylinder", (0.07, 0.24), (0.2, 0.6, 0.8, 1.0)),
        ("lunch_box", "box", (0.22, 0.16, 0.08), (0.3, 0.7, 0.4, 1.0)),
    ),
    *_group(
        "tools",
        ("hammer", "box", (0.3, 0.1, 0.03), (0.5, 0.3, 0.15, 1.0)),
        ("scissors", "box", (0.2, 0.08, 0.015), (0.8, 0.1, 0.1, 1.0)),
        ("flashlight", "cylinder", (0.04, 0.2), (0.15, 0.15, 0.15, 1.0)),
        ("power_drill", "box", (0.25, 0.08, 0.22), (0.9, 0.6, 0.1, 1.0)),
        ("adjustable_wrench", "box", (0.25, 0.06, 0.015), (0.65, 0.65, 0.7, 1.0)),
        ("flat_screwdriver", "box", (0.2, 0.03, 0.03), (0.9, 0.3, 0.1, 1.0)),
        ("phillips_screwdriver", "box", (0.2, 0.03, 0.03), (0.1, 0.3, 0.9, 1.0)),
        ("measuring_tape", "box", (0.08, 0.04, 0.08), (1.0, 0.8, 0.0, 1.0)),
        ("duct_tape", "cylinder", (0.1, 0.05), (0.6, 0.6, 0.6, 1.0)),
        ("clamp", "box", (0.15, 0.05, 0.1), (0.2, 0.4, 0.8, 1.0)),
        ("padlock", "box", (0.05, 0.025, 0.08), (0.8, 0.7, 0.3, 1.0)),
        ("light_bulb", "sphere", (0.06,), (1.0, 1.0, 0.85, 1.0)),
        ("battery", "cylinder", (0.015, 0.05), (0.3, 0.3, 0.3, 1.0)),
        ("plunger", "cylinder", (0.12, 0.45), (0.6, 0.1, 0.1, 1.0)),
        ("scrub_brush", "box", (0.2, 0.07, 0.05), (0.3, 0.6, 0.3, 1.0)),
        ("watering_can", "cylinder", (0.15, 0.25), (0.2, 0.6, 0.4, 1.0)),
    ),
    *_group(
        "toiletries",
        ("towel", "box", (0.3, 0.2, 0.06), (0.3, 0.7, 0.8, 1.0)),
        ("soap", "box", (0.09, 0.06, 0.03), (0.95, 0.8, 0.9, 1.0)),
        ("toothbrush", "box", (0.19, 0.02, 0.02), (0.2, 0.7, 0.9, 1.0)),
        ("toilet_paper", "cylinder", (0.11, 0.1), (1.0, 1.0, 1.0, 1.0)),
        ("shampoo", "cylinder", (0.06, 0.2), (0.6, 0.3, 0.7, 1.0)),
        ("hairdryer", "box", (0.22, 0.08, 0.2), (0.2, 0.2, 0.2, 1.0)),
        ("medicine", "box", (0.1, 0.05, 0.03), (0.95, 0.95, 0.95, 1.0)),
        ("electric_toothbrush", "cylinder", (0.03, 0.22), (0.95, 0.95, 0.95, 1.0)),
        ("hair_conditioner", "cylinder", (0.06, 0.2), (0.9, 0.6, 0.8, 1.0)),
        ("lipstick", "cylinder", (0.02, 0.08), (0.8, 0.05, 0.2, 1.0)),
        ("mascara", "cylinder", (0.015, 0.12), (0.1, 0.1, 0.1, 1.0)),
        ("face_moisturizer", "cylinder", (0.06, 0.06), (0.95, 0.9, 0.85, 1.0)),
        ("hair_straightener", "box", (0.3, 0.04, 0.03), (0.3, 0.1, 0.3, 1.0)),
        ("sponge", "box", (0.1, 0.07, 0.03), (1.0, 0.9, 0.3, 1.0)),
        ("washcloth", "box", (0.2, 0.2, 0.02), (0.8, 0.9, 1.0, 1.0)),
        ("soap_dispenser", "cylinder", (0.07, 0.18), (0.9, 0.95, 0.9, 1.0)),
        ("soap_bottle", "cylinder", (0.07, 0.2), (0.4, 0.8, 0.6, 1.0)),
        ("tissue_box", "box", (0.24, 0.12, 0.09), (0.7, 0.85, 0.95, 1.0)),
        ("hand_towel", "box", (0.3, 0.15, 0.04), (0.9, 0.85, 0.7, 1.0)),
        ("toothpaste", "box", (0.19, 0.04, 0.03), (0.9, 0.9, 1.0, 1.0)),
        ("razor", "box", (0.15, 0.04, 0.02), (0.2, 0.4, 0.7, 1.0)),
        ("comb", "box", (0.18, 0.04, 0.005), (0.1, 0.1, 0.1, 1.0)),
        ("deodorant", "cylinder", (0.05, 0.15), (0.3, 0.5, 0.9, 1.0)),
    ),
    *_group(
        "clothes",
        ("shoe", "box", (0.28, 0.1, 0.1), (0.3, 0.2, 0.1, 1.0)),
        ("shirt", "box", (0.35, 0.3, 0.04), (0.3, 0.5, 0.8, 1.0)),
        ("hat", "box", (0.3, 0.3, 0.12), (0.6, 0.5, 0.3, 1.0)),
        ("glove", "box", (0.22, 0.1, 0.03), (0.4, 0.3, 0.25, 1.0)),
        ("boot", "box", (0.3, 0.1, 0.3), (0.35, 0.2, 0.1, 1.0)),
        ("handbag", "box", (0.3, 0.12, 0.22), (0.6, 0.15, 0.2, 1.0)),
        ("backpack", "box", (0.3, 0.18, 0.42), (0.2, 0.3, 0.5, 1.0)),
        ("helmet", "sphere", (0.25,), (0.9, 0.9, 0.2, 1.0)),
        ("sock", "box", (0.2, 0.08, 0.02), (0.9, 0.9, 0.9, 1.0)),
        ("jacket", "box", (0.45, 0.35, 0.06), (0.2, 0.25, 0.2, 1.0)),
        ("trousers", "box", (0.4, 0.3, 0.05), (0.2, 0.2, 0.4, 1.0)),
        ("scarf", "box", (0.3, 0.15, 0.03), (0.7, 0.2, 0.2, 1.0)),
        ("dress", "box", (0.4, 0.3, 0.04), (0.8, 0.3, 0.6, 1.0)),
        ("sweater", "box", (0.35, 0.3, 0.06), (0.5, 0.6, 0.4, 1.0)),
        ("belt", "box", (0.15, 0.12, 0.04), (0.3, 0.15, 0.05, 1.0)),
    ),
    *_group(
        "electronics",
        ("laptop", "box", (0.33, 0.23, 0.02), (0.25, 0.25, 0.27, 1.0)),
        ("remote_control", "box", (0.18, 0.05, 0.02), (0.1, 0.1, 0.1, 1.0)),
        ("phone", "box", (0.15, 0.07, 0.01), (0.05, 0.05, 0.05, 1.0)),
        ("tablet", "box", (0.25, 0.17, 0.01), (0.15, 0.15, 0.17, 1.0)),
        ("keyboard", "box", (0.44, 0.13, 0.03), (0.2, 0.2, 0.2, 1.0)),
        ("mouse", "box", (0.11, 0.06, 0.04), (0.3, 0.3, 0.3, 1.0)),
        ("headphones", "box", (0.18, 0.16, 0.08), (0.1, 0.1, 0.12, 1.0)),
        ("camera", "box", (0.13, 0.08, 0.09), (0.15, 0.15, 0.15, 1.0)),
        ("portable_speaker", "cylinder", (0.08, 0.18), (0.2, 0.2, 0.6, 1.0)),
        ("router", "box", (0.22, 0.15, 0.04), (0.9, 0.9, 0.9, 1.0)),
        ("hard_drive", "box", (0.12, 0.08, 0.02), (0.25, 0.25, 0.3, 1.0)),
        ("usb_drive", "box", (0.05, 0.02, 0.01), (0.6, 0.1, 0.1, 1.0)),
        ("game_console", "box", (0.24, 0.1, 0.02), (0.8, 0.2, 0.2, 1.0)),
        ("video_game", "box", (0.17, 0.1, 0.015), (0.1, 0.3, 0.6, 1.0)),
        ("desk_lamp", "cylinder", (0.15, 0.4), (0.9, 0.9, 0.7, 1.0)),
        ("watch", "box", (0.04, 0.04, 0.01), (0.7, 0.6, 0.3, 1.0)),
        ("toaster", "box", (0.28, 0.16, 0.19), (0.75, 0.75, 0.78, 1.0)),
        ("coffee_machine", "box", (0.25, 0.2, 0.35), (0.15, 0.15, 0.15, 1.0)),
        ("kettle", "cylinder", (0.18, 0.22), (0.8, 0.8, 0.82, 1.0)),
        ("electronic_cable", "box", (0.12, 0.12, 0.03), (0.05, 0.05, 0.05, 1.0)),
    ),
    *_group(
        "toys",
        ("toy", "box", (0.12, 0.12, 0.12), (0.9, 0.2, 0.5, 1.0)),
        ("stuffed_toy", "box", (0.25, 0.2, 0.3), (0.7, 0.5, 0.3, 1.0)),
        ("action_figure", "box", (0.05, 0.04, 0.15), (0.2, 0.5, 0.9, 1.0)),
        ("board_game", "box", (0.4, 0.27, 0.07), (0.9, 0.4, 0.1, 1.0)),
        ("card_game", "box", (0.1, 0.07, 0.03), (0.8, 0.1, 0.1, 1.0)),
        ("rubiks_cube", "box", (0.057, 0.057, 0.057), (0.1, 0.7, 0.2, 1.0)),
        ("lego_duplo", "box", (0.2, 0.15, 0.1), (0.95, 0.8, 0.1, 1.0)),
        ("toy_vehicle", "box", (0.15, 0.07, 0.06), (0.9, 0.1, 0.1, 1.0)),
        ("toy_airplane", "box", (0.2, 0.2, 0.06), (0.3, 0.6, 0.9, 1.0)),
        ("toy_animal", "box", (0.12, 0.05, 0.08), (0.6, 0.4, 0.2, 1.0)),
        ("jenga", "box", (0.08, 0.08, 0.27), (0.85, 0.7, 0.45, 1.0)),
        ("puzzle_game", "box", (0.3, 0.2, 0.05), (0.4, 0.2, 0.6, 1.0)),
        ("toy_instrument", "box", (0.3, 0.12, 0.05), (0.9, 0.3, 0.6, 1.0)),
        ("tennis_ball", "sphere", (0.067,), (0.8, 0.95, 0.2, 1.0)),
        ("baseball", "sphere", (0.074,), (0.95, 0.95, 0.9, 1.0)),
        ("toy_basketball", "sphere", (0.15,), (0.9, 0.45, 0.1, 1.0)),
        ("crayon", "box", (0.1, 0.01, 0.01), (0.2, 0.2, 0.9, 1.0)),
    ),
    *_group(
        "stationery",
        ("book", "box", (0.22, 0.15, 0.03), (0.2, 0.3, 0.6, 1.0)),
        ("pen", "cylinder", (0.012, 0.14), (0.1, 0.2, 0.8, 1.0)),
        ("notebook", "box", (0.21, 0.15, 0.015), (0.8, 0.4, 0.1, 1.0)),
        ("pencil", "cylinder", (0.008, 0.18), (0.95, 0.8, 0.1, 1.0)),
        ("folder", "box", (0.31, 0.24, 0.02), (0.2, 0.5, 0.3, 1.0)),
        ("newspaper", "box", (0.3, 0.22, 0.02), (0.85, 0.85, 0.8, 1.0)),
    ),
    *_group(
        "household",
        ("pillow", "box", (0.5, 0.35, 0.12), (0.9, 0.9, 0.95, 1.0)),
        ("blanket", "box", (0.5, 0.4, 0.08), (0.5, 0.2, 0.3, 1.0)),
        ("keys", "box", (0.08, 0.04, 0.015), (0.8, 0.7, 0.2, 1.0)),
        ("wallet", "box", (0.11, 0.09, 0.02), (0.35, 0.2, 0.1, 1.0)),
        ("glasses", "box", (0.14, 0.05, 0.04), (0.1, 0.1, 0.1, 1.0)),
        ("plant", "cylinder", (0.15, 0.3), (0.2, 0.6, 0.2, 1.0)),
        ("vase", "cylinder", (0.12, 0.25), (0.7, 0.5, 0.7, 1.0)),
        ("candle", "cylinder", (0.07, 0.1), (0.95, 0.9, 0.75, 1.0)),
        ("clock", "box", (0.2, 0.06, 0.2), (0.6, 0.5, 0.4, 1.0)),
        ("box", "box", (0.3, 0.25, 0.2), (0.7, 0.55, 0.35, 1.0)),
        ("basket", "cylinder", (0.3, 0.2), (0.7, 0.6, 0.4, 1.0)),
        ("bag", "box", (0.35, 0.15, 0.3), (0.5, 0.3, 0.2, 1.0)),
        ("umbrella", "cylinder", (0.06, 0.8), (0.1, 0.1, 0.3, 1.0)),
        ("spray_bottle", "cylinder", (0.08, 0.25), (0.2, 0.6, 0.9, 1.0)),
        ("picture_frame", "box", (0.2, 0.03, 0.25), (0.55, 0.4, 0.25, 1.0)),
        ("credit_card", "box", (0.086, 0.054, 0.002), (0.2, 0.4, 0.7, 1.0)),
    ),
)

ITEMS: dict[str, ItemType] = {item.name: item for item in _ITEMS}


@dataclass(frozen=True)
class CarrierBox:
    """A carrier's box and what is inside it, in the carrier's frame (origin at its footprint
    centre on the floor, +x its front), as the scene's carrier models build them.

    Attributes:
        center_xy: the footprint centre in the world [m].
        yaw_rad: the carrier's heading (its +x axis) [rad].
        size_m: (length along x, width along y, height) [m].
        opening: ``door`` (one leaf hinged at a front corner), ``double_door`` (two leaves, hinged
            at the two front corners), ``drawer`` (pulls out of the front) or empty.
        panel_m: the thickness of its walls and boards [m].
        levels_m: a shelf's board tops, lowest first, the last the top board [m]; empty if none.
        drawer_travel_m: how far an open drawer is pulled out of the front [m].
    """

    center_xy: tuple[float, float]
    yaw_rad: float
    size_m: tuple[float, float, float]
    opening: str = ""
    panel_m: float = 0.02
    levels_m: tuple[float, ...] = ()
    drawer_travel_m: float = 0.0

    def __post_init__(self) -> None:
        if self.opening not in OPENINGS:
            raise CatalogueError(f"unknown carrier opening '{self.opening}'", choices=OPENINGS)
        if len(self.size_m) != 3 or not all(math.isfinite(v) and v > 0 for v in self.size_m):
            raise CatalogueError(f"a carrier's size must be three positive lengths, got {self.size_m}")
        if not (0 <= self.panel_m < min(self.size_m) / 2):
            raise CatalogueError(
                f"a carrier's panel must be thinner than half its smallest side, got {self.panel_m} m"
            )
        if list(self.levels_m) != sorted(self.levels_m) or any(
            not (0 <= z <= self.size_m[2]) for z in self.levels_m
        ):
            raise CatalogueError(
                f"shelf levels must rise from 0 to the height {self.size_m[2]} m, got {self.levels_m}"
            )

    @property
    def leaves(self) -> int:
        """How many hinged leaves close its front (0 for a drawer or an open carrier)."""
        return door_leaves(self.opening)

    def to_world(self, local: NDArray[np.float64]) -> NDArray[np.float64]:
        """Points of the carrier's frame (N x 3) in the world."""
        import numpy as np

        cos, sin = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        rotation = np.array([[cos, -sin, 0.0], [sin, cos, 0.0], [0.0, 0.0, 1.0]])
        return np.asarray(local) @ rotation.T + np.array([*self.center_xy, 0.0])

    def carcass(self, spacing_m: float) -> NDArray[np.float64]:
        """Points ``spacing_m`` apart on the closed faces of a carrier with a door or a drawer (its
        back, its sides and its top: all but the front it opens at, and the floor it stands on),
        N x 3 in the world [m]; empty for open furniture.

        The camera sees into such a carrier only through its front, whatever its cloud shows: a
        cloud fused from captures has no points on the faces no capture saw (a bathroom cabinet's
        side beside the bathtub), and the planner would look in through them.
        """
        import numpy as np

        if not self.opening:
            return np.zeros((0, 3))
        lx, ly, h = self.size_m[0] / 2, self.size_m[1] / 2, self.size_m[2]
        step = max(float(spacing_m), 0.002)

        def grid(
            a: tuple[float, float], b: tuple[float, float]
        ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
            u, v = np.meshgrid(np.arange(a[0], a[1] + 1e-9, step), np.arange(b[0], b[1] + 1e-9, step))
            return u.ravel(), v.ravel()

        y, z = grid((-ly, ly), (0.0, h))
        back = np.column_stack([np.full(y.size, -lx), y, z])
        x, z = grid((-lx, lx), (0.0, h))
        sides = [np.column_stack([x, np.full(x.size, side * ly), z]) for side in (1.0, -1.0)]
        x, y = grid((-lx, lx), (-ly, ly))
        top = np.column_stack([x, y, np.full(x.size, h)])
        return self.to_world(np.concatenate([back, *sides, top]))

    def interiors(self) -> list[tuple[NDArray[np.float64], NDArray[np.float64]]]:
        """The inside volumes as (low, high) corners in the carrier's frame [m].

        Raises:
            CatalogueError: the carrier has neither an opening nor shelf levels.
        """
        import numpy as np

        half_x, half_y, height = self.size_m[0] / 2, self.size_m[1] / 2, self.size_m[2]
        t = self.panel_m
        if len(self.levels_m) >= 2:
            return [
                (np.array([-half_x + t, -half_y + t, low]), np.array([half_x, half_y - t, high - t]))
                for low, high in zip(self.levels_m[:-1], self.levels_m[1:], strict=True)
                if high - t > low
            ]
        if self.leaves:
            return [(np.array([-half_x + t, -half_y + t, t]), np.array([half_x - t, half_y - t, height - t]))]
        if self.opening == "drawer":
            travel = self.drawer_travel_m
            return [
                (
                    np.array([-half_x + t + travel, -half_y + 2 * t, 2 * t]),
                    np.array([half_x - t + travel, half_y - 2 * t, height - 2 * t]),
                )
            ]
        raise CatalogueError(
            "this carrier has no inside: give it an opening ('door', 'double_door' or 'drawer') or "
            "shelf levels"
        )
