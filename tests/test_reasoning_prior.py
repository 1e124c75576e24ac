"""The offline prior backend: deterministic, total over known and unknown labels, sensible orders."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest

from godhs_bt.reasoning.prior import PriorBackend
from godhs_bt.reasoning.query import ANSWER_FORM, Query, Request
from godhs_bt.sim.catalogue import FEATURES, ITEMS, MODELS, ROOM_TYPES

REPO = Path(__file__).resolve().parent.parent
SHARED = REPO.parent / "shared" / "data"
DATA = REPO / "godhs_bt" / "reasoning" / "data"


def ask(query: Query) -> list[str]:
    reply = PriorBackend().complete(Request(query=query, messages=(), schema={}))
    answer = json.loads(reply.text)["answer"]
    assert set(answer) <= set(query.candidates)
    assert len(answer) == len(set(answer))
    if ANSWER_FORM[query.kind] == "rank":
        assert sorted(answer) == sorted(query.candidates)
    return answer


def test_sort_carriers_orange() -> None:
    answer = ask(Query("sort_carriers", ("sink", "oven", "table", "fridge"), target="orange"))
    assert answer[0] in ("fridge", "table")
    assert set(answer[2:]) == {"sink", "oven"}


def test_reason_features() -> None:
    assert ask(Query("reason_features", FEATURES, target="orange", objects=("fridge",)))[0] == "inside"
    assert ask(Query("reason_features", FEATURES, target="orange", objects=("table",))) == ["top", "bottom"]
    assert ask(Query("reason_features", FEATURES, target="soap", objects=("Bathtubs",))) == ["top"]


def test_known_categories() -> None:
    carriers = json.loads((DATA / "carriers.json").read_text())["likelihoods"]
    rooms = json.loads((DATA / "rooms.json").read_text())["likelihoods"]
    for item in ITEMS:
        assert carriers[item] and rooms[item], item
    if SHARED.is_dir():
        for obj in json.loads((SHARED / "housekeep" / "placements.json").read_text())["objects"]:
            assert carriers[obj] and rooms[obj], obj


def test_unknown_categories_get_generic_order() -> None:
    carriers = ("bed", "table", "zorblax")
    assert ask(Query("sort_carriers", carriers, target="flux capacitor")) == ["table", "bed", "zorblax"]
    assert ask(Query("classify_carriers", carriers, target="flux capacitor")) == ["table", "bed"]
    assert ask(Query("reason_features", FEATURES, target="x", objects=("zorblax",))) == [
        "top",
        "inside",
        "bottom",
    ]
    assert ask(Query("infer_room", ROOM_TYPES, objects=("zorblax",)))[0] == "living_room"
    ask(Query("sort_rooms", ("kitchen_2", "attic_1"), target="zorblax"))


def test_rooms() -> None:
    assert ask(Query("infer_room", ROOM_TYPES, objects=("fridge", "milk")))[0] == "kitchen"
    assert ask(Query("infer_room", ROOM_TYPES, objects=("Beds", "pillow")))[0] == "bedroom"
    answer = ask(Query("sort_rooms", ("bedroom_1", "kitchen_2", "garage"), target="milk"))
    assert answer[0] == "kitchen_2"


def test_classify_drops_non_carriers() -> None:
    answer = ask(Query("classify_carriers", ("apple", "fridge", "table", "fruit bowl"), target="milk"))
    assert answer[0] == "fridge" and "apple" not in answer


def test_every_kind_every_item_deterministic_and_fast() -> None:
    queries = []
    for item in ITEMS:
        queries += [
            Query("infer_room", ROOM_TYPES, objects=(item,)),
            Query("sort_rooms", ROOM_TYPES, target=item),
            Query("classify_carriers", tuple(MODELS), target=item),
            Query("sort_carriers", tuple(MODELS), target=item),
            Query("reason_features", FEATURES, target=item, objects=(next(iter(MODELS)),)),
        ]
    first = [ask(q) for q in queries]
    start = time.perf_counter()
    second = [ask(q) for q in queries]
    assert (time.perf_counter() - start) / len(queries) < 1e-3
    assert first == second


@pytest.mark.skipif(not SHARED.is_dir(), reason="../shared/data is absent: cannot regenerate the prior")
def test_derive_script_reproduces_shipped_files(tmp_path: Path) -> None:
    script = REPO / "scripts" / "derive_prior.py"
    subprocess.run([sys.executable, str(script), "--data", str(SHARED), "--out", str(tmp_path)], check=True)
    for shipped in DATA.iterdir():
        assert (tmp_path / shipped.name).read_bytes() == shipped.read_bytes(), shipped.name
