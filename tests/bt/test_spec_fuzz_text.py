"""Fuzzing the spec loader with random text, alone and in spec skeletons: only a SpecError may
come out (the check and the strategies: spec_fuzzing)."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from .spec_fuzzing import LABEL, TEXT_TEMPLATES, fuzz_settings, load, text_strategy


@fuzz_settings("test_random_text")
@given(text=text_strategy, label=st.one_of(st.just(LABEL), st.text(min_size=1, max_size=30)))
def test_random_text(text: str, label: str) -> None:
    load("test_random_text", text, label)


@fuzz_settings("test_random_text_in_skeleton")
@given(template=st.sampled_from(TEXT_TEMPLATES), text=text_strategy)
def test_random_text_in_skeleton(template: str, text: str) -> None:
    load("test_random_text_in_skeleton", template.format(text))
