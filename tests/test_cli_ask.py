"""godhs-bt ask: answers of the offline prior, the JSON form and the prompt, the context options,
usage errors and a model server that cannot be reached."""

from __future__ import annotations

import json

import pytest

from godhs_bt import cli
from godhs_bt.reasoning import backends


def run_cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_ask_sort_carriers_gives_a_sensible_order(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(
        capsys, "ask", "sort_carriers", "--target", "orange", "--candidates", "fridge,oven,sink,table"
    )
    assert code == 0
    answer = out.strip().splitlines()[-1]
    assert answer.startswith("answer: ")
    order = answer.removeprefix("answer: ").split(", ")
    assert sorted(order) == ["fridge", "oven", "sink", "table"] and order[0] in ("fridge", "table")
    assert "--- reply 1" in out


def test_ask_json_and_prompt(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(
        capsys, "ask", "reason_features", "--target", "orange", "--candidates", "top,bottom,sides,inside",
        "--objects", "fridge", "--json",
    )  # fmt: skip
    assert code == 0
    record = json.loads(out)
    assert record["answer"][0] == "inside" and record["fallback"] is False
    assert record["attempts"][0]["messages"]
    code, out, _ = run_cli(
        capsys, "ask", "sort_rooms", "--target", "orange", "--candidates", "bedroom,kitchen", "--show-prompt"
    )
    assert code == 0 and "--- prompt 1 (system)" in out and "orange" in out


def test_ask_json_names_the_normalised_and_the_unknown_labels(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(
        capsys, "ask", "sort_carriers", "--target", "Oranges", "--candidates", "counter_stove,pantry_shelf,zorblax",
        "--json",
    )  # fmt: skip
    assert code == 0
    record = json.loads(out)
    assert record["labels"] == {"orange": "orange", "counter_stove": "counter", "pantry_shelf": "shelf"}
    assert record["unknown"] == ["zorblax"] and record["answer"][-1] == "zorblax"


def test_ask_errors_are_usage_errors(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_cli(capsys, "ask", "guess", "--candidates", "a,b")
    assert code == 2 and "sort_carriers" in err
    code, _, err = run_cli(capsys, "ask", "sort_rooms", "--candidates", "a,b")
    assert code == 2 and "--target" in err
    code, _, err = run_cli(
        capsys, "ask", "sort_rooms", "--target", "x", "--candidates", "a,b", "--llm", "gpt"
    )
    assert code == 2 and "ollama:MODEL" in err


def test_ask_on_an_unknown_host_exits_2_with_one_message(capsys: pytest.CaptureFixture[str]) -> None:
    host = "http://ollama.godhs-bt.invalid:11434"
    code, out, err = run_cli(
        capsys, "ask", "sort_rooms", "--target", "orange", "--candidates", "bedroom,kitchen",
        "--llm", "ollama:qwen2.5:7b", "--llm-host", host, "--no-cache",
    )  # fmt: skip
    assert code == 2 and out == ""
    (line,) = err.splitlines()
    assert line.startswith(f"godhs-bt: error: no Ollama server at {host}: the host name is unknown")


def test_ask_takes_the_context_options(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    from godhs_bt.testing import ScriptedLLM

    llm = ScriptedLLM(['{"answer": ["bathroom", "kitchen"]}'])
    monkeypatch.setattr(backends, "make_backend", lambda *args, **kwargs: llm)
    code, out, _ = run_cli(
        capsys, "ask", "sort_rooms", "--target", "toothbrush", "--candidates", "kitchen,bathroom",
        "--room-objects", "kitchen=fridge,oven; bathroom=sink", "--searched", "hall", "--room", "flat",
        "--llm", "ollama:scripted", "--no-cache", "--json",
    )  # fmt: skip
    assert code == 0
    query = llm.requests[0].query
    assert query.room_objects == (("kitchen", ("fridge", "oven")), ("bathroom", ("sink",)))
    assert (query.searched, query.room) == (("hall",), "flat")
    assert json.loads(out)["query"]["room_objects"] == [
        ["kitchen", ["fridge", "oven"]],
        ["bathroom", ["sink"]],
    ]


@pytest.mark.parametrize(
    ("value", "words"),
    [("kitchen:fridge", "takes ROOM=LABEL,LABEL;ROOM=LABEL"), ("a=x;a=y", "names the room 'a' twice")],
)
def test_ask_refuses_a_bad_room_objects(capsys: pytest.CaptureFixture[str], value: str, words: str) -> None:
    code, _, err = run_cli(
        capsys, "ask", "sort_rooms", "--target", "orange", "--candidates", "a,b", "--room-objects", value
    )
    assert code == 2 and words in err
