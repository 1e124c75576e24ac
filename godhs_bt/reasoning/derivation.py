"""How the offline prior's knowledge is derived from public annotations, as plain data in and out.

scripts/derive_prior.py runs :func:`derive` on the shared sources and writes the result to
godhs_bt/reasoning/data/; ``godhs-bt eval-reasoner --folds`` runs it in memory on part of the
annotators, so that a figure is never scored on the judgements it was derived from. Every source
label is named by :func:`godhs_bt.reasoning.labels.normalise`, the form queries are matched in.

Sources (each optional but Housekeep):

- Housekeep (MIT): per room and receptacle, each annotator's rank of an object (> 0 correctly placed,
  1 being the first choice within the room);
- ProcTHOR (Apache-2.0): ``placement-annotations.json`` (0 never / 1 sometimes / 2 typically, per
  object type, for kitchens, living rooms, bedrooms and bathrooms) and ``receptacles.json`` (the share
  ``p`` of a receptacle type's instances that held an object type in generated houses);
- ALFRED (MIT): which object types a receptacle type accepts (feasibility, not likelihood).

Carriers. An annotator's judgement scores 1/rank when positive, else 0 (the first choice counts most,
which is what a search needs first). An object's rate for a receptacle is the mean of these over its
judgements in every room holding the receptacle, shrunk towards the receptacle's base rate (its mean
over all objects) by empirical Bayes: a beta prior whose strength, in pseudo-judgements, is estimated
by the method of moments from how far the objects' rates spread beyond what chance gives (at most
MAX_STRENGTH). On Housekeep the spread is within chance, so the strength is MAX_STRENGTH: a receptacle's
base rate (how often people put things there at all) leads and an object's own evidence moves it only
where it is strong, which is what predicts other annotators best. ``in_room`` holds the rate per room
type, the room's own judgements shrunk towards the pooled rate with the same strength;
``likelihoods`` pools it over rooms and adds ProcTHOR's ``p`` and, for pairs ALFRED allows,
ALFRED_BONUS. A compound receptacle also counts for its last word when ProcTHOR or
ALFRED name that word as a receptacle and Housekeep does not (``bottom_cabinet`` and ``top_cabinet``
make ``cabinet``), and the catalogue's carrier models that no source names take the receptacles in
MODEL_SOURCES.
Catalogue item types no source names take the mean of the categories in ITEM_PROXIES.

Housekeep's rates are led by popularity, so they cannot tell a fridge's egg from a shelf's.
``curated`` holds the object-specific evidence of the curated sources: ProcTHOR's ``p`` plus
ALFRED_BONUS where ALFRED allows the pair, each object's row scaled to a best of 1, with the
catalogue's models taking the receptacle types of CURATED_MODELS and the catalogue's items that
AI2-THOR lacks the mean of their THOR_PROXIES. The prior adds it, weighted, to Housekeep's rates.

Rooms. Four room types have evidence of their own: ProcTHOR's annotation of the label (0, 1, 2 ->
0, 0.5, 1), or of its THOR_PROXIES (their mean), or, for a label neither names, the mean of those of
its carriers weighted by its raw Housekeep rate there times its lift (that rate over the mean
object's), or, for a receptacle, whether Housekeep has it in a room of that type. The other types
follow ROOM_RULE: dining_room the mean of kitchen and living_room; restroom as bathroom; kids_room
half the bedroom's value and half that times Housekeep's evidence for children's rooms (a child's
bedroom holds a child's things); study and office the larger of half the mean of living_room and
bedroom plus half Housekeep's evidence for home offices, and the best type's value times the
label's curated evidence on a desk (1 for the desk itself, the furniture that makes a study);
laundry_room, garage and storage_room half the best type's value times Housekeep's evidence for
utility rooms, garages and closets or storage rooms; corridor and hall FLAT_ROOM times the best
type's value (things are kept in passageways rarely, and alike). The desk's own row gives the four
base types half their value (ProcTHOR's homes have no studies, so its desks stand in bedrooms), and
the bathtub's gives a restroom nothing. ``defining`` lists, per room type, the catalogue's carrier
models that single it out (DEFINING_SHARE), which ``infer_room`` expects to see in a room of that
type; a bathroom's is its bath alone, which is what sets it apart from a restroom.
Housekeep's evidence for a room is the object's lift there (its share of positive judgements on
the room's receptacles over the mean object's) relative to its best room's. Each row sums to one.

Features. No data set covers them; the table follows the GODHS paper's examples (fridge: inside,
top; table: top, bottom; bathtub: top) and the catalogue's features per model.

The tables named here in capitals (the proxies, MODEL_SOURCES, CURATED_MODELS, the feature table,
the sources' citations) are in :mod:`godhs_bt.reasoning.prior_tables`; the method's own constants
are below.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Mapping, Sequence
from typing import Any

# The room types a home can have: the catalogue's, which every scene is checked against.
from godhs_bt.catalogue import ROOM_TYPES
from godhs_bt.reasoning.labels import normalise
from godhs_bt.reasoning.prior_tables import (
    ALFRED,
    BASE_ROOMS,
    BATH,
    CURATED_MODELS,
    DESK,
    FEATURE_THRESHOLD,
    FEATURES,
    GENERIC_CARRIERS,
    GENERIC_FEATURES,
    GENERIC_ROOMS,
    HOUSEKEEP,
    ITEM_PROXIES,
    MODEL_SOURCES,
    PROCTHOR_RECEPTACLES_SOURCE,
    PROCTHOR_ROOMS,
    PROCTHOR_ROOMS_SOURCE,
    THOR_PROXIES,
)

MAX_STRENGTH = 1000.0
ALFRED_BONUS = 0.02
FLAT_ROOM = 0.1
LEVELS = {0: 0.0, 1: 0.5, 2: 1.0}

# How the room types' likelihoods are made, as rooms.json states its method.
ROOM_RULE = (
    "kitchen, living_room, bedroom, bathroom: their own evidence (ProcTHOR's annotation 0/1/2 -> "
    "0/0.5/1, or the mean of its AI2-THOR proxies', else the mean over the label's carriers weighted "
    "by its raw Housekeep rate times lift, "
    "else for a "
    "receptacle whether Housekeep has it in such a room); dining_room: mean of kitchen and living_room; "
    "restroom: bathroom; kids_room: half bedroom, half bedroom times Housekeep's children's-room "
    "evidence; study, office: the larger of half the mean of living_room and bedroom plus half "
    "Housekeep's home-office evidence times the best of the four, and the best of the four times the "
    "label's curated evidence on a desk (1 for a desk); laundry_room, garage, "
    f"storage_room: half the best of the four times Housekeep's evidence for that room; corridor, hall: "
    f"{FLAT_ROOM} times the best of the four; the desk's own row halves the four base types, the "
    "bathtub's gives restroom nothing; Housekeep's evidence is the label's lift in the room (its "
    "share of positive judgements on the room's receptacles over the mean label's) over its best "
    "room's; each row normalised to sum to one"
)

# A carrier model defines the room types where its likelihood is within DEFINING_SHARE of its best,
# when it singles out at most DEFINING_TYPES of them and its best is at least DEFINING_LIFT times a
# flat row's (1 / the number of room types): a bed defines a bedroom, a shelf defines nothing.
DEFINING_SHARE = 0.9
DEFINING_TYPES = 3
DEFINING_LIFT = 2.0

Table = dict[str, dict[str, float]]


def derive(
    placements: Mapping[str, Any],
    annotators: Sequence[int] | None = None,
    procthor_annotations: Mapping[str, Mapping[str, Any]] | None = None,
    procthor_receptacles: Mapping[str, Mapping[str, Mapping[str, float]]] | None = None,
    alfred: Mapping[str, Sequence[str]] | None = None,
) -> dict[str, dict[str, Any]]:
    """The prior's tables, by file name (carriers.json, rooms.json, features.json).

    Args:
        placements: Housekeep's placements (``room_receptacles``, ``objects``, ``ranks``).
        annotators: which annotators' judgements to use (indices into each ``ranks[i][j]``); all
            when None.
        procthor_annotations: ProcTHOR's placement-annotations.json.
        procthor_receptacles: ProcTHOR's receptacles.json.
        alfred: ALFRED's ``receptacle_objects`` (receptacle type -> object types).
    """
    # Receptacle types the other sources name, which a compound Housekeep receptacle also counts for.
    heads = {normalise(r, "carrier") for r in (*(procthor_receptacles or {}), *(alfred or {}))}
    housekeep = _housekeep(placements, annotators, heads)
    pooled = _pooled(housekeep, procthor_receptacles or {}, alfred or {})
    # Rooms read an object's carriers from its unshrunk rates: the base rates carry no room signal.
    raw = housekeep.raw()
    _proxied(raw)
    curated = _curated(procthor_receptacles or {}, alfred or {})
    rooms = _rooms(housekeep, {**pooled, **raw}, procthor_annotations or {}, curated)
    sources = [HOUSEKEEP]
    if procthor_receptacles:
        sources.append(PROCTHOR_RECEPTACLES_SOURCE)
    if alfred:
        sources.append(ALFRED)
    # Rooms read a label's carriers, so they rest on the carriers' sources too.
    room_sources = sources + ([PROCTHOR_ROOMS_SOURCE] if procthor_annotations else [])
    used = (
        "all annotators" if annotators is None else f"annotators {', '.join(str(a + 1) for a in annotators)}"
    )
    carriers_file: dict[str, Any] = {
        "sources": sources,
        "method": (
            f"Housekeep ({used}): per judgement 1/rank if positive else 0; an object's mean per "
            "receptacle over its judgements, shrunk towards the receptacle's base rate by a beta prior "
            f"of {housekeep.strength():.1f} pseudo-judgements (method of moments on first choices, at "
            f"most {MAX_STRENGTH:g}); in_room per room type, shrunk towards the pooled rate with the "
            f"same strength; likelihoods pooled over rooms plus ProcTHOR's p plus {ALFRED_BONUS} where "
            "ALFRED allows the pair; curated: ProcTHOR's p plus the ALFRED bonus alone, each object's "
            "row scaled to a best of 1, catalogue items by their AI2-THOR proxies; labels normalised "
            "by godhs_bt.reasoning.labels; see "
            "godhs_bt/reasoning/derivation.py"
        ),
        "generic": [normalise(c, "carrier") for c in GENERIC_CARRIERS],
        "likelihoods": _rounded(pooled),
        "in_room": {room: _rounded(table) for room, table in sorted(housekeep.in_room.items())},
        "curated": _rounded(curated),
    }
    rooms_file: dict[str, Any] = {
        "sources": room_sources,
        "method": ROOM_RULE,
        "room_types": list(ROOM_TYPES),
        "generic": list(GENERIC_ROOMS),
        "likelihoods": _rounded(rooms),
        "defining": _defining(rooms),
    }
    features_file: dict[str, Any] = {
        "sources": [
            "hand-written after the GODHS paper's examples (fridge: inside, top; table: top, bottom; "
            "bathtub: top) and the features of each model in godhs_bt.catalogue; MIT, part of godhs-bt"
        ],
        "threshold": FEATURE_THRESHOLD,
        "generic": GENERIC_FEATURES,
        "likelihoods": {normalise(model, "carrier"): row for model, row in FEATURES.items()},
    }
    return {"carriers.json": carriers_file, "rooms.json": rooms_file, "features.json": features_file}


class _Housekeep:
    """Housekeep's judgements summed per (object, receptacle), pooled and per room type."""

    def __init__(self) -> None:
        self.score: dict[str, dict[str, float]] = defaultdict(lambda: defaultdict(float))
        self.count: dict[str, dict[str, int]] = defaultdict(lambda: defaultdict(int))
        # first choices per (object, receptacle): the Bernoulli judgements the prior strength is fit on
        self.first: dict[str, dict[str, float]] = defaultdict(lambda: defaultdict(float))
        self.room_score: dict[str, dict[str, dict[str, float]]] = defaultdict(
            lambda: defaultdict(lambda: defaultdict(float))
        )
        self.room_count: dict[str, dict[str, dict[str, int]]] = defaultdict(
            lambda: defaultdict(lambda: defaultdict(int))
        )
        # room type -> object -> (positive judgements, judgements) over the room's receptacles
        self.room_share: dict[str, dict[str, list[int]]] = defaultdict(lambda: defaultdict(lambda: [0, 0]))
        self.room_receptacles: dict[str, set[str]] = defaultdict(set)
        self.in_room: dict[str, Table] = {}

    def pooled(self) -> Table:
        """Each object's rate per receptacle over all rooms, shrunk towards the receptacle's base rate.

        The shrinkage is empirical Bayes: the prior strength is estimated from the spread of the
        rates over the objects (:func:`_prior_strength`).
        """
        base = _base_rates(self.score, self.count)
        strength = self.strength()
        return {
            obj: {c: (s + strength * base[c]) / (self.count[obj][c] + strength) for c, s in row.items()}
            for obj, row in self.score.items()
        }

    def strength(self) -> float:
        """The prior strength, fit on first choices (:func:`_prior_strength`)."""
        return _prior_strength(self.first, self.count)

    def raw(self) -> Table:
        """Each object's mean judgement score per receptacle over all rooms, unshrunk."""
        return {
            obj: {c: s / self.count[obj][c] for c, s in row.items() if self.count[obj][c]}
            for obj, row in self.score.items()
        }

    def per_room(self, pooled: Table, strength: float) -> dict[str, Table]:
        """Each object's rate per receptacle in each room type, shrunk towards its pooled rate.

        The room's own judgements of the object count against ``strength`` pseudo-judgements of the
        pooled rate, the prior strength of :meth:`pooled`.
        """
        return {
            room: {
                obj: {
                    c: (s + strength * pooled[obj][c]) / (self.room_count[room][obj][c] + strength)
                    for c, s in row.items()
                }
                for obj, row in table.items()
            }
            for room, table in self.room_score.items()
        }


