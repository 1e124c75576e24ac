"""The one normaliser of labels: perception labels, scene IDs and dataset names into one vocabulary.

Labels reach the reasoning layer from detectors (``"Coffee Tables"``), scene files (``counter_stove``,
``kitchen_2``), people (``couch``) and the data sets the prior is derived from (ProcTHOR's
``CounterTop``, Housekeep's ``home_office``). Two steps turn them into one form:

- :func:`clean_label` gives a label's surface form: lower case, CamelCase split, words joined by one
  ``_``, the last word singular. It keeps a trailing instance number, because ``table_1`` and
  ``table_2`` are two carriers a caller must tell apart. The pipeline's clean step uses it.
- :func:`normalise` gives the name of the thing: the surface form without the instance number, with
  the documented synonyms of its kind (:data:`SYNONYMS`) applied (``refrigerator`` -> ``fridge``).
  :func:`resolve` then matches it to a vocabulary, reading a compound name that the vocabulary lacks
  as its first run of words that the vocabulary holds: scene IDs put a qualifier after the carrier
  (``counter_stove``, ``counter_sink`` -> ``counter``) or a place before it (``pantry_shelf`` ->
  ``shelf``, ``guest_restroom`` -> ``restroom``).

The derivation of the prior's data (:mod:`godhs_bt.reasoning.derivation`) names every source label by
:func:`normalise`, so a query's label and a data set's label meet in the same form.
"""

from __future__ import annotations

import re
from collections.abc import Collection, Iterable, Mapping
from typing import Literal

LabelKind = Literal["object", "carrier", "room"]

# Labels a detector reports that are part of the building, not objects one searches on or for.
NON_OBJECTS = frozenset({"wall", "floor", "ceiling", "door", "window", "doorway", "background", "unknown"})

# Words whose final "s" is not a plural ending, or whose plural and singular look alike.
# "glasses" stays: a detector's "glasses" are as often eyeglasses (a target) as drinking glasses.
INVARIANT_WORDS = frozenset(
    {"glasses", "scissors", "pants", "trousers", "jeans", "shorts", "clothes", "headphones", "tongs"}
    | {"pliers", "lens", "canvas", "news", "series", "species", "chess", "dominoes", "sunglasses"}
    | {"keys", "eyeglasses", "spectacles", "binoculars", "goggles", "tweezers", "earphones"}
)
IRREGULAR_PLURALS: Mapping[str, str] = {
    "shelves": "shelf",
    "knives": "knife",
    "leaves": "leaf",
    "loaves": "loaf",
    "halves": "half",
    "mice": "mouse",
    "people": "person",
    "children": "child",
    "feet": "foot",
    "teeth": "tooth",
    "potatoes": "potato",
    "tomatoes": "tomato",
    "dishes": "dish",
}

# Other names of the same thing, per kind, onto the name the vocabulary uses. A name can mean
# different things by kind: "closet" is a wardrobe among carriers and a storage room among rooms.
SYNONYMS: Mapping[LabelKind, Mapping[str, str]] = {
    "object": {
        "cell_phone": "phone",
        "mobile_phone": "phone",
        "smartphone": "phone",
        "key": "keys",
        "key_chain": "keys",
        "house_plant": "plant",
        "potted_plant": "plant",
        "alarm_clock": "clock",
        "teddy_bear": "stuffed_toy",
        "television": "tv",
        "hair_dryer": "hairdryer",
        "soap_bar": "soap",
        "bar_soap": "soap",
        "toilet_paper_roll": "toilet_paper",
        "tissue": "tissue_box",
        "eyeglasses": "glasses",
        "spectacles": "glasses",
    },
    "carrier": {
        "refrigerator": "fridge",
        "couch": "sofa",
        "settee": "sofa",
        "countertop": "counter",
        "counter_top": "counter",
        "kitchen_counter": "counter",
        "worktop": "counter",
        "cupboard": "cabinet",
        "armchair": "sofa_chair",
        "arm_chair": "sofa_chair",
        "dining_table": "table",
        "kitchen_table": "table",
        "table_top": "table",
        "bookshelf": "shelf",
        "bookcase": "shelf",
        "shelving_unit": "shelf",
        "rack": "shelf",
        "nightstand": "side_table",
        "night_stand": "side_table",
        "bedside_table": "side_table",
        "end_table": "side_table",
        "chest_of_drawers": "dresser",
        "tub": "bathtub",
        "bathtub_basin": "bathtub",
        "bath": "bathtub",
        "sink_basin": "sink",
        "washbasin": "sink",
        "stove_burner": "stove",
        "television_stand": "tv_stand",
        "tv_cabinet": "tv_stand",
        "washing_machine": "washer",
        "clothes_dryer": "dryer",
        "rug": "carpet",
        "trash_can": "garbage_can",
        "bin": "garbage_can",
        "closet": "wardrobe",
        "footstool": "ottoman",
    },
    "room": {
        "home_office": "office",
        "master_bedroom": "bedroom",
        "guest_bedroom": "bedroom",
        "childs_room": "kids_room",
        "child_room": "kids_room",
        "nursery": "kids_room",
        "playroom": "kids_room",
        "television_room": "living_room",
        "tv_room": "living_room",
        "lounge": "living_room",
        "family_room": "living_room",
        "sitting_room": "living_room",
        "pantry_room": "kitchen",
        "pantry": "kitchen",
        "utility_room": "laundry_room",
        "laundry": "laundry_room",
        "closet": "storage_room",
        "storage": "storage_room",
        "lobby": "hall",
        "entrance_hall": "hall",
        "foyer": "hall",
        "hallway": "corridor",
        "washroom": "bathroom",
        "toilet": "restroom",
        "wc": "restroom",
        "powder_room": "restroom",
        "library": "study",
    },
}

