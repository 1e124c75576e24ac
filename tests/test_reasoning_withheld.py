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