def _base_rates(
    score: Mapping[str, Mapping[str, float]], count: Mapping[str, Mapping[str, int]]
) -> dict[str, float]:
    """Each receptacle's rate over all objects' judgements."""
    total: dict[str, float] = defaultdict(float)
    judged: dict[str, int] = defaultdict(int)
    for obj, row in score.items():
        for c, s in row.items():
            total[c] += s
            judged[c] += count[obj][c]
    return {c: total[c] / judged[c] if judged[c] else 0.0 for c in total}


def _prior_strength(
    first: Mapping[str, Mapping[str, float]], count: Mapping[str, Mapping[str, int]]
) -> float:
    """A beta prior's pseudo-judgements, by the method of moments over every (object, receptacle).

    Fit on first choices, which are Bernoulli judgements (chance gives a rate of mean m over n
    judgements the variance m (1 - m) / n): the spread of the objects' first-choice rates beyond
    chance is the spread of the true rates; the less of it, the more an object's own rate is noise
    and the more it is shrunk towards the receptacle's base rate (MAX_STRENGTH when chance explains
    all of it).
    """
    base = _base_rates(first, count)
    spread = chance = prior = 0.0
    for obj, row in first.items():
        for c, hits in row.items():
            n, m = count[obj][c], base[c]
            if n:
                spread += (hits / n - m) ** 2
                chance += m * (1 - m) / n
                prior += m * (1 - m)
    if spread <= chance:
        return MAX_STRENGTH
    return min(max(prior / (spread - chance) - 1, 1.0), MAX_STRENGTH)


