"""The one resolver of target phrases: what a person asks for, as a class the robot can see.

A target enters as people say it: "the Orange", "my cellphones", "a cell phone", "reading-glasses".
:func:`resolve_target` turns such a phrase into the name of a class of the robot's perception, the
same way wherever the target comes from (the command line, a target file, a sweep, ``ask``, the
Python API), in this order:

1. Its words: leading articles, possessive pronouns and possessives dropped ("the", "a", "my",
   "mom's"), then :func:`~godhs_bt.reasoning.labels.clean_label` (case, spaces and hyphens, the last
   word singular): "My Cell-Phones" -> ``cell_phone``.
2. A class of that name; else the name's documented synonym (:data:`~godhs_bt.reasoning.labels.SYNONYMS`:
   ``cell_phone`` -> ``phone``); else a class or synonym written as one word or as several
   (``cellphone`` is ``cell_phone``); else a synonym in the lexicon's commonest sense of the name
   (:mod:`godhs_bt.reasoning.lexicon`: ``cellular_phone`` -> ``mobile_phone`` -> ``phone``).
3. Else its head: English compounds put the kind last, so "reading glasses" are glasses and a "TV
   remote" is a remote control, and the class of the head is what a perception reports for them.
4. Nothing looser. A compound is not its other parts: "orange juice" is juice, not an orange, and
   a perception told to look for an orange would report the juice's carton as found.

With a closed set of classes (a segmentation network, the simulator's oracle) a phrase that names
none of them can never be seen, so :func:`resolve_target` raises :class:`UnknownTargetError`, naming
the closest classes by meaning (the lexicon) and by spelling. With an open vocabulary any phrase is
allowed: it resolves to a known class when one matches, else to its own name.
"""

from __future__ import annotations

import difflib
from collections.abc import Collection, Mapping
from dataclasses import dataclass
from typing import Any, Literal

from godhs_bt.errors import GodhsError
from godhs_bt.reasoning.labels import SYNONYMS, clean_label

# Words before a noun that do not say which thing: articles, possessive pronouns, demonstratives.
DETERMINERS = frozenset(
    {"the", "a", "an", "my", "our", "your", "his", "her", "its", "their", "this", "that", "these"}
    | {"those", "some", "any", "one"}
)
# How many closest classes an unknown phrase's message names.
CLOSEST = 5

How = Literal["exact", "normalised", "synonym", "lexicon synonym", "head", "open vocabulary"]


@dataclass(frozen=True)
class Resolution:
    """What a target phrase resolved to.

    Attributes:
        phrase: the phrase as given.
        name: the class searched for (a perception class; with an open vocabulary, the phrase's
            own name when no class matched).
        how: ``exact`` (the phrase is the class's name), ``normalised`` (the same words, another
            spelling: case, plural, articles, spaces), ``synonym`` (a documented synonym),
            ``lexicon synonym`` (a WordNet synonym), ``head`` (the class of the compound's last
            words: "reading glasses" -> glasses) or ``open vocabulary`` (no class matched, and the
            perception takes any phrase).
        via: the synonym or head it went through, when ``how`` names one.
    """

    phrase: str
    name: str
    how: How
    via: str | None = None

    def record(self) -> dict[str, Any]:
        """The resolution as a log record's fields."""
        fields: dict[str, Any] = {"phrase": self.phrase, "name": self.name, "how": self.how}
        if self.via is not None:
            fields["via"] = self.via
        return fields

    def text(self) -> str:
        """One line: ``'cellphones' -> phone (normalised)``."""
        via = f" via {self.via}" if self.via else ""
        return f"{self.phrase!r} -> {self.name} ({self.how}{via})"


class UnknownTargetError(GodhsError):
    """A target phrase names no class of the robot's (closed-set) perception.

    Attributes:
        phrase: the phrase asked for.
        closest: the classes closest to it, by meaning then by spelling.
    """

    def __init__(self, phrase: str, closest: list[str], problem: str | None = None) -> None:
        self.phrase = phrase
        self.closest = closest
        shown = ", ".join(closest) if closest else "none"
        super().__init__(
            problem or f"no class {phrase!r} is known to the robot's perception; closest: {shown}"
        )


def words_of(phrase: str) -> str:
    """A phrase's name: leading determiners and possessives dropped, then its surface form.

    ``"the Orange"`` -> ``orange``, ``"mom's reading-glasses"`` -> ``reading_glasses``. A phrase of
    determiners only keeps them (``"the"`` stays ``the``), so that it fails as the word it is.
    """
    words = phrase.replace("\u2019", "'").split()
    start = 0
    while start < len(words) - 1 and (
        words[start].lower() in DETERMINERS or words[start].lower().endswith("'s")
    ):
        start += 1
    return clean_label(" ".join(words[start:]))


