"""Regenerate the offline prior's data files in godhs_bt/reasoning/data/ from the source annotations.

The package ships the derived files; this script is how they were made, and a test checks that running
it reproduces them byte for byte. DATA is a folder holding housekeep/placements.json (Housekeep's
placement annotations in JSON, MIT) and alfred/. Usage:

    python scripts/derive_prior.py --data DATA [--out godhs_bt/reasoning/data]

Carriers: Housekeep annotators said, per room, on which receptacles an object is correctly placed
(rank > 0). An object's likelihood for a receptacle is the share of positive judgements over every room
holding that receptacle, shrunk towards zero by SHRINK pseudo-judgements so that a receptacle seen in one
room by five annotators does not outweigh one seen in ten rooms. Housekeep receptacle names are mapped
onto the catalogue's carrier models (RECEPTACLE_TO_MODEL; a model takes the best of its sources); the
others (oven, microwave, ...) keep their Housekeep names.

Rooms: the AI2-THOR object-type table (share of kitchens, living rooms, bedrooms and bathrooms holding
each type) could not be read in full, so room likelihoods are derived from Housekeep alone: an object's
score for a room is its mean lift (positive share over the mean object's) on the receptacles the room
holds, which keeps rooms of all-purpose storage from winning; a carrier's
score for a room is whether the room holds it. Housekeep rooms are mapped onto the catalogue's room types
by ROOM_TO_TYPES. Both are normalised to sum to one per object.

Features: no data set covers them; the table follows the GODHS paper's examples (fridge: inside, top;
table: top, bottom; bathtub: top) and the catalogue's features per model.

Catalogue item types that Housekeep lacks borrow the mean of the Housekeep categories in ITEM_PROXIES.
"""

from __future__ import annotations

import argparse
import json
import shutil
from collections import defaultdict
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
SHRINK = 5

# Housekeep receptacle -> catalogue carrier model. Room-specific entries ("room|receptacle") win.
RECEPTACLE_TO_MODEL = {
    "table": "table",
    "console_table": "table",
    "coffee_table": "coffee_table",
    "counter": "counter",
    "bottom_cabinet": "kitchen_cabinet",
    "top_cabinet": "kitchen_cabinet",
    "fridge": "fridge",
    "shelf": "shelf",
    "bed": "bed",
    "sofa": "sofa",
    "sofa_chair": "sofa",
    "chair": "chair",
    "office_chair": "chair",
    "stool": "chair",
    "chest": "dresser",
    "bathtub": "bathtub",
    "sink": "sink",
    "toilet": "toilet",
    "home_office|table": "desk",
    "bedroom|table": "desk",
    "bedroom|bottom_cabinet": "nightstand",
    "living_room|bottom_cabinet": "tv_stand",
    "television_room|bottom_cabinet": "tv_stand",
    "closet|bottom_cabinet": "wardrobe",
    "closet|shelf": "wardrobe",
}

# Housekeep room -> catalogue room types (a type takes the mean of its sources).
ROOM_TO_TYPES = {
    "bathroom": ("bathroom", "restroom"),
    "bedroom": ("bedroom",),
    "childs_room": ("kids_room",),
    "playroom": ("kids_room",),
    "closet": ("storage_room",),
    "corridor": ("corridor", "hall"),
    "lobby": ("hall",),
    "dining_room": ("dining_room",),
    "home_office": ("study", "office"),
    "kitchen": ("kitchen",),
    "pantry_room": ("kitchen",),
    "living_room": ("living_room",),
    "television_room": ("living_room",),
    "storage_room": ("storage_room",),
    "utility_room": ("laundry_room",),
    "garage": ("garage",),
}

# Catalogue item types absent from Housekeep -> the Housekeep categories closest in where they are kept.
ITEM_PROXIES = {
    "milk": ("sparkling_water", "chocolate_milk_pods"),
    "egg_carton": ("strawberry", "sparkling_water"),
    "bottle": ("water_bottle",),
    "pot": ("dutch_oven", "saute_pan", "pressure_cooker"),
    "blanket": ("cushion", "bath_sheet"),
    "shirt": ("hat", "cloth"),
    "soap": ("soap_dish", "soap_dispenser"),
    "toothbrush": ("electric_toothbrush", "toothbrush_holder"),
    "toilet_paper": ("washcloth", "tampons"),
    "shampoo": ("hair_conditioner",),
    "phone": ("tablet", "phone_stand"),
    "keys": ("padlock", "usb_drive"),
    "wallet": ("handbag",),
    "glasses": ("magnifying_glass", "headphones"),
    "pen": ("large_marker", "crayon"),
    "notebook": ("folder", "book"),
    "toy": ("stuffed_toy", "toy_vehicle"),
    "candle": ("candle_holder",),
    "basket": ("easter_basket", "storage_bin"),
    "bag": ("handbag", "backpack"),
    "hairdryer": ("hair_dryer",),
    "cheese": ("butter_dish", "strawberry"),
    "butter": ("butter_dish",),
    "tomato": ("strawberry", "peach"),
    "bread": ("snack_cake", "donut"),
    "spray_bottle": ("bleach_cleanser",),
}