def _keys(room: str, receptacle: str, receptacles: set[str], heads: set[str]) -> list[str]:
    """The carrier names one Housekeep receptacle counts for (itself, its head word, catalogue models)."""
    name = normalise(receptacle, "carrier")
    keys = [name]
    head = name.rsplit("_", 1)[-1]
    if head != name and head not in receptacles and head in heads:
        keys.append(head)
    keys += [m for m, srcs in MODEL_SOURCES.items() if f"{room}|{receptacle}" in srcs or receptacle in srcs]
    return keys


def _housekeep(
    placements: Mapping[str, Any], annotators: Sequence[int] | None, heads: set[str]
) -> _Housekeep:
    pairs = [str(p).partition("|")[::2] for p in placements["room_receptacles"]]
    receptacles = {normalise(r, "carrier") for _, r in pairs}
    counts = _Housekeep()
    objects = [normalise(o, "object") for o in placements["objects"]]
    for i, (room, receptacle) in enumerate(pairs):
        room_type = normalise(room, "room")
        keys = _keys(room, receptacle, receptacles, heads)
        counts.room_receptacles[room_type].update(keys)
        for j, obj in enumerate(objects):
            votes = placements["ranks"][i][j]
            chosen = [votes[a] for a in annotators] if annotators is not None else list(votes)
            score = sum(1.0 / v for v in chosen if v > 0)
            share = counts.room_share[room_type][obj]
            share[0] += sum(v > 0 for v in chosen)
            share[1] += len(chosen)
            for key in keys:
                counts.score[obj][key] += score
                counts.count[obj][key] += len(chosen)
                counts.first[obj][key] += sum(v == 1 for v in chosen)
                counts.room_score[room_type][obj][key] += score
                counts.room_count[room_type][obj][key] += len(chosen)
    counts.in_room = counts.per_room(counts.pooled(), counts.strength())
    return counts


