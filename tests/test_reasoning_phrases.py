"""The target resolver: phrases as people say them, grounded in a perception's classes."""

from __future__ import annotations

import pytest

from godhs_bt.catalogue import ITEMS
from godhs_bt.reasoning.phrases import UnknownTargetError, resolve_target, words_of


@pytest.mark.parametrize(
    ("phrase", "name"),
    [
        ("orange", "orange"),
        ("Orange", "orange"),
        ("the Orange", "orange"),
        ("  ORANGES ", "orange"),
        ("cell phone", "phone"),
        ("cellphone", "phone"),
        ("cellphones", "phone"),
        ("my cellphone", "phone"),
        ("Mobile-Phone", "phone"),
        ("cellular phone", "phone"),
        ("a teddy bear", "stuffed_toy"),
        ("eyeglasses", "glasses"),
        ("reading glasses", "glasses"),
        ("mom's keys", "keys"),
        ("my keys", "keys"),
        ("key", "keys"),
        ("sparkling-waters", "sparkling_water"),
        ("TV remote", "remote_control"),
        ("CoffeeMug", "mug"),
    ],
)
def test_a_phrase_resolves_to_the_class_it_names(phrase: str, name: str) -> None:
    assert resolve_target(phrase, ITEMS).name == name


def test_the_resolution_says_how_it_matched() -> None:
    assert resolve_target("orange", ITEMS).how == "exact"
    assert resolve_target("Oranges", ITEMS).how == "normalised"
    phone = resolve_target("cellphones", ITEMS)
    assert (phone.how, phone.via) == ("synonym", "cell_phone")
    assert phone.record() == {"phrase": "cellphones", "name": "phone", "how": "synonym", "via": "cell_phone"}
    assert resolve_target("cellular phone", ITEMS).how == "lexicon synonym"
    glasses = resolve_target("reading glasses", ITEMS)
    assert (glasses.how, glasses.via) == ("head", "glasses")


@pytest.mark.parametrize("phrase", ["orange juice", "phone charger", "key lime", "apple pie"])
def test_a_compound_is_not_its_first_word(phrase: str) -> None:
    # "orange juice" is juice: a robot told it is an orange would stop at the first orange it saw.
    with pytest.raises(UnknownTargetError) as raised:
        resolve_target(phrase, ITEMS)
    assert raised.value.phrase == phrase


def test_an_unknown_phrase_names_the_closest_classes() -> None:
    with pytest.raises(UnknownTargetError) as raised:
        resolve_target("unicorn", ITEMS)
    message = str(raised.value)
    assert message.startswith("no class 'unicorn' is known to the robot's perception; closest: ")
    assert raised.value.closest and all(c in ITEMS for c in raised.value.closest)
    with pytest.raises(UnknownTargetError) as raised:
        resolve_target("novel", ITEMS)
    assert raised.value.closest[0] == "book"


def test_an_open_vocabulary_takes_any_phrase_as_its_name() -> None:
    assert resolve_target("orange juice", ITEMS, closed=False).name == "orange_juice"
    assert resolve_target("orange juice", ITEMS, closed=False).how == "open vocabulary"
    # A phrase that names a known class still resolves to it.
    assert resolve_target("cellphones", ITEMS, closed=False).name == "phone"


def test_a_scenes_own_class_is_matched_by_its_name() -> None:
    classes = [*ITEMS, "teddy_bear", "stapler"]
    # A class of the perception's own wins over the synonym the catalogue would take.
    assert resolve_target("Teddy Bears", classes).name == "teddy_bear"
    assert resolve_target("my stapler", classes).name == "stapler"


def test_words_of_drops_only_leading_determiners() -> None:
    assert words_of("the Orange") == "orange"
    assert words_of("John's reading-glasses") == "reading_glasses"
    assert words_of("the") == "the"
    with pytest.raises(UnknownTargetError, match="has no words"):
        resolve_target("  ", ITEMS)