def _joined(name: str) -> str:
    return name.replace("_", "")


def resolve_target(phrase: str, classes: Collection[str], *, closed: bool = True) -> Resolution:
    """The class of ``classes`` that ``phrase`` names; see the module docstring.

    Args:
        phrase: what was asked for.
        classes: the perception's classes (closed), or the classes known to match (open).
        closed: whether the perception sees only ``classes``; when False, a phrase that matches
            none resolves to its own name (``open vocabulary``).

    Raises:
        UnknownTargetError: ``closed`` and the phrase names none of ``classes``; or the phrase is
            empty.
    """
    name = words_of(phrase)
    if not name:
        raise UnknownTargetError(phrase, [], f"the target phrase {phrase!r} has no words")
    index = {clean_label(c): c for c in classes}
    found = _match(name, index)
    words = name.split("_")
    for start in range(1, len(words)):
        if found is not None:
            break
        head = "_".join(words[start:])
        if (matched := _match(head, index)) is not None:
            found = (matched[0], "head", head)
    if found is not None:
        cls, how, via = found
        if how == "normalised" and cls == phrase:
            how = "exact"
        return Resolution(phrase, cls, how, via)
    if not closed:
        return Resolution(phrase, name, "open vocabulary")
    raise UnknownTargetError(phrase, closest_classes(name, list(index.values())))


def _match(name: str, index: Mapping[str, str]) -> tuple[str, How, str | None] | None:
    synonyms = SYNONYMS["object"]
    if name in index:
        return index[name], "normalised", None
    if synonyms.get(name) in index:
        return index[synonyms[name]], "synonym", name
    joined = _joined(name)
    for cls_name, cls in index.items():
        if _joined(cls_name) == joined:
            return cls, "normalised", None
    for other, meant in synonyms.items():
        if _joined(other) == joined and meant in index:
            return index[meant], "synonym", other
    from godhs_bt.reasoning.lexicon import shipped

    for synonym in shipped().synonyms(name):
        word = clean_label(synonym)
        if word in index:
            return index[word], "lexicon synonym", synonym
        if synonyms.get(word) in index:
            return index[synonyms[word]], "lexicon synonym", synonym
    return None


def closest_classes(name: str, classes: list[str], limit: int = CLOSEST) -> list[str]:
    """The classes closest to ``name``: those most like it in the lexicon, then by spelling."""
    from godhs_bt.reasoning.lexicon import shipped

    by_name = {clean_label(c): c for c in classes}
    meaning = [like.name for like in shipped().most_like(name, by_name, limit=limit, at_least=0.6)]
    spelling = difflib.get_close_matches(name, by_name, n=limit, cutoff=0.5)
    if not meaning and not spelling:
        spelling = difflib.get_close_matches(name, by_name, n=3, cutoff=0.0)
    ordered = list(dict.fromkeys([*meaning, *spelling]))[:limit]
    return [by_name[c] for c in ordered]


# A room name the tables lack is read as a known type only when WordNet puts them this close: a
# larder is a storeroom (0.90), a boudoir a bedroom (0.87); a sunroom and a bedroom (0.57) are only
# both rooms, and a room's type says where things are only when it says which room it is.
ROOM_FLOOR = 0.8


RoomMatch = Literal["exact", "synonym", "lexicon synonym", "lexicon hypernym", "unknown"]


def resolve_room_type(name: str, known: Collection[str]) -> tuple[str | None, RoomMatch]:
    """The known room type that the room name ``name`` denotes, and how it matched.

    The :func:`~godhs_bt.reasoning.labels.resolve` of the name among ``known`` (its documented
    synonyms: a pantry is a kitchen, a nursery a kids' room; a compound's known words), else the
    lexicon's nearest type at least :data:`ROOM_FLOOR` similar that the name is a kind of (a larder
    is a storage room; a bare "room" is no type); else None, ``unknown``: the reasoner
    ranks such a room after the rooms it knows to suit the target, as it does any room it cannot
    tell anything of.
    """
    from godhs_bt.reasoning.labels import normalise, resolve

    found = resolve(name, known, "room")
    if found is not None:
        return found, "exact" if found == name else "synonym"
    from godhs_bt.reasoning.lexicon import shipped

    # Only a type the name is a kind of (or a synonym of): a "room" is no exercise room.
    nearest = [
        like
        for like in shipped().most_like(normalise(name, "room"), known, limit=5, at_least=ROOM_FLOOR)
        if like.relation in ("synonym", "hypernym")
    ]
    if nearest:
        return nearest[0].name, "lexicon synonym" if nearest[0].relation == "synonym" else "lexicon hypernym"
    return None, "unknown"
