"""Fuzzing the spec loader with random YAML-able structures, whole and in the slots of a valid
skeleton: only a SpecError may come out (the check and the strategies: spec_fuzzing)."""

from __future__ import annotations

from typing import Any

from hypothesis import given
from hypothesis import strategies as st

from godhs_bt.bt.spec import dispose, loads_spec

from .spec_fuzzing import (
    DEMO_TEXT,
    KINDS,
    LABEL,
    REGISTRY,
    SLOTS,
    VALID_BODIES,
    dump,
    flows,
    fuzz_settings,
    load,
    skeleton,
    values,
    yamlable,
)


def test_the_skeleton_and_every_valid_body_load() -> None:
    assert set(VALID_BODIES) == set(KINDS), "a node kind or type ID is missing from VALID_BODIES"
    for kind, body in VALID_BODIES.items():
        spec = loads_spec(dump(skeleton({kind: body}, world=False)), label=LABEL, registry=REGISTRY)
        dispose(spec.build())
    dispose(loads_spec(DEMO_TEXT, label=LABEL, registry=REGISTRY).build())


@fuzz_settings("test_random_structures")
@given(document=yamlable, flow=flows)
def test_random_structures(document: Any, flow: bool | None) -> None:
    load("test_random_structures", dump(document, flow))


@fuzz_settings("test_random_structures_in_skeleton")
@given(slot=st.sampled_from(sorted(SLOTS)), value=values, flow=flows)
def test_random_structures_in_skeleton(slot: str, value: Any, flow: bool | None) -> None:
    load("test_random_structures_in_skeleton", dump(SLOTS[slot](value), flow))
