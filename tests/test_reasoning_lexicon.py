"""The lexicon: WordNet's nouns, shipped with their licence, and what names are like."""

from __future__ import annotations

from importlib import resources

from godhs_bt.reasoning.lexicon import shipped


def test_the_lexicon_names_its_source_and_carries_its_licence() -> None:
    lexicon = shipped()
    assert "WordNet 3.0" in lexicon.source and "WORDNET_LICENSE" in lexicon.source
    licence = resources.files("godhs_bt.reasoning").joinpath("data", "WORDNET_LICENSE").read_text()
    assert "Princeton University" in licence


def test_synonyms_are_the_commonest_senses_lemmas() -> None:
    lexicon = shipped()
    assert "mobile_phone" in lexicon.synonyms("cellphone")
    # "cell" is a cellphone only in a rare sense: its synonyms are the biological cell's, if any.
    assert "mobile_phone" not in lexicon.synonyms("cell")
    assert lexicon.synonyms("zorblax") == ()


def test_a_name_is_most_like_its_kin() -> None:
    lexicon = shipped()
    vocabulary = ["book", "shoe", "fridge", "milk", "cheese", "hammer", "toy", "flat_screwdriver"]
    assert lexicon.most_like("novel", vocabulary)[0].name == "book"
    assert lexicon.most_like("sneaker", vocabulary)[0].name == "shoe"
    assert {like.name for like in lexicon.most_like("yogurt", vocabulary, limit=2)} == {"milk", "cheese"}
    # A compound WordNet lacks is read as a kind of its head.
    screwdriver = lexicon.most_like("screwdriver", vocabulary)[0]
    assert (screwdriver.name, screwdriver.relation) == ("flat_screwdriver", "hyponym")
    sneaker = lexicon.likeness("sneaker", "shoe")
    assert sneaker is not None and sneaker.relation == "hypernym"


def test_a_specific_kinship_counts_more_than_a_general_one() -> None:
    # Both a coffee machine and a stapler are machines; a mitten is a kind of glove.
    lexicon = shipped()
    general = lexicon.likeness("stapler", "coffee_machine")
    specific = lexicon.likeness("mitten", "glove")
    assert general is not None and specific is not None
    assert specific.similarity > 0.8 > 0.6 > general.similarity


def test_names_it_lacks_have_no_likeness() -> None:
    lexicon = shipped()
    assert lexicon.likeness("zorblax", "book") is None
    assert lexicon.most_like("zorblax", ["book"]) == []