# Where on a carrier to look, per catalogue model (GODHS paper examples; catalogue features).
FEATURES = {
    "table": {"top": 0.9, "bottom": 0.4},
    "coffee_table": {"top": 0.9, "bottom": 0.4},
    "counter": {"top": 0.9, "inside": 0.6, "sides": 0.1},
    "kitchen_cabinet": {"inside": 0.9, "top": 0.5, "sides": 0.1},
    "fridge": {"inside": 0.9, "top": 0.4, "sides": 0.1},
    "shelf": {"inside": 0.9, "top": 0.5, "sides": 0.1},
    "wardrobe": {"inside": 0.9, "top": 0.3},
    "bed": {"top": 0.9, "bottom": 0.4, "sides": 0.3},
    "sofa": {"top": 0.9, "bottom": 0.3, "sides": 0.3},
    "desk": {"top": 0.9, "bottom": 0.3},
    "nightstand": {"top": 0.9, "inside": 0.6},
    "tv_stand": {"top": 0.8, "inside": 0.6},
    "bathtub": {"top": 0.9, "sides": 0.1},
    "sink": {"top": 0.9},
    "toilet": {"top": 0.8, "sides": 0.2},
    "chair": {"top": 0.9, "bottom": 0.3},
    "dresser": {"top": 0.8, "inside": 0.8},
}

# Labels other components or people use for the same carriers.
CARRIER_ALIASES = {
    "refrigerator": "fridge",
    "cabinet": "kitchen_cabinet",
    "cupboard": "kitchen_cabinet",
    "countertop": "counter",
    "dining_table": "table",
    "side_table": "nightstand",
    "armchair": "sofa",
    "couch": "sofa",
    "bookshelf": "shelf",
    "closet": "wardrobe",
    "tub": "bathtub",
    "chest_of_drawers": "dresser",
    "television_stand": "tv_stand",
}

GENERIC_CARRIERS = ("table", "counter", "shelf", "kitchen_cabinet", "desk", "coffee_table", "sofa", "bed")
GENERIC_ROOMS = ("living_room", "kitchen", "bedroom", "dining_room", "study", "office", "bathroom")
GENERIC_FEATURES = {"top": 0.8, "inside": 0.5, "bottom": 0.3, "sides": 0.2}
FEATURE_THRESHOLD = 0.25

HOUSEKEEP_SOURCE = (
    "Housekeep (Kant et al., 'Housekeep: Tidying Virtual Households using Commonsense Reasoning', "
    "ECCV 2022), human placement annotations (annotators 1-5 of 10), "
    "file cos_eor/scripts/orm/amt_data/data.npy of its repository; "
    "derived by scripts/derive_prior.py"
)
HOUSEKEEP_LICENSE = "MIT (Copyright (c) 2022, Yash Kant and Others); see HOUSEKEEP_LICENSE beside this file"


def _round(table: dict[str, dict[str, float]]) -> dict[str, dict[str, float]]:
    return {
        obj: {k: round(v, 4) for k, v in sorted(row.items(), key=lambda kv: (-kv[1], kv[0])) if v > 0}
        for obj, row in sorted(table.items())
    }


def _proxied(table: dict[str, dict[str, float]]) -> None:
    for item, proxies in ITEM_PROXIES.items():
        keys = sorted({k for p in proxies for k in table[p]})
        table[item] = {k: sum(table[p].get(k, 0.0) for p in proxies) / len(proxies) for k in keys}


