"""Fuzzing the spec loader with YAML's edge cases (anchors, tags, nesting, duplicates, long
values), the documents the fuzzing found bugs with, and, last of the fuzz files, the check
that the examples run add up (the check and the strategies: spec_fuzzing)."""

from __future__ import annotations

import tempfile
import uuid
from pathlib import Path

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from godhs_bt.bt.spec import loads_spec
from godhs_bt.errors import SpecError

from .spec_fuzzing import EXAMPLES, LABEL, MIN_TOTAL, REGISTRY, RUNS, TEXT_TEMPLATES, fuzz_settings, load

# What a tag must never do: some snippets below would create MARKER if anything constructed them.
MARKER = Path(tempfile.gettempdir()) / f"godhs-fuzz-{uuid.uuid4().hex}.marker"


def _laughs(levels: int, width: int, inner: str = "lol") -> str:
    lines = [f"l0: &l0 {inner}"]
    for level in range(1, levels + 1):
        lines.append(f"l{level}: &l{level} [" + ", ".join([f"*l{level - 1}"] * width) + "]")
    return "\n".join(lines)


def _nested(kind: str, depth: int) -> str:
    if kind == "flow_list":
        return "[" * depth + "]" * depth
    if kind == "open_list":
        return "[" * depth
    if kind == "flow_map":
        return "{a: " * depth + "b" + "}" * depth
    if kind == "dash":
        return "- " * depth + "x"
    if kind == "block_map":
        return "".join(" " * i + "a:\n" for i in range(depth))
    if kind == "block_list":
        return "".join("  " * i + "-\n" for i in range(depth))
    if kind == "inverters":
        return "trees: {main: {root: " + "{inverter: {child: " * depth + "Success" + "}}" * depth + "}}"
    if kind == "sequences":
        opening = "{sequence: {memory: true, children: ["
        return "trees: {main: {root: " + opening * depth + "Success" + "]}}" * depth + "}}"
    if kind == "subtrees":
        trees = [f"t{i}: {{root: {{subtree: {{ref: t{i + 1}}}}}}}" for i in range(depth)]
        return "main: t0\ntrees: {" + ", ".join([*trees, f"t{depth}: {{root: Success}}"]) + "}"
    if kind == "value":
        return (
            "trees: {main: {root: {SetBlackboard: {key: '{k}', value: " + "[" * depth + "]" * depth + "}}}}"
        )
    raise AssertionError(kind)


NESTINGS = [
    "flow_list",
    "open_list",
    "flow_map",
    "dash",
    "block_map",
    "block_list",
    "inverters",
    "sequences",
    "subtrees",
    "value",
]

TAGGED = [
    '!!python/object/apply:os.system ["echo"]',
    f"!!python/object/apply:builtins.exec [\"open('{MARKER}', 'w').close()\"]",
    f"!!python/object/new:builtins.exec [\"open('{MARKER}', 'w').close()\"]",
    f"!!python/object/apply:pathlib.Path.touch [!!python/object/apply:pathlib.Path ['{MARKER}']]",
    "!!python/name:os.system",
    "!!python/module:os",
    "!!python/tuple [1, 2]",
    "!!python/object:collections.OrderedDict {}",
    "!!binary aGVsbG8=",
    "!!binary ==not base64",
    "!!set {a, b}",
    "!!omap [{a: 1}, {b: 2}]",
    "!!pairs [{a: 1}, {a: 2}]",
    "!!timestamp 2001-12-14",
    "!!timestamp 2001-02-29",
    "!!int abc",
    "!!int ''",
    "!!float x",
    "!!bool maybe",
    "!!null [1]",
    "!!str {a: 1}",
    "!!map [1, 2]",
    "!!seq {a: 1}",
    "!!map abc",
    "!!seq abc",
    "!custom value",
    "!<tag:example.com,2000:x> 1",
    "!<!> x",
    "{<<: [1, 2]}",
    "{<<: {a: 1}, b: 2}",
    "{? [a]: 1}",
    "{? {a: 1}: 1}",
]