def _pooled(
    housekeep: _Housekeep,
    procthor: Mapping[str, Mapping[str, Mapping[str, float]]],
    alfred: Mapping[str, Sequence[str]],
) -> Table:
    table: Table = defaultdict(dict, housekeep.pooled())
    for receptacle, held in procthor.items():
        carrier = normalise(receptacle, "carrier")
        for obj_type, stats in held.items():
            row = table[normalise(obj_type, "object")]
            row[carrier] = row.get(carrier, 0.0) + float(stats["p"])
    for receptacle, obj_types in alfred.items():
        carrier = normalise(receptacle, "carrier")
        for obj_type in obj_types:
            row = table[normalise(obj_type, "object")]
            row[carrier] = row.get(carrier, 0.0) + ALFRED_BONUS
    _proxied(table)
    return dict(table)


def _curated(
    procthor: Mapping[str, Mapping[str, Mapping[str, float]]], alfred: Mapping[str, Sequence[str]]
) -> Table:
    """Object-specific carrier evidence from the curated sources, each row scaled to a best of 1.

    ProcTHOR's ``p`` of the pair plus ALFRED_BONUS where ALFRED allows it, for every receptacle type
    they name, for the catalogue models of CURATED_MODELS (the best of their receptacle types) and for
    the items of THOR_PROXIES (the mean over the proxies). Unlike Housekeep's rates, these set an
    object apart: an egg's best receptacle is the fridge, a pillow's the bed.
    """
    raw: Table = defaultdict(dict)
    for receptacle, held in procthor.items():
        for obj_type, stats in held.items():
            row = raw[obj_type]
            row[receptacle] = row.get(receptacle, 0.0) + float(stats["p"])
    for receptacle, obj_types in alfred.items():
        for obj_type in obj_types:
            row = raw[obj_type]
            row[receptacle] = row.get(receptacle, 0.0) + ALFRED_BONUS
    named: Table = defaultdict(dict)
    for obj_type, row in raw.items():
        # Types that name one thing (ToiletPaper, ToiletPaperRoll) keep the best of their evidence.
        out = named[normalise(obj_type, "object")]
        pairs = [(normalise(r, "carrier"), v) for r, v in row.items()]
        for model, receptacles in CURATED_MODELS.items():
            values = [row[r] for r in receptacles if r in row]
            if values:
                pairs.append((normalise(model, "carrier"), max(values)))
        for carrier, value in pairs:
            out[carrier] = max(out.get(carrier, 0.0), value)
    for item, proxies in THOR_PROXIES.items():
        rows = [named[normalise(p, "object")] for p in proxies if normalise(p, "object") in named]
        if rows and normalise(item, "object") not in named:
            keys = sorted({k for row in rows for k in row})
            named[normalise(item, "object")] = {k: sum(r.get(k, 0.0) for r in rows) / len(rows) for k in keys}
    return {obj: {k: v / max(row.values()) for k, v in row.items()} for obj, row in named.items() if row}


