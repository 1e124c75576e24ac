"""The offline prior backend: deterministic, total over known and unknown labels, sensible orders."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from godhs_bt.catalogue import ITEMS, MODELS, ROOM_TYPES
from godhs_bt.reasoning.derivation import derive
from godhs_bt.reasoning.prior import Knowledge, PriorBackend, shipped
from godhs_bt.reasoning.query import ANSWER_FORM, Query, Request
from godhs_bt.vocabulary import FEATURES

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
    knowledge = shipped()
    carriers, rooms = knowledge.carriers["likelihoods"], knowledge.rooms["likelihoods"]
    for item in ITEMS:
        name = knowledge.resolve(item, "object")
        assert name and carriers[name] and rooms[name], item
    for model in MODELS:
        assert knowledge.resolve(model, "carrier"), model
    if SHARED.is_dir():
        for obj in json.loads((SHARED / "housekeep" / "placements.json").read_text())["objects"]:
            name = knowledge.resolve(obj, "object")
            assert name and carriers[name] and rooms[name], obj


def test_every_catalogue_item_has_evidence_of_its_own() -> None:
    # Each item's rooms are ranked by its own row, not by the base rate an unknown label gets;
    # its carriers by its own rates. Items the data sets do not name take proxies (prior_tables.py).
    knowledge = shipped()
    for item in ITEMS:
        assert knowledge.evidence(item).how == "known", item
        name = knowledge.resolve(item, "object")
        assert name is not None, item
        row = knowledge.rooms["likelihoods"][name]
        first = ask(Query("sort_rooms", ROOM_TYPES, target=item))[0]
        assert row.get(first, 0.0) == max(row.get(t, 0.0) for t in ROOM_TYPES) > 0, item
        assert knowledge.carriers["likelihoods"][name], item


def test_a_name_like_nothing_known_takes_where_things_are_kept_in_general() -> None:
    # A type only a scene declares, which WordNet puts near nothing the tables know (a stapler is
    # only a machine) or does not know at all, is ranked by the base rate over every known thing:
    # where things in general are kept, which the search then revises as it goes.
    knowledge = shipped()
    assert knowledge.evidence("stapler").how == knowledge.evidence("zorblax").how == "base"
    assert len(knowledge.evidence("zorblax").names) == len(knowledge.evidenced)
    assert ask(Query("sort_rooms", ROOM_TYPES, target="stapler")) == ask(
        Query("sort_rooms", ROOM_TYPES, target="zorblax")
    )


def test_the_data_names_its_sources_and_carries_their_licences() -> None:
    knowledge = shipped()
    for table in (knowledge.carriers, knowledge.rooms):
        text = " ".join(table["sources"])
        for source, licence in (("Housekeep", "HOUSEKEEP"), ("ProcTHOR", "PROCTHOR"), ("ALFRED", "ALFRED")):
            assert source in text and (DATA / f"{licence}_LICENSE").is_file()
    assert "dining_room: mean of kitchen and living_room" in knowledge.rooms["method"]
    assert "annotators 1, 2, 3, 4, 5" in knowledge.carriers["method"]


def test_every_room_type_has_a_likelihood() -> None:
    rooms = shipped().rooms
    assert tuple(rooms["room_types"]) == ROOM_TYPES
    for label, row in rooms["likelihoods"].items():
        assert set(row) <= set(ROOM_TYPES) and abs(sum(row.values()) - 1.0) < 1e-2, label


@pytest.mark.parametrize(
    ("target", "room"),
    [("orange", "kitchen"), ("apple", "kitchen"), ("knife", "kitchen"), ("towel", "bathroom"),
     ("toilet_paper", "bathroom"), ("plate", "kitchen"), ("remote_control", "living_room")],
)  # fmt: skip
def test_sort_rooms_puts_the_typical_room_first(target: str, room: str) -> None:
    assert ask(Query("sort_rooms", ROOM_TYPES, target=target))[0] == room


def test_orange_kitchen_above_dining_room() -> None:
    assert ask(Query("sort_rooms", ("dining_room", "kitchen"), target="orange")) == ["kitchen", "dining_room"]


def test_carriers_by_their_scene_ids() -> None:
    candidates = ("pantry_shelf", "counter_stove", "sofa_1", "zorblax_9")
    answer = ask(Query("sort_carriers", candidates, target="orange"))
    assert answer[-1] == "zorblax_9" and answer.index("counter_stove") < answer.index("sofa_1")


def test_carriers_in_the_room_context() -> None:
    candidates = ("bottom_cabinet", "top_cabinet", "counter", "fridge", "sink")
    in_kitchen = ask(Query("sort_carriers", candidates, target="orange", room="kitchen"))
    assert in_kitchen.index("fridge") < 3 and in_kitchen[-1] == "sink"
    in_bathroom = ask(Query("sort_carriers", ("bathtub", "counter", "toilet", "sink"), target="toothpaste",
                            room="bathroom"))  # fmt: skip
    assert in_bathroom[0] in ("counter", "sink")


KITCHEN = ("shelf", "kitchen_cabinet", "fridge", "counter", "table", "chair")


@pytest.mark.parametrize(
    ("target", "room", "candidates", "first"),
    [("egg_carton", "kitchen", KITCHEN, "fridge"), ("milk", "kitchen", KITCHEN, "fridge"),
     ("pillow", "bedroom", ("shelf", "nightstand", "dresser", "bed", "wardrobe"), "bed"),
     ("toilet_paper", "bathroom", ("kitchen_cabinet", "sink", "bathtub", "toilet"), "toilet")],
)  # fmt: skip
def test_object_specific_evidence_leads_over_popular_carriers(
    target: str, room: str, candidates: tuple[str, ...], first: str
) -> None:
    # Housekeep's rates alone put the carriers that hold anything (cabinets, shelves) first.
    assert ask(Query("sort_carriers", candidates, target=target, room=room))[0] == first


@pytest.mark.parametrize(
    ("target", "room"),
    [("toothbrush", "bathroom"), ("shampoo", "bathroom"), ("butter", "kitchen"), ("toothpaste", "bathroom"),
     ("cereal", "kitchen"), ("tomato_soup_can", "kitchen"), ("jacket", "bedroom"), ("sock", "bedroom"),
     ("washcloth", "bathroom"), ("toy_basketball", "bedroom")],
)  # fmt: skip
def test_catalogue_items_take_the_rooms_of_their_proxies(target: str, room: str) -> None:
    assert ask(Query("sort_rooms", ROOM_TYPES, target=target))[0] == room


def test_the_furniture_seen_in_a_room_ranks_it() -> None:
    seen = (("bedroom", ("bed", "nightstand")), ("study", ("desk", "chair")))
    assert ask(Query("sort_rooms", ("bedroom", "study"), target="laptop", room_objects=seen)) == [
        "study",
        "bedroom",
    ]
    seen = (("living_room", ("sofa", "tv_stand")), ("bedroom", ("bed", "nightstand")))
    rooms = ("living_room", "bedroom")
    assert ask(Query("sort_rooms", rooms, target="pillow", room_objects=seen)) == ["bedroom", "living_room"]
    # Furniture the tables do not know changes nothing.
    unknown = (("bedroom", ("zorblax",)),)
    assert ask(Query("sort_rooms", rooms, target="pillow", room_objects=unknown)) == ask(
        Query("sort_rooms", rooms, target="pillow")
    )


def test_curated_evidence_keeps_the_best_of_names_for_one_thing() -> None:
    # ProcTHOR's ToiletPaper and ALFRED's ToiletPaperRoll are one toilet_paper: the toilet stays its best.
    curated = shipped().carriers["curated"]["toilet_paper"]
    assert max(curated, key=curated.__getitem__) == "toilet" and curated["toilet"] == 1.0


def test_searched_candidates_rank_last() -> None:
    candidates = ("fridge", "table", "sofa")
    first = ask(Query("sort_carriers", candidates, target="orange"))[0]
    again = ask(Query("sort_carriers", candidates, target="orange", searched=(first,)))
    assert again[-1] == first
    rooms = ask(
        Query("sort_rooms", ("kitchen_1", "kitchen_2", "bedroom"), target="milk", searched=("kitchen_1",))
    )
    assert rooms[-1] == "kitchen_1" and rooms[0] == "kitchen_2"
    features = ask(
        Query("reason_features", FEATURES, target="milk", objects=("fridge",), searched=("inside",))
    )
    assert "inside" not in features


def test_unknown_labels_rank_after_known_plausible_ones() -> None:
    answer = ask(Query("sort_carriers", ("zorblax", "fridge", "counter", "toilet"), target="orange"))
    assert answer.index("zorblax") > max(answer.index("fridge"), answer.index("counter"))
    labels, unknown = shipped().labels(Query("sort_carriers", ("Fridges", "zorblax"), target="Oranges"))
    assert labels == {"Fridges": "fridge", "Oranges": "orange"} and unknown == ("zorblax",)


def test_tables_from_part_of_the_annotators_answer_too() -> None:
    if not SHARED.is_dir():
        pytest.skip("../shared/data is absent")
    placements = json.loads((SHARED / "housekeep" / "placements.json").read_text())
    backend = PriorBackend(Knowledge(derive(placements, annotators=(0, 1))))
    query = Query("sort_carriers", ("fridge", "toilet", "bed"), target="orange", room="kitchen")
    assert backend.answer(query)[0] == "fridge"


def test_unknown_categories_get_generic_order() -> None:
    carriers = ("bed", "table", "zorblax")
    assert ask(Query("sort_carriers", carriers, target="flux capacitor")) == ["table", "bed", "zorblax"]
    # An unknown label may be a carrier (a scene's own model): kept, after the known ones.
    assert ask(Query("classify_carriers", carriers, target="flux capacitor")) == ["table", "bed", "zorblax"]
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


def test_every_kind_every_item_is_answered_the_same_twice() -> None:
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
    second = [ask(q) for q in queries]
    assert first == second


@pytest.mark.skipif(not SHARED.is_dir(), reason="../shared/data is absent: cannot regenerate the prior")
def test_derive_script_reproduces_shipped_files(tmp_path: Path) -> None:
    script = REPO / "scripts" / "derive_prior.py"
    subprocess.run([sys.executable, str(script), "--data", str(SHARED), "--out", str(tmp_path)], check=True)
    written = sorted(p.name for p in tmp_path.iterdir())
    # The lexicon and its licence come from scripts/derive_lexicon.py, out of WordNet.
    assert written == sorted(
        p.name for p in DATA.iterdir() if p.name not in ("lexicon.json.gz", "WORDNET_LICENSE")
    )
    for name in written:
        assert (tmp_path / name).read_bytes() == (DATA / name).read_bytes(), name


@pytest.mark.parametrize(
    ("furniture", "room"),
    [(("desk", "chair", "shelf"), "study"), (("bed", "nightstand", "shelf"), "bedroom"),
     (("sofa", "tv_stand", "shelf"), "living_room"), (("fridge", "counter", "chair"), "kitchen"),
     (("bathtub", "toilet", "sink"), "bathroom"), (("toilet", "sink"), "restroom")],
)  # fmt: skip
def test_infer_room_reads_the_furniture_that_defines_a_room(furniture: tuple[str, ...], room: str) -> None:
    # A desk, a chair and shelves make a study, though ProcTHOR puts desks in bedrooms: a bedroom
    # is told by its bed, which was not seen.
    assert ask(Query("infer_room", ROOM_TYPES, objects=furniture))[0] == room


def test_defining_furniture_singles_out_few_room_types() -> None:
    defining = shipped().rooms["defining"]
    assert "bed" in defining["bedroom"] and defining["study"] == ["desk"]
    assert "bathtub" not in defining["restroom"]
    assert not any("shelf" in models or "chair" in models for models in defining.values())


def test_a_bathroom_is_told_from_a_restroom_by_its_bath() -> None:
    # What the two share (a toilet, a basin) cannot tell them apart; the bath can.
    assert shipped().rooms["defining"]["bathroom"] == ["bathtub"]
    ranked = ask(Query("infer_room", ROOM_TYPES, objects=("toilet", "sink", "toilet_paper", "soap")))
    assert ranked[:2] == ["restroom", "bathroom"]


def test_alike_room_types_are_those_no_observation_separates() -> None:
    alike = shipped().alike_room_types()
    assert alike["corridor"] == {"corridor", "hall"} and alike["study"] == {"study", "office"}
    assert alike["bathroom"] == {"bathroom"} and alike["bedroom"] == {"bedroom"}
    assert set(alike) == set(ROOM_TYPES)


@pytest.mark.parametrize(
    ("target", "proxy"),
    [("novel", "book"), ("sneaker", "shoe"), ("yogurt", "milk"), ("screwdriver", "flat_screwdriver")],
)
def test_a_name_without_evidence_is_ranked_with_the_known_things_it_is_like(target: str, proxy: str) -> None:
    backend = PriorBackend()
    evidence = backend.knowledge.evidence(target)
    assert evidence.how == "lexicon" and proxy in dict(evidence.names)
    carriers = Query("sort_carriers", tuple(MODELS), target=target)
    assert ask(carriers)[0] == ask(Query("sort_carriers", tuple(MODELS), target=proxy))[0]
    reply = backend.complete(Request(carriers, (), {}))
    assert reply.note is not None and reply.note.startswith(f"evidence for {target} by proxy (lexicon): ")
    assert proxy in reply.note


def test_a_scenes_hint_is_the_evidence_for_a_name_it_declares() -> None:
    backend = PriorBackend()
    hinted = Query("sort_rooms", ROOM_TYPES, target="kindle", target_like=("book",))
    assert backend.knowledge.evidence("kindle", ("book",)).how == "like"
    assert ask(hinted) == ask(Query("sort_rooms", ROOM_TYPES, target="book"))
    assert "by proxy (like): book 1.00" in (backend.complete(Request(hinted, (), {})).note or "")


def test_a_known_name_needs_no_proxy_and_a_remote_one_gets_none_of_its_words() -> None:
    knowledge = shipped()
    assert knowledge.evidence("orange").how == "known"
    assert (
        PriorBackend().complete(Request(Query("sort_carriers", tuple(MODELS), target="orange"), (), {})).note
        is None
    )
    # Orange juice is juice: it never takes the orange's rows.
    assert "orange" not in dict(knowledge.evidence("orange_juice").names) or (
        knowledge.evidence("orange_juice").how == "base"
    )
    # A compound WordNet lacks, head and all, takes the tables' own name of its head.
    assert knowledge.evidence("big_lego_duplo").names == (("lego_duplo", 1.0),)


def test_a_name_like_nothing_known_takes_the_things_of_its_group_when_the_class_list_gives_one() -> None:
    knowledge = shipped()
    # WordNet lacks "hoodie"; the scene declares it clothes.
    evidence = knowledge.evidence("hoodie", (), "clothes")
    assert evidence.how == "category" and {"sock", "shirt", "sweater"} <= dict(evidence.names).keys()
    assert knowledge.evidence("hoodie").how == "base"
    # A name the lexicon places takes its kin first; "other" says nothing.
    assert knowledge.evidence("novel", (), "stationery").how == "lexicon"
    assert knowledge.evidence("zorblax", (), "other").how == "base"
    hooded = Query("sort_carriers", tuple(MODELS), target="hoodie", target_category="clothes")
    assert "by proxy (category)" in (PriorBackend().complete(Request(hooded, (), {})).note or "")


def test_a_compounds_modifier_that_names_a_room_or_carrier_says_where_it_is_kept() -> None:
    knowledge = shipped()
    assert knowledge.places("kitchen_towel") == (frozenset({"kitchen"}), frozenset())
    assert knowledge.places("desk_lamp") == (frozenset(), frozenset({"desk"}))
    assert knowledge.places("coffee_mug") == (frozenset(), frozenset())
    # The kitchen towel is ranked in the kitchen, where a towel alone is not.
    rooms = ("bathroom", "kitchen", "bedroom")
    assert ask(Query("sort_rooms", rooms, target="towel"))[0] != "kitchen"
    assert ask(Query("sort_rooms", rooms, target="kitchen_towel"))[0] == "kitchen"
    # A name with evidence of its own keeps it: the tables know where a desk lamp is.
    assert knowledge.evidence("desk_lamp").how == "known"
