"""Parameter and key declarations: reference syntax, type checks and binding messages."""

from __future__ import annotations

import pytest

from godhs_bt.errors import ParameterError
from godhs_bt.params import Deferred, Key, Param, Ref, absolute_key, bind, parse_ref, walk_path


@pytest.mark.parametrize(
    ("value", "parsed"),
    [
        ("{rooms}", ("rooms", ())),
        ("{ rooms }", ("rooms", ())),
        ("{/robot/pose.x}", ("/robot/pose", ("x",))),
        ("{carrier.features.0}", ("carrier", ("features", "0"))),
        ({"rooms": None}, ("rooms", ())),
        ("rooms", None),
        ("{rooms} and more", None),
        ("{}", None),
        ("{1abc}", None),
        ({"rooms": 1}, None),
        ({"a": None, "b": None}, None),
        (3, None),
    ],
)
def test_parse_ref(value: object, parsed: object) -> None:
    assert parse_ref(value) == parsed


def test_absolute_key() -> None:
    assert absolute_key("x") == "/x"
    assert absolute_key("x", "/a/b") == "/a/b/x"
    assert absolute_key("/x", "/a") == "/x"


def test_walk_path_through_mappings_lists_and_attributes() -> None:
    value = {"a": [10, {"b": Ref("/k")}]}
    assert walk_path(value, ["a", "1", "b", "key"], "v") == "/k"
    with pytest.raises(ParameterError) as info:
        walk_path(value, ["z"], "v")
    assert "no entry 'z'" in str(info.value) and "a" in (info.value.choices or [])
    with pytest.raises(ParameterError, match="past the end"):
        walk_path(value, ["a", "5"], "v")


@pytest.mark.parametrize(
    ("param", "value", "problem"),
    [
        (Param("n", int, "d"), 3, None),
        (Param("n", int, "d"), True, "integer"),
        (Param("n", int, "d"), 2.5, "integer"),
        (Param("x", float, "d"), 2, None),
        (Param("x", float, "d", minimum=0.0), -1.0, ">= 0.0"),
        (Param("x", float, "d", maximum=1.0), 2.0, "<= 1.0"),
        (Param("s", str, "d"), 1, "string"),
        (Param("c", str, "d", choices=("a", "b")), "c", "one of 'a', 'b'"),
        (Param("any", None, "d"), object(), None),
    ],
)
def test_param_problem(param: Param, value: object, problem: str | None) -> None:
    found = param.problem(value)
    if problem is None:
        assert found is None
    else:
        assert found is not None and problem in found


PARAMS = (Param("place", str, "where"), Param("speed", float, "how fast", default=1.0))
KEYS = (Key("out", "write", "result", default="{result}"), Key("src", "read", "input"))


def test_bind_literals_refs_keys_and_defaults() -> None:
    bound = bind("T", PARAMS, KEYS, {"place": "{goal}", "src": "{/in}"})
    assert bound.refs == {"place": Ref("/goal")}
    assert bound.literals == {"speed": 1.0}
    assert bound.keys == {"out": "/result", "src": "/in"}


@pytest.mark.parametrize(
    ("values", "words"),
    [
        ({"src": "{a}"}, ["needs the parameter 'place'"]),
        ({"place": "x", "src": "{a}", "pace": 1}, ["no parameter 'pace'"]),
        ({"place": "x"}, ["needs the blackboard key 'src'"]),
        ({"place": "x", "src": "literal"}, ["must be a blackboard reference"]),
        ({"place": "x", "src": "{a.b}"}, ["whole entry"]),
        ({"place": 5, "src": "{a}"}, ["'place'", "string"]),
    ],
)
def test_bind_rejects_with_a_message(values: dict[str, object], words: list[str]) -> None:
    with pytest.raises(ParameterError) as info:
        bind("T", PARAMS, KEYS, values)
    for word in words:
        assert word in str(info.value)


def test_unknown_parameter_lists_the_valid_names() -> None:
    with pytest.raises(ParameterError) as info:
        bind("T", PARAMS, KEYS, {"place": "x", "src": "{a}", "pace": 1})
    assert info.value.choices == ["out", "place", "speed", "src"]


def test_deferred_values_pass_binding_but_not_for_literal_only_params() -> None:
    bound = bind("T", PARAMS, KEYS, {"place": Deferred("room"), "src": "{a}"})
    assert bound.literals["place"] == Deferred("room")
    literal_only = (Param("n", int, "d", ref_ok=False),)
    with pytest.raises(ParameterError, match="run time"):
        bind("T", literal_only, (), {"n": Deferred("room")})
    with pytest.raises(ParameterError, match="literal value"):
        bind("T", literal_only, (), {"n": "{k}"})


def test_walk_path_keeps_private_attributes_out_of_reach() -> None:
    with pytest.raises(ParameterError, match="no '__class__'"):
        walk_path("text", ["__class__"], "v")
    assert walk_path({"_k": 1}, ["_k"], "v") == 1  # mapping entries are data, not attributes