def _proxied(table: Table) -> None:
    for item, proxies in ITEM_PROXIES.items():
        present = [normalise(p, "object") for p in proxies if normalise(p, "object") in table]
        if normalise(item, "object") in table or not present:
            continue
        keys = sorted({k for p in present for k in table[p]})
        table[normalise(item, "object")] = {
            k: sum(table[p].get(k, 0.0) for p in present) / len(present) for k in keys
        }


def _rooms(
    housekeep: _Housekeep, pooled: Table, annotations: Mapping[str, Mapping[str, Any]], curated: Table
) -> Table:
    own: dict[str, dict[str, float]] = {}
    for field, room_type in PROCTHOR_ROOMS.items():
        for obj_type, level in annotations.get(field, {}).items():
            if level is not None:
                own.setdefault(normalise(obj_type, "object"), {})[room_type] = LEVELS[int(level)]
    for item, proxies in THOR_PROXIES.items():
        rows = [own[normalise(p, "object")] for p in proxies if normalise(p, "object") in own]
        if rows and normalise(item, "object") not in own:
            own[normalise(item, "object")] = {
                t: sum(r.get(t, 0.0) for r in rows) / len(rows) for t in BASE_ROOMS
            }
    held = {
        c: {t: float(c in housekeep.room_receptacles.get(t, ())) for t in BASE_ROOMS}
        for c in set().union(*housekeep.room_receptacles.values())
    }
    labels = sorted(set(pooled) | set(own) | set(held))
    mean = {
        c: sum(row.get(c, 0.0) for row in pooled.values()) / len(pooled)
        for c in set().union(*pooled.values())
    }
    rooms: Table = {}
    for label in labels:
        # An annotation of all zeros (ProcTHOR's Sink: sinks are placed as part of counters there)
        # says nothing of the label's rooms: the next source speaks.
        annotated = own.get(label) if any(own.get(label, {}).values()) else None
        base = annotated or _via_carriers(pooled.get(label, {}), mean, own, held) or held.get(label)
        if not base or not any(base.values()):
            continue
        evidence = _housekeep_evidence(housekeep, label)
        # A desk is what makes a study: its own evidence there is whole.
        desk = 1.0 if label == DESK else curated.get(label, {}).get(DESK, 0.0)
        rooms[label] = _by_rule(base, evidence, desk, label)
    return rooms