def derive(data: Path) -> dict[str, dict[str, object]]:
    """Build the three data files' contents from the shared data folder."""
    placements = json.loads((data / "housekeep" / "placements.json").read_text())
    pairs = [tuple(rr.split("|")) for rr in placements["room_receptacles"]]
    objects: list[str] = placements["objects"]

    carriers: dict[str, dict[str, float]] = {}
    rooms: dict[str, dict[str, float]] = {}
    room_receptacles: dict[str, set[str]] = defaultdict(set)
    for room, rec in pairs:
        room_receptacles[room].add(rec)

    def key(room: str, rec: str) -> str:
        return RECEPTACLE_TO_MODEL.get(f"{room}|{rec}", RECEPTACLE_TO_MODEL.get(rec, rec))

    pooled: dict[str, dict[str, float]] = {}
    for j, obj in enumerate(objects):
        positive: dict[str, int] = defaultdict(int)
        total: dict[str, int] = defaultdict(int)
        for i, (room, rec) in enumerate(pairs):
            votes = placements["ranks"][i][j]
            positive[key(room, rec)] += sum(r > 0 for r in votes)
            total[key(room, rec)] += len(votes)
        carriers[obj] = {k: positive[k] / (total[k] + SHRINK) for k in total}
        cells = {
            (room, rec): sum(r > 0 for r in placements["ranks"][i][j]) for i, (room, rec) in enumerate(pairs)
        }
        pooled[obj] = {f"{room}|{rec}": float(n) for (room, rec), n in cells.items()}
    # Rooms: an object's lift on each receptacle (its positive share over the mean object's), averaged
    # over the receptacles a room holds; the lift keeps rooms full of all-purpose storage from winning.
    mean_cell = {rr: sum(pooled[o][rr] for o in objects) / len(objects) for rr in pooled[objects[0]]}
    for obj in objects:
        by_type: dict[str, list[float]] = defaultdict(list)
        for room, recs in room_receptacles.items():
            lifts = [
                pooled[obj][f"{room}|{r}"] / mean_cell[f"{room}|{r}"]
                for r in recs
                if mean_cell[f"{room}|{r}"]
            ]
            for room_type in ROOM_TO_TYPES.get(room, ()):
                by_type[room_type].append(sum(lifts) / len(lifts) if lifts else 0.0)
        rooms[obj] = {t: sum(v) / len(v) for t, v in by_type.items()}
    _proxied(carriers)
    _proxied(rooms)
    # Furniture seen in a room says which room it is: which Housekeep rooms hold each carrier.
    for model in FEATURES:
        sources = [(room, rec) for room, rec in pairs if key(room, rec) == model]
        by_type = defaultdict(list)
        for room in room_receptacles:
            held = float(any(src_room == room for src_room, _ in sources))
            for room_type in ROOM_TO_TYPES.get(room, ()):
                by_type[room_type].append(held)
        rooms.setdefault(model, {t: sum(v) / len(v) for t, v in by_type.items()})
    for obj, row in rooms.items():
        norm = sum(row.values()) or 1.0
        rooms[obj] = {k: v / norm for k, v in row.items()}

    carrier_file: dict[str, object] = {
        "source": HOUSEKEEP_SOURCE,
        "license": HOUSEKEEP_LICENSE,
        "method": (
            "share of positive (correctly placed) judgements over all rooms holding the receptacle, "
            f"positives / (judgements + {SHRINK}); Housekeep receptacles mapped onto catalogue carrier "
            "models (best source wins); catalogue items absent from Housekeep take the mean of proxy "
            "categories (see scripts/derive_prior.py)"
        ),
        "aliases": dict(sorted(CARRIER_ALIASES.items())),
        "generic": list(GENERIC_CARRIERS),
        "likelihoods": _round(carriers),
    }
    room_file: dict[str, object] = {
        "source": HOUSEKEEP_SOURCE
        + " (the AI2-THOR object-type table of scene-type occurrences could not be read in full)",
        "license": HOUSEKEEP_LICENSE,
        "method": (
            "derived from Housekeep's room_receptacles combined with the carrier likelihoods: an object's "
            "score for a room is its mean lift (positive share over the mean object's) on the receptacles "
            "the room holds; "
            "a carrier's score is whether the room holds it; Housekeep rooms mapped onto catalogue room "
            "types; normalised to sum to one per object. Housekeep says little about rooms: a weak prior"
        ),
        "generic": list(GENERIC_ROOMS),
        "likelihoods": _round(rooms),
    }
    feature_file: dict[str, object] = {
        "source": (
            "hand-written after the GODHS paper's examples (fridge: inside, top; table: top, bottom; "
            "bathtub: top) and the features of each model in godhs_bt.sim.catalogue"
        ),
        "license": "MIT, part of godhs-bt",
        "threshold": FEATURE_THRESHOLD,
        "generic": GENERIC_FEATURES,
        "likelihoods": FEATURES,
    }
    return {"carriers.json": carrier_file, "rooms.json": room_file, "features.json": feature_file}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, required=True, help="folder holding housekeep/placements.json")
    parser.add_argument("--out", type=Path, default=REPO / "godhs_bt" / "reasoning" / "data")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    for name, content in derive(args.data).items():
        (args.out / name).write_text(json.dumps(content, indent=1, ensure_ascii=False) + "\n")
    shutil.copyfile(args.data / "housekeep" / "LICENSE", args.out / "HOUSEKEEP_LICENSE")


if __name__ == "__main__":
    main()
