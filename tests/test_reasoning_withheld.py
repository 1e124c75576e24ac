"""Withholding a name's evidence from the prior: what is removed, and what stays."""

from __future__ import annotations

from godhs_bt.reasoning.prior import shipped
from godhs_bt.reasoning.withheld import synonym_of, withheld_knowledge


def test_a_withheld_name_loses_its_own_rows_and_nothing_else() -> None:
    knowledge = shipped()
    held = withheld_knowledge(knowledge, "book")
    assert "book" in knowledge.evidenced and "book" not in held.evidenced
    assert "book" not in held.carriers["likelihoods"] and "book" not in held.rooms["likelihoods"]
    assert all("book" not in rows for rows in held.carriers["in_room"].values())
    assert held.evidenced == knowledge.evidenced - {"book"}
    # It is ranked by its kin now, never by its own evidence.
    evidence = held.evidence("book")
    assert evidence.how == "lexicon" and "book" not in dict(evidence.names)
    assert "notebook" in dict(evidence.names)
    # The shipped tables are untouched.
    assert knowledge.evidence("book").how == "known"


def test_a_synonym_is_one_the_tables_lack() -> None:
    knowledge = shipped()
    assert synonym_of("backpack", knowledge) == "knapsack"
    assert synonym_of("zorblax", knowledge) is None


def test_the_scene_queries_carry_the_item_types_category() -> None:
    from godhs_bt.reasoning.query import Query
    from godhs_bt.reasoning.search_eval import search_order
    from godhs_bt.sim.scene import load_scene, resolve_scene_path

    scene = load_scene(resolve_scene_path("studio"))
    asked: list[Query] = []

    def asker(query: Query) -> list[str]:
        asked.append(query)
        return list(query.candidates)

    search_order(scene, "volume", asker, item_type="book")
    ranking = [q for q in asked if q.kind in ("sort_rooms", "sort_carriers")]
    assert ranking and all(q.target == "volume" and q.target_category == "stationery" for q in ranking)