def _via_carriers(
    row: Mapping[str, float],
    mean: Mapping[str, float],
    own: Mapping[str, Mapping[str, float]],
    held: Mapping[str, Mapping[str, float]],
) -> dict[str, float] | None:
    """The four base rooms' evidence of a label from its carriers, weighted by score times lift.

    The lift (the label's score over the mean label's) keeps carriers that hold everything, which
    every room has, from outvoting the few that set the label apart (an orange: fridge, not shelf).
    """
    # ProcTHOR's annotated carriers say which room they stand in; Housekeep's presence of a
    # receptacle in a room is near flat (cabinets and shelves are everywhere), so it only serves
    # when no annotated carrier holds the label.
    for rooms_of in (own, held):
        total = dict.fromkeys(BASE_ROOMS, 0.0)
        weight = 0.0
        for carrier, score in row.items():
            rooms = rooms_of.get(carrier)
            lift = score / mean[carrier] if mean.get(carrier) else 0.0
            if rooms and lift > 1.0:
                weight += score * lift
                for t in BASE_ROOMS:
                    total[t] += score * lift * rooms.get(t, 0.0)
        if weight:
            return {t: v / weight for t, v in total.items()}
    return None


def _housekeep_evidence(housekeep: _Housekeep, label: str) -> dict[str, float]:
    """The label's lift per room type, relative to its best room's (0 to 1).

    The lift is its share of positive judgements on the room's receptacles over the mean label's,
    so that a room of all-purpose storage (a garage's shelves) does not claim every object.
    """
    lifts = {}
    for room, by_obj in housekeep.room_share.items():
        if label in by_obj and by_obj[label][1]:
            mean = sum(pos / n for pos, n in by_obj.values() if n) / len(by_obj)
            lifts[room] = by_obj[label][0] / by_obj[label][1] / mean if mean else 0.0
    if not lifts:
        lifts = {room: float(label in recs) for room, recs in housekeep.room_receptacles.items()}
    best = max(lifts.values(), default=0.0)
    return {room: lift / best for room, lift in lifts.items()} if best else {}


