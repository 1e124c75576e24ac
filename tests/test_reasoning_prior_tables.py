"""The prior's own tables: the feature table covers the catalogue's models with the features the
planner knows, and the proxies stand in for catalogue items only."""

from __future__ import annotations

from godhs_bt.catalogue import ITEMS, MODELS, ROOM_TYPES
from godhs_bt.reasoning import prior_tables
from godhs_bt.vocabulary import FEATURES


def test_the_feature_table_has_a_row_for_each_model_and_only_known_features() -> None:
    assert set(prior_tables.FEATURES) == set(MODELS)
    for row in (*prior_tables.FEATURES.values(), prior_tables.GENERIC_FEATURES):
        assert set(row) <= set(FEATURES) and all(0 < value <= 1 for value in row.values())


def test_the_proxies_stand_in_for_catalogue_items() -> None:
    assert set(prior_tables.ITEM_PROXIES) <= set(ITEMS)
    assert set(prior_tables.THOR_PROXIES) <= set(ITEMS)
    assert all(prior_tables.ITEM_PROXIES.values()) and all(prior_tables.THOR_PROXIES.values())


def test_the_generic_orders_name_catalogue_rooms_and_models() -> None:
    assert set(prior_tables.GENERIC_ROOMS) <= set(ROOM_TYPES)
    assert set(prior_tables.BASE_ROOMS) <= set(ROOM_TYPES)
    assert {prior_tables.DESK, prior_tables.BATH} <= set(MODELS)
    assert set(prior_tables.GENERIC_CARRIERS) <= set(MODELS)