_CAMEL = re.compile(r"(?<=[a-z0-9])(?=[A-Z])|(?<=[A-Z])(?=[A-Z][a-z])")
_SEPARATORS = re.compile(r"[\s\-_]+")
_NOT_LABEL = re.compile(r"[^\w]")
_INSTANCE = re.compile(r"_\d+$")


def singular(word: str) -> str:
    """One lower-case English word in the singular, by simple rules.

    Rules, in order: :data:`INVARIANT_WORDS` and :data:`IRREGULAR_PLURALS`; words ending
    in ``ss``, ``us``, ``is`` or of at most three letters are kept (glass, cactus,
    tennis, gas); ``-ies`` -> ``-y`` (berries -> berry, but pies -> pie); ``-xes``,
    ``-ches``, ``-shes``, ``-sses`` lose ``es`` (boxes -> box, benches -> bench);
    any other final ``s`` is dropped (cups -> cup, sofas -> sofa, stoves -> stove).
    """
    if word in INVARIANT_WORDS:
        return word
    if word in IRREGULAR_PLURALS:
        return IRREGULAR_PLURALS[word]
    if len(word) <= 3 or not word.endswith("s") or word.endswith(("ss", "us", "is")):
        return word
    if word.endswith("ies"):
        return word[:-3] + "y" if len(word) > 4 else word[:-1]
    if word.endswith(("xes", "ches", "shes", "sses")):
        return word[:-2]
    return word[:-1]


def clean_label(label: str) -> str:
    """A label's surface form: lower case, words joined by one ``_``, the last word singular.

    ``" Coffee-Tables "`` -> ``"coffee_table"``, ``"CounterTop"`` -> ``"counter_top"``. A trailing
    number is kept (``table_2``). Characters other than letters, digits and ``_`` are dropped, so a
    label cannot carry quotes or markup into a prompt.
    """
    words = [_NOT_LABEL.sub("", w) for w in _SEPARATORS.split(_CAMEL.sub("_", label.strip()).lower())]
    words = [w for w in words if w]
    last = len(words) - 1
    while last > 0 and words[last].isdigit():
        last -= 1
    if words:
        words[last] = singular(words[last])
    return "_".join(words)


def clean_labels(labels: Iterable[str]) -> tuple[str, ...]:
    """Labels in surface form (:func:`clean_label`), duplicates and :data:`NON_OBJECTS` dropped.

    The first occurrence keeps its place, so a detector's order survives.
    """
    seen: dict[str, None] = {}
    for label in labels:
        cleaned = clean_label(label)
        if cleaned and cleaned not in NON_OBJECTS:
            seen.setdefault(cleaned, None)
    return tuple(seen)


def normalise(label: str, kind: LabelKind) -> str:
    """The name of what ``label`` denotes: its surface form, no instance number, synonyms applied.

    ``"Refrigerators"`` -> ``"fridge"``, ``"kitchen_2"`` -> ``"kitchen"``, ``"Master Bedroom"`` ->
    ``"bedroom"`` (as a room).
    """
    name = _INSTANCE.sub("", clean_label(label))
    return SYNONYMS[kind].get(name, name)


def resolve(label: str, vocabulary: Collection[str], kind: LabelKind) -> str | None:
    """The word of ``vocabulary`` that ``label`` names, or None when it names none.

    The :func:`normalise`-d label itself if the vocabulary holds it; else, for a compound, its
    longest run of words that the vocabulary holds (each run normalised too), the leftmost among
    equally long ones: ``counter_stove`` -> ``counter``, ``pantry_shelf`` -> ``shelf``,
    ``kitchen_coffee_table`` -> ``coffee_table``.
    """
    name = normalise(label, kind)
    if name in vocabulary:
        return name
    words = name.split("_")
    for size in range(len(words) - 1, 0, -1):
        for start in range(len(words) - size + 1):
            part = normalise("_".join(words[start : start + size]), kind)
            if part in vocabulary:
                return part
    return None
