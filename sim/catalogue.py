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
"""

from __future__ import annotations

from dataclasses import dataclass

FEATURES = ("top", "bottom", "sides", "inside")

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
        opening: "door" (a hinged door on the front), "drawer" (a drawer in the front) or "" (open).
    """

    name: str
    features: tuple[str, ...]
    size_m: tuple[float, float, float]
    opening: str = ""


_MODELS = (
    CarrierModel("table", ("top", "bottom"), (1.2, 0.8, 0.75)),
    CarrierModel("coffee_table", ("top", "bottom"), (1.0, 0.6, 0.45)),
    CarrierModel("counter", ("top", "inside", "sides"), (0.6, 1.2, 0.9), "door"),
    CarrierModel("kitchen_cabinet", ("top", "inside", "sides"), (0.6, 0.8, 0.9), "door"),
    CarrierModel("fridge", ("top", "inside", "sides"), (0.7, 0.7, 1.8), "door"),
    CarrierModel("shelf", ("top", "inside", "sides"), (0.35, 0.8, 1.8)),
    CarrierModel("wardrobe", ("top", "inside"), (0.6, 1.2, 2.0), "door"),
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


@dataclass(frozen=True)
class ItemType:
    """A kind of item and the primitive that stands for it.

    Attributes:
        name: the item's label in scene files and segmentation.
        shape: "sphere", "box" or "cylinder".
        size_m: sphere (diameter,), box (x, y, z), cylinder (diameter, height) [m].
        rgba: its colour.
    """

    name: str
    shape: str
    size_m: tuple[float, ...]
    rgba: tuple[float, float, float, float]


_ITEMS = (
    ItemType("orange", "sphere", (0.075,), (1.0, 0.55, 0.0, 1.0)),
    ItemType("apple", "sphere", (0.075,), (0.8, 0.1, 0.1, 1.0)),
    ItemType("banana", "box", (0.18, 0.04, 0.04), (0.95, 0.85, 0.2, 1.0)),
    ItemType("milk", "box", (0.07, 0.07, 0.2), (0.95, 0.95, 0.95, 1.0)),
    ItemType("egg_carton", "box", (0.3, 0.1, 0.07), (0.85, 0.75, 0.6, 1.0)),
    ItemType("bottle", "cylinder", (0.07, 0.25), (0.2, 0.5, 0.3, 1.0)),
    ItemType("cup", "cylinder", (0.08, 0.1), (0.9, 0.9, 0.85, 1.0)),
    ItemType("mug", "cylinder", (0.09, 0.1), (0.3, 0.4, 0.7, 1.0)),
    ItemType("bowl", "cylinder", (0.16, 0.07), (0.9, 0.9, 0.9, 1.0)),
    ItemType("plate", "cylinder", (0.24, 0.02), (0.95, 0.95, 0.95, 1.0)),
    ItemType("pot", "cylinder", (0.22, 0.15), (0.4, 0.4, 0.45, 1.0)),
    ItemType("knife", "box", (0.22, 0.03, 0.015), (0.7, 0.7, 0.75, 1.0)),
    ItemType("book", "box", (0.22, 0.15, 0.03), (0.2, 0.3, 0.6, 1.0)),
    ItemType("laptop", "box", (0.33, 0.23, 0.02), (0.25, 0.25, 0.27, 1.0)),
    ItemType("remote_control", "box", (0.18, 0.05, 0.02), (0.1, 0.1, 0.1, 1.0)),
    ItemType("pillow", "box", (0.5, 0.35, 0.12), (0.9, 0.9, 0.95, 1.0)),
    ItemType("blanket", "box", (0.5, 0.4, 0.08), (0.5, 0.2, 0.3, 1.0)),
    ItemType("shoe", "box", (0.28, 0.1, 0.1), (0.3, 0.2, 0.1, 1.0)),
    ItemType("shirt", "box", (0.35, 0.3, 0.04), (0.3, 0.5, 0.8, 1.0)),
    ItemType("towel", "box", (0.3, 0.2, 0.06), (0.3, 0.7, 0.8, 1.0)),
    ItemType("soap", "box", (0.09, 0.06, 0.03), (0.95, 0.8, 0.9, 1.0)),
    ItemType("toothbrush", "box", (0.19, 0.02, 0.02), (0.2, 0.7, 0.9, 1.0)),
    ItemType("toilet_paper", "cylinder", (0.11, 0.1), (1.0, 1.0, 1.0, 1.0)),
    ItemType("shampoo", "cylinder", (0.06, 0.2), (0.6, 0.3, 0.7, 1.0)),
    ItemType("phone", "box", (0.15, 0.07, 0.01), (0.05, 0.05, 0.05, 1.0)),
    ItemType("keys", "box", (0.08, 0.04, 0.015), (0.8, 0.7, 0.2, 1.0)),
    ItemType("wallet", "box", (0.11, 0.09, 0.02), (0.35, 0.2, 0.1, 1.0)),
    ItemType("glasses", "box", (0.14, 0.05, 0.04), (0.1, 0.1, 0.1, 1.0)),
    ItemType("pen", "cylinder", (0.012, 0.14), (0.1, 0.2, 0.8, 1.0)),
    ItemType("notebook", "box", (0.21, 0.15, 0.015), (0.8, 0.4, 0.1, 1.0)),
    ItemType("toy", "box", (0.12, 0.12, 0.12), (0.9, 0.2, 0.5, 1.0)),
    ItemType("plant", "cylinder", (0.15, 0.3), (0.2, 0.6, 0.2, 1.0)),
    ItemType("vase", "cylinder", (0.12, 0.25), (0.7, 0.5, 0.7, 1.0)),
    ItemType("candle", "cylinder", (0.07, 0.1), (0.95, 0.9, 0.75, 1.0)),
    ItemType("clock", "box", (0.2, 0.06, 0.2), (0.6, 0.5, 0.4, 1.0)),
    ItemType("box", "box", (0.3, 0.25, 0.2), (0.7, 0.55, 0.35, 1.0)),
    ItemType("basket", "cylinder", (0.3, 0.2), (0.7, 0.6, 0.4, 1.0)),
    ItemType("bag", "box", (0.35, 0.15, 0.3), (0.5, 0.3, 0.2, 1.0)),
    ItemType("umbrella", "cylinder", (0.06, 0.8), (0.1, 0.1, 0.3, 1.0)),
    ItemType("hairdryer", "box", (0.22, 0.08, 0.2), (0.2, 0.2, 0.2, 1.0)),
    ItemType("medicine", "box", (0.1, 0.05, 0.03), (0.95, 0.95, 0.95, 1.0)),
    ItemType("cheese", "box", (0.12, 0.08, 0.05), (1.0, 0.85, 0.3, 1.0)),
    ItemType("butter", "box", (0.12, 0.06, 0.04), (1.0, 0.95, 0.6, 1.0)),
    ItemType("tomato", "sphere", (0.065,), (0.85, 0.1, 0.05, 1.0)),
    ItemType("bread", "box", (0.25, 0.12, 0.1), (0.8, 0.6, 0.3, 1.0)),
    ItemType("spray_bottle", "cylinder", (0.08, 0.25), (0.2, 0.6, 0.9, 1.0)),
)

ITEMS: dict[str, ItemType] = {item.name: item for item in _ITEMS}