DUPLICATES = [
    "trees: {main: {root: Success}, main: {root: Failure}}",
    "trees: {main: {root: Success, root: Failure}}",
    "version: 1\nversion: 1\ntrees: {main: {root: Success}}",
    "blackboard: {1: a, 0x1: b}\ntrees: {main: {root: Success}}",
    "blackboard: {true: a, yes: b}\ntrees: {main: {root: Success}}",
    "blackboard: {1: a, 1.0: b}\ntrees: {main: {root: Success}}",
    "trees: {main: {root: {sequence: {memory: true, memory: false, children: [Success]}}}}",
    "trees: {main: {root: {Log: {message: a, message: b}}}}",
    "blackboard: {.nan: a, .nan: b}\ntrees: {main: {root: Success}}",
    "a: &a {x: 1}\nb: {<<: *a, x: 2}\ntrees: {main: {root: Success}}",
]

LONG = [
    "trees: {{main: {{root: {{Log: {{message: '{}'}}}}}}}}",
    "trees: {{main: {{root: {{Success: {{name: '{}'}}}}}}}}",
    "trees: {{main: {{root: '{}'}}}}",
    "trees: {{'{}': {{root: Success}}}}",
    "blackboard: {{'{}': 1}}\ntrees: {{main: {{root: Success}}}}",
    "description: '{}'\ntrees: {{main: {{root: Success}}}}",
    "{}: 1",
    "trees: {{main: {{root: {{subtree: {{ref: '{}'}}}}}}}}",
]

edge_cases = st.one_of(
    st.builds(_laughs, st.integers(1, 9), st.integers(1, 10), st.sampled_from(["lol", "x" * 1000, "{a: 1}"])),
    st.builds(
        lambda laughs, use: (
            laughs + "\ntrees: {main: {root: {SetBlackboard: {key: '{k}', value: *l" + str(use) + "}}}}"
        ),
        st.builds(_laughs, st.just(4), st.integers(1, 10)),
        st.integers(0, 4),
    ),
    # Up to 400 levels: past the YAML limit (200) and, through subtrees, the node limit (100). Deeper
    # documents are in test_bad_documents_give_clear_spec_errors (PyYAML takes ~1.5 s on 5000 '[').
    st.builds(_nested, st.sampled_from(NESTINGS), st.integers(1, 400)),
    st.builds(
        lambda template, tagged: template.format(tagged),
        st.sampled_from(TEXT_TEMPLATES),
        st.sampled_from(TAGGED),
    ),
    st.sampled_from(DUPLICATES),
    st.builds(
        lambda template, size, char: template.format(char * size),
        st.sampled_from(LONG),
        st.sampled_from([1, 1023, 1025, 10_000, 200_000]),
        st.sampled_from(["x", "é", "\U0001f600", "\u2028"]),
    ),
    st.builds(
        lambda text: "trees: {main: {root: {Log: {message: " + yaml.safe_dump(text).strip() + "}}}}",
        st.text(alphabet=st.characters(exclude_categories=("Cs",)), max_size=100),
    ),
)


@pytest.mark.parametrize("tagged", TAGGED)
def test_no_tag_runs_code(tagged: str) -> None:
    text = "blackboard:\n  entry: " + tagged + "\ntrees: {main: {root: Success}}"
    if "python/" in tagged:
        with pytest.raises(SpecError, match="could not determine a constructor"):
            loads_spec(text, label=LABEL, registry=REGISTRY)
    else:
        load("test_no_tag_runs_code", text)
    assert not MARKER.exists(), "a YAML tag ran code"


@fuzz_settings("test_yaml_edge_cases")
@given(text=edge_cases)
def test_yaml_edge_cases(text: str) -> None:
    load("test_yaml_edge_cases", text)
    assert not MARKER.exists(), "a YAML tag ran code"


