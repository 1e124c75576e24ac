"""Line-aware safe YAML loading."""

from __future__ import annotations

import pytest

from godhs_bt import yaml_lines


def test_lines_of_mappings_keys_and_items() -> None:
    data = yaml_lines.load("a: 1\nb:\n  - x\n  - {c: 2}\n")
    assert data == {"a": 1, "b": ["x", {"c": 2}]}
    assert data.line == 1 and data.line_of("b") == 2
    assert data["b"].line_of(1) == 4 and data["b"][1].line == 4


@pytest.mark.parametrize(
    ("text", "line", "words"),
    [
        ("a: 1\na: 2\n", 2, ["duplicate key 'a'", "line 1"]),
        ("a: [1,\n", 2, ["invalid YAML"]),
        ("a: !!python/object/apply:os.system [echo hi]\n", 1, ["invalid YAML", "constructor"]),
        ("? [1, 2]\n: x\n", 1, ["plain value"]),
        ("[" * 300 + "]" * 300, 1, ["nested"]),
    ],
)
def test_errors_carry_lines(text: str, line: int, words: list[str]) -> None:
    with pytest.raises(yaml_lines.YamlError) as info:
        yaml_lines.load(text)
    assert info.value.line == line, info.value.problem
    for word in words:
        assert word in info.value.problem


def test_alias_bombs_are_refused() -> None:
    text = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n"
    for i in range(1, 9):
        prev = f"*a{i - 1}"
        text += f"a{i}: &a{i} [{', '.join([prev] * 10)}]\n"
    with pytest.raises(yaml_lines.YamlError, match="more than"):
        yaml_lines.load(text)


def test_merge_keys_and_empty_documents() -> None:
    assert yaml_lines.load("") is None
    data = yaml_lines.load("base: &b {x: 1}\nother:\n  <<: *b\n  y: 2\n")
    assert data["other"] == {"x": 1, "y": 2}
