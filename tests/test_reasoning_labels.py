"""The one label normaliser: surface forms, names of things and matching to a vocabulary."""

from __future__ import annotations

import pytest

from godhs_bt.reasoning.labels import clean_label, clean_labels, normalise, resolve, singular
from godhs_bt.reasoning.prior import shipped


@pytest.mark.parametrize(
    ("label", "expected"),
    [
        ("  Coffee-Tables ", "coffee_table"),
        ("CounterTop", "counter_top"),
        ("TVStand", "tv_stand"),
        ("SoapBottle", "soap_bottle"),
        ("alarm clock", "alarm_clock"),
        ("Shelves", "shelf"),
        ("table_2", "table_2"),
        ("kitchen cabinets 3", "kitchen_cabinet_3"),
        ("remote__control", "remote_control"),
        ('book"; drop', "book_drop"),
        ("", ""),
    ],
)
def test_clean_label(label: str, expected: str) -> None:
    assert clean_label(label) == expected


@pytest.mark.parametrize(
    ("label", "kind", "expected"),
    [
        ("Refrigerators", "carrier", "fridge"),
        ("couch", "carrier", "sofa"),
        ("countertop", "carrier", "counter"),
        ("CounterTop", "carrier", "counter"),
        ("ShelvingUnit", "carrier", "shelf"),
        ("ArmChair", "carrier", "sofa_chair"),
        ("table_2", "carrier", "table"),
        ("closet", "carrier", "wardrobe"),
        ("closet", "room", "storage_room"),
        ("home_office", "room", "office"),
        ("Master Bedroom", "room", "bedroom"),
        ("childs_room", "room", "kids_room"),
        ("television_room", "room", "living_room"),
        ("kitchen_2", "room", "kitchen"),
        ("CellPhone", "object", "phone"),
        ("keys", "object", "keys"),
        ("key", "object", "keys"),
        ("Oranges", "object", "orange"),
        ("HousePlant", "object", "plant"),
    ],
)
def test_normalise(label: str, kind: str, expected: str) -> None:
    assert normalise(label, kind) == expected  # type: ignore[arg-type]


VOCABULARY = frozenset({"counter", "shelf", "stove", "sink", "table", "coffee_table", "cabinet", "restroom"})


@pytest.mark.parametrize(
    ("label", "expected"),
    [
        ("counter_stove", "counter"),
        ("counter_sink", "counter"),
        ("pantry_shelf", "shelf"),
        ("laundry_shelf", "shelf"),
        ("hall_cabinet", "cabinet"),
        ("kitchen_coffee_table", "coffee_table"),
        ("dining_table_1", "table"),
        ("bookshelf_2", "shelf"),
        ("Stoves", "stove"),
        ("zorblax", None),
        ("guest", None),
    ],
)
def test_resolve_compound_carriers(label: str, expected: str | None) -> None:
    assert resolve(label, VOCABULARY, "carrier") == expected


def test_resolve_rooms() -> None:
    assert resolve("guest_restroom", VOCABULARY, "room") == "restroom"
    assert resolve("wc", VOCABULARY, "room") == "restroom"


def test_the_shipped_vocabulary_knows_the_scene_names() -> None:
    knowledge = shipped()
    for label, name in [
        ("counter_stove", "counter"),
        ("pantry_shelf", "shelf"),
        ("bottom_cabinet", "bottom_cabinet"),
        ("top_cabinet", "top_cabinet"),
        ("countertop", "counter"),
        ("carpet", "carpet"),
        ("kitchen_cabinet_2", "kitchen_cabinet"),
        ("nightstand", "side_table"),
        ("refrigerator", "fridge"),
    ]:
        assert knowledge.resolve(label, "carrier") == name, label
    for label, name in [
        ("guest_restroom", "restroom"),
        ("laundry", "laundry_room"),
        ("master_bedroom", "bedroom"),
    ]:
        assert knowledge.resolve(label, "room") == name, label
    assert knowledge.resolve("flux capacitor", "object") is None


@pytest.mark.parametrize(("word", "expected"), [("keys", "keys"), ("glasses", "glasses"), ("boxes", "box")])
def test_singular(word: str, expected: str) -> None:
    assert singular(word) == expected


def test_clean_labels_drops_duplicates_and_non_objects() -> None:
    assert clean_labels(["Fridge", "fridges", "wall", "Coffee Table"]) == ("fridge", "coffee_table")