def _by_rule(
    base: Mapping[str, float], evidence: Mapping[str, float], desk: float, label: str = ""
) -> dict[str, float]:
    """Every room type's likelihood from the four base types and Housekeep's evidence (ROOM_RULE).

    ``desk`` is the label's curated evidence on a desk over its best receptacle's (0 to 1).
    """
    kitchen, living, bedroom, bathroom = (base.get(t, 0.0) for t in BASE_ROOMS)
    best = max(kitchen, living, bedroom, bathroom)
    if label == DESK:
        # ProcTHOR's homes have no studies, so it puts their desks in bedrooms and living rooms; in a
        # home with a study, the desk is the study's. The base types keep half.
        kitchen, living, bedroom, bathroom = (v / 2 for v in (kitchen, living, bedroom, bathroom))
    room = {"kitchen": kitchen, "living_room": living, "bedroom": bedroom, "bathroom": bathroom}
    room["dining_room"] = (kitchen + living) / 2
    # A restroom is a toilet and a basin: no bath.
    room["restroom"] = 0.0 if label == BATH else bathroom
    room["kids_room"] = 0.5 * bedroom + 0.5 * bedroom * evidence.get("kids_room", 0.0)
    for t in ("study", "office"):
        shared = 0.5 * (living + bedroom) / 2 + 0.5 * best * evidence.get("office", 0.0)
        room[t] = max(shared, best * desk)
    for t in ("laundry_room", "garage", "storage_room"):
        room[t] = 0.5 * best * evidence.get(t, 0.0)
    room["corridor"] = room["hall"] = FLAT_ROOM * best
    norm = sum(room.values()) or 1.0
    return {t: room[t] / norm for t in ROOM_TYPES}


def _defining(rooms: Table) -> dict[str, list[str]]:
    """Per room type, the catalogue's carrier models that define it (see DEFINING_SHARE).

    ``infer_room`` reads a room in which none of its type's defining furniture was seen as unlikely
    of that type: a room with a desk and no bed is a study before it is a bedroom.
    """
    from godhs_bt.catalogue import MODELS

    defining: dict[str, list[str]] = {}
    for model in sorted({normalise(m, "carrier") for m in MODELS}):
        row = rooms.get(model)
        if not row:
            continue
        best = max(row.values())
        types = [t for t, v in row.items() if v >= DEFINING_SHARE * best]
        if best >= DEFINING_LIFT / len(ROOM_TYPES) and len(types) <= DEFINING_TYPES:
            for room_type in types:
                defining.setdefault(room_type, []).append(model)
    # A restroom is a bathroom without a bath (ROOM_RULE): what the two share (a toilet, a basin)
    # cannot tell them apart, so a bathroom is defined by its bath alone, and a room with a toilet
    # and no bath seen reads as a restroom first.
    if BATH in defining.get("bathroom", ()):
        defining["bathroom"] = [BATH]
    return {t: defining[t] for t in ROOM_TYPES if t in defining}


def _rounded(table: Mapping[str, Mapping[str, float]]) -> dict[str, dict[str, float]]:
    """Rows sorted by name, entries by descending value, to 4 decimals, zeros dropped."""
    out = {}
    for label, row in sorted(table.items()):
        kept = {
            k: round(v, 4) for k, v in sorted(row.items(), key=lambda kv: (-kv[1], kv[0])) if round(v, 4) > 0
        }
        if kept:
            out[label] = kept
    return out