# ---------------------------------------------------------------------------------------------
# Edge cases that must fail in a particular way (the bugs the fuzzing found stay fixed)
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("main: [a]\ntrees: {main: {root: Success}}", "'main' must name one of the trees, got a list"),
        ("main: {a: 1}\ntrees: {main: {root: Success}}", "'main' must name one of the trees, got a mapping"),
        ("x: " + "1" * 5000, "is too large (more than 1000 digits)"),
        ("x: -0x" + "f" * 900, "is too large (more than 1000 digits)"),
        ("x: 2020-13-45", "'2020-13-45' is not a valid date or time"),
        ("x: 2001-12-14 21:59:43 +99:00", "is not a valid date or time"),
        ("x: !!int abc", "'abc' is not an integer"),
        ("x: !!int ''", "'' is not an integer"),
        ("x: !!float _", "'_' is not a number"),
        ("x: !!bool maybe", "'maybe' is not true or false"),
        ("x: !!timestamp nope", "'nope' is not a valid date or time"),
        ("x: !!map abc", "the tag !!map needs a mapping, found a plain value"),
        ("x: !!seq {a: 1}", "the tag !!seq needs a sequence, found a mapping"),
        ("x: !!int [1]", "the tag !!int needs a plain value, found a sequence"),
        ("a: &a [*a]", "nested more than 200 levels deep"),
        ("trees: {main: {root: Success, root: Failure}}", "duplicate key 'root' (first on line 1)"),
        (
            "trees:\n  main:\n    root: Success\n  main:\n    root: Failure",
            "fuzz.yaml:4: duplicate key 'main'",
        ),
        ("[" * 5000, "nested too deeply"),
        ("- " * 5000 + "x", "nested"),
        (_nested("block_list", 5000), "nested"),
        (_nested("flow_map", 5000), "nested"),
        (_nested("sequences", 5000), "nested"),
        (_laughs(9, 10), "expands to more than"),
        ('x: !!python/object/apply:os.system ["echo"]', "could not determine a constructor"),
        (
            "trees: {main: {root: {subtree: {ref: t, params: {r: [1]}}}}, "
            "t: {params: [r], root: {Log: {message: '{r." + "1" * 5000 + "}'}}}}",
            "is past the end (length 1)",
        ),
        ("trees: {main: {root: {Log: {self: 1}}}}", "Log has no parameter 'self'"),
        (
            "trees: {main: {root: {timeout: {seconds: .nan, child: Success}}}}",
            "'seconds' must be a number >= 0",
        ),
        ("trees: {main: {root: {Wait: {seconds: .nan}}}}", "parameter 'seconds' must be a number, got nan"),
        (
            "trees: {main: {root: {timeout: {seconds: " + "9" * 400 + ", child: Success}}}}",
            "'seconds' must be at most 1.79769e+308 (or .inf)",
        ),
        (
            "trees: {main: {root: {SearchPlace: {place: a, target: b, duration_s: " + "9" * 400 + "}}}}",
            "parameter 'duration_s' must be a number of at most 1.79769e+308 in size (or .inf)",
        ),
        (
            "trees: {main: {root: {subtree: {ref: main}}}}",
            "subtrees include each other in a loop: main -> main",
        ),
        (_nested("inverters", 99), "nested more than 200 levels deep"),
        (_nested("subtrees", 150), "nodes are nested more than 100 deep"),
    ],
    ids=lambda value: value[:40],
)
def test_bad_documents_give_clear_spec_errors(text: str, message: str) -> None:
    with pytest.raises(SpecError) as caught:
        loads_spec(text, label=LABEL, registry=REGISTRY)
    assert message in str(caught.value)
    if caught.value.location is not None:
        assert caught.value.location.file == LABEL


def test_fuzz_total() -> None:
    assert sum(EXAMPLES.values()) >= MIN_TOTAL
    if not all(RUNS[name] for name in EXAMPLES):
        pytest.skip("not every fuzz test ran")
    assert sum(RUNS[name] for name in EXAMPLES) >= MIN_TOTAL, RUNS
