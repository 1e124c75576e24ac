"""The offline prior backend: answers every query from likelihood tables, with no network.

It is the default when no language model is available and the baseline the models are compared with, so
it must be deterministic, fast (the tables load once, lazily) and never fail on a label it does not know.
The shipped tables are in godhs_bt/reasoning/data/, made by scripts/derive_prior.py with
:mod:`godhs_bt.reasoning.derivation` (which documents the method and the sources, each with its licence
beside the data):

- carriers.json: carrier likelihood per object category, pooled over rooms (``likelihoods``) and per
  room type (``in_room``: Housekeep's room|receptacle judgements), from Housekeep, ProcTHOR and ALFRED,
  and the object-specific evidence of ProcTHOR and ALFRED alone (``curated``, a best of 1 per object);
- rooms.json: likelihood of every room type of the catalogue per object category and per carrier,
  and the carrier models that define each room type (``defining``: a bed for a bedroom);
- features.json: feature likelihood per carrier model; a feature is selected when its likelihood
  exceeds the file's threshold.

Every label is matched to the tables' vocabulary by :func:`godhs_bt.reasoning.labels.resolve`. A
target the tables have no evidence for is ranked with the evidence of the known things it is most
like (:meth:`Knowledge.evidence`): the names the scene says it is kept like (``query.target_like``),
else the lexicon's nearest names (:mod:`godhs_bt.reasoning.lexicon`: synonyms, hypernyms, hyponyms
and siblings, each weighted by its similarity), else, for a compound the lexicon lacks, its known
head, else the catalogue's things of its group (``query.target_category``: clothes, tools), else
every known thing alike (where things in general are kept); the reply's note names the proxies. A
carrier is scored by its Housekeep rate in the context of ``query.room`` (when the tables know that
room) plus CURATED_WEIGHT times its curated evidence, the pooled rate plus the same breaking ties. A
room of ``sort_rooms`` is scored by its type's likelihood, raised by the curated evidence for the
target summed over the furniture ``query.room_objects`` lists there (FURNITURE_WEIGHT). Rankings
put, in order: known plausible candidates (by score, then the generic order, then as given),
candidates that match nothing, known implausible ones, and last those in ``query.searched``,
searched already in vain.
``classify_carriers`` keeps the plausible ones and those that match nothing (a carrier model only a
scene declares), and drops the rest.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import cache
from importlib import resources
from typing import Any

from godhs_bt.reasoning.labels import LabelKind, clean_label, normalise, resolve
from godhs_bt.reasoning.query import Query, Reply, Request

# Below this a room likelihood counts as "no evidence" in infer_room's product, so one odd object
# cannot veto a room the others point at.
_ROOM_FLOOR = 0.01
# The factor for a room type none of whose defining furniture (rooms.json "defining") was seen.
_UNDEFINED = 0.25
TABLES = ("carriers.json", "rooms.json", "features.json")
# How much the curated, object-specific carrier evidence (best receptacle 1) counts beside Housekeep's
# rates (0.1 to 0.45, led by how often people put anything there): enough that the fridge leads for
# an egg, little enough that Housekeep's order stands among carriers the curated sources rate alike.
CURATED_WEIGHT = 0.5
# How much the furniture seen in a room raises its likelihood for sort_rooms: the room type's
# likelihood is multiplied by 1 + this times the curated evidence summed over that furniture.
FURNITURE_WEIGHT = 1.0
# Lexicon proxies for a target without evidence: at most this many, each at least PROXY_FLOOR
# similar and within PROXY_SPREAD of the most similar, so that a name WordNet puts beside one known
# thing (sneaker -> shoe) takes that thing's evidence alone, and one among several kin (yogurt ->
# milk, cheese, butter) takes theirs together; below the floor, kinship is too remote to say where a
# thing is kept (a charger and a comb are both "devices").
PROXY_LIMIT = 5
PROXY_FLOOR = 0.65
PROXY_SPREAD = 0.15
# A compound whose modifier names a room or a piece of furniture says where it is kept (a kitchen
# towel, a bath sheet, a desk lamp, toilet paper): a named room's likelihood is raised by
# PLACE_WEIGHT times the likeliest candidate room's, and a named carrier counts PLACE_WEIGHT times
# as the curated sources' best receptacle does. Only for a name without evidence of its own, whose
# own rows would say it already.
PLACE_WEIGHT = 1.0


@dataclass(frozen=True)
class Evidence:
    """The known object names whose evidence a target is ranked with, and how.

    Attributes:
        names: (known name, weight) pairs; weights are relative (they are normalised when mixed).
        how: ``known`` (the tables' own name), ``like`` (the scene's hints), ``lexicon`` (the
            lexicon's nearest names), ``compound`` (the known head of a compound name the lexicon
            lacks), ``category`` (the catalogue's things of the group the class list gives) or
            ``base`` (nothing like it: every known name alike, where things in general are kept).
        relations: per proxy, its relation to the target in the lexicon (``lexicon`` only).
    """

    names: tuple[tuple[str, float], ...]
    how: str
    relations: tuple[str, ...] = ()

    def note(self, target: str) -> str | None:
        """The reply's note: the proxies used, or None when the target is known."""
        if self.how == "known":
            return None
        if self.how == "base":
            count = len(self.names)
            return f"no evidence for {target} nor anything like it: where the {count} known things are kept"
        parts = [
            f"{name} {weight:.2f}" + (f" ({self.relations[i]})" if self.relations else "")
            for i, (name, weight) in enumerate(self.names)
        ]
        return f"evidence for {target} by proxy ({self.how}): {', '.join(parts)}"


class Knowledge:
    """The prior's tables and their vocabulary; label lookups are memoised.

    Args:
        tables: the contents of carriers.json, rooms.json and features.json, by file name (as
            :func:`godhs_bt.reasoning.derivation.derive` returns them).
    """

    def __init__(self, tables: Mapping[str, Mapping[str, Any]]) -> None:
        self.carriers: Mapping[str, Any] = tables["carriers.json"]
        self.rooms: Mapping[str, Any] = tables["rooms.json"]
        self.features: Mapping[str, Any] = tables["features.json"]
        likelihoods = self.carriers["likelihoods"]
        in_room = self.carriers["in_room"]
        self.vocabulary: dict[LabelKind, frozenset[str]] = {
            "object": frozenset(likelihoods) | frozenset(self.rooms["likelihoods"]),
            "carrier": frozenset(c for row in likelihoods.values() for c in row)
            | frozenset(self.features["likelihoods"])
            | frozenset(self.carriers["generic"]),
            "room": frozenset(self.rooms["room_types"]) | frozenset(in_room),
        }
        self._resolved: dict[tuple[str, LabelKind], str | None] = {}
        self._evidence: dict[tuple[str, tuple[str, ...], str | None], Evidence] = {}
        self._mixed: dict[tuple[int, Evidence], dict[str, float]] = {}
        self._places: dict[str, tuple[frozenset[str], frozenset[str]]] = {}
        # The object names with evidence of both kinds, carriers and rooms: what a proxy may be.
        self.evidenced = frozenset(likelihoods) & frozenset(self.rooms["likelihoods"])

    def resolve(self, label: str, kind: LabelKind) -> str | None:
        """The vocabulary word ``label`` names as a ``kind``, or None; a room name also by the
        lexicon (:func:`godhs_bt.reasoning.phrases.resolve_room_type`: a larder is a storage room)."""
        key = (label, kind)
        if key not in self._resolved:
            if kind == "room":
                from godhs_bt.reasoning.phrases import resolve_room_type

                self._resolved[key] = resolve_room_type(label, self.vocabulary[kind])[0]
            else:
                self._resolved[key] = resolve(label, self.vocabulary[kind], kind)
        return self._resolved[key]

    def resolve_any(self, label: str) -> str | None:
        """The vocabulary word ``label`` names as an object, else as a carrier, or None."""
        return self.resolve(label, "object") or self.resolve(label, "carrier")

    def evidence(self, target: str, like: tuple[str, ...] = (), category: str | None = None) -> Evidence:
        """The known names whose evidence ranks ``target`` (see the module docstring), memoised."""
        key = (target, like, category)
        if key not in self._evidence:
            self._evidence[key] = self._find_evidence(target, like, category)
        return self._evidence[key]

    def _find_evidence(self, target: str, like: tuple[str, ...], category: str | None) -> Evidence:
        name = normalise(target, "object")
        if name in self.evidenced:
            return Evidence(((name, 1.0),), "known")
        hinted = [n for n in (normalise(h, "object") for h in like) if n in self.evidenced]
        if hinted:
            return Evidence(tuple((n, 1.0) for n in dict.fromkeys(hinted)), "like")
        from godhs_bt.reasoning.lexicon import shipped as lexicon

        nearest = lexicon().most_like(name, sorted(self.evidenced), limit=PROXY_LIMIT, at_least=PROXY_FLOOR)
        if nearest:
            best = nearest[0].similarity
            kept = [like for like in nearest if like.similarity >= best - PROXY_SPREAD]
            return Evidence(
                tuple((k.name, k.similarity) for k in kept), "lexicon", tuple(k.relation for k in kept)
            )
        # A name the lexicon lacks altogether: its head, the last words the tables know (a
        # compound is a kind of its head: "kitchen_towel" is a towel, "orange_juice" no orange).
        words = name.split("_") if not lexicon().senses(name)[0] else []
        for start in range(1, len(words)):
            head = normalise("_".join(words[start:]), "object")
            if head in self.evidenced:
                return Evidence(((head, 1.0),), "compound")
        # Nothing like it is known by name: the catalogue's things of its group, when the
        # perception's class list gives one (a hoodie is clothes, a phone charger electronics).
        group = _catalogue_group(category, self.evidenced)
        if group:
            return Evidence(tuple((n, 1.0) for n in group), "category")
        # Nothing like it is known: the base rate, where things in general are kept, which ranks
        # better than any fixed order (measured by eval-reasoner --withheld-names).
        return Evidence(tuple((n, 1.0) for n in sorted(self.evidenced)), "base")

    def places(self, target: str) -> tuple[frozenset[str], frozenset[str]]:
        """The room types and carrier models the modifiers of the compound ``target`` name.

        A modifier is any run of words before the head (the last word): ``kitchen_towel`` names the
        kitchen, ``bath_sheet`` the bathroom (by the room resolver), ``desk_lamp`` the desk. Only
        runs the vocabulary holds by name or synonym (documented, or WordNet's) count, not kin.
        Memoised: a search asks about one target many times.
        """
        if target not in self._places:
            from godhs_bt.reasoning.phrases import resolve_room_type

            words = normalise(target, "object").split("_")
            rooms: set[str] = set()
            carriers: set[str] = set()
            for start in range(len(words) - 1):
                for end in range(start + 1, len(words)):
                    run = "_".join(words[start:end])
                    room, how = resolve_room_type(run, self.vocabulary["room"])
                    # A room's own name or synonym ("bath"), not a room the word is a kind of.
                    if room is not None and how != "lexicon hypernym":
                        rooms.add(room)
                    carrier = normalise(run, "carrier")
                    if carrier in self.vocabulary["carrier"]:
                        carriers.add(carrier)
            self._places[target] = (frozenset(rooms), frozenset(carriers))
        return self._places[target]

    def mixed(self, rows: Mapping[str, Mapping[str, float]], evidence: Evidence) -> Mapping[str, float]:
        """The weighted mean of ``rows[name]`` over the evidence's names (missing rows count as 0),
        memoised per table (``rows`` is one of this knowledge's own tables)."""
        if evidence.how == "known":
            return rows.get(evidence.names[0][0], {})
        key = (id(rows), evidence)
        if key not in self._mixed:
            total = sum(weight for _, weight in evidence.names)
            mean: dict[str, float] = {}
            for name, weight in evidence.names:
                for label, value in rows.get(name, {}).items():
                    mean[label] = mean.get(label, 0.0) + value * weight / total
            self._mixed[key] = mean
        return self._mixed[key]

    def alike_room_types(self) -> dict[str, frozenset[str]]:
        """Per room type, the types the tables cannot tell apart from it (itself included).

        Two types are alike when every object gives them the same likelihood and the same furniture
        defines them (a corridor and a hall; a study and an office): no observation can separate
        them, so ``infer_room`` cannot either (sort_rooms ranks them alike too).
        """
        types: list[str] = list(self.rooms["room_types"])
        rows: Mapping[str, Mapping[str, float]] = self.rooms["likelihoods"]
        defining: Mapping[str, list[str]] = self.rooms.get("defining", {})

        def signature(room_type: str) -> tuple[Any, ...]:
            column = tuple(sorted((label, row.get(room_type, 0.0)) for label, row in rows.items()))
            return column, tuple(sorted(defining.get(room_type, ())))

        groups: dict[tuple[Any, ...], set[str]] = {}
        for room_type in types:
            groups.setdefault(signature(room_type), set()).add(room_type)
        return {t: frozenset(groups[signature(t)]) for t in types}

    def labels(self, query: Query) -> tuple[dict[str, str], tuple[str, ...]]:
        """Each label of ``query`` that the vocabulary knows, with its name there, and those it does not.

        Features (the candidates of reason_features) are not labels of the sources and are left out.
        """
        known: dict[str, str] = {}
        unknown: dict[str, None] = {}
        for label, lookup in _label_roles(query, self):
            name = lookup(label)
            if name is None:
                unknown.setdefault(label, None)
            else:
                known[label] = name
        return known, tuple(unknown)


def _catalogue_group(category: str | None, evidenced: frozenset[str]) -> tuple[str, ...]:
    """The catalogue's item types of ``category`` that have evidence (none for ``other``)."""
    from godhs_bt.catalogue import ITEMS, UNGROUPED

    if not category or category == UNGROUPED:
        return ()

    return tuple(
        sorted(name for name, kind in ITEMS.items() if kind.category == category and name in evidenced)
    )


def _label_roles(query: Query, knowledge: Knowledge) -> list[tuple[str, Callable[[str], str | None]]]:
    def as_room(label: str) -> str | None:
        return knowledge.resolve(label, "room")

    def as_carrier(label: str) -> str | None:
        return knowledge.resolve(label, "carrier")

    roles: list[tuple[str, Callable[[str], str | None]]] = []
    if query.target is not None:
        roles.append((query.target, knowledge.resolve_any))
    if query.room is not None:
        roles.append((query.room, as_room))
    if query.kind in ("infer_room", "sort_rooms"):
        roles += [(c, as_room) for c in query.candidates]
        roles += [(o, knowledge.resolve_any) for o in query.objects]
    elif query.kind == "reason_features":
        roles += [(o, as_carrier) for o in query.objects[:1]]
    else:
        candidate = as_carrier if query.kind == "sort_carriers" else knowledge.resolve_any
        roles += [(c, candidate) for c in query.candidates]
        roles += [(o, knowledge.resolve_any) for o in query.objects]
    return roles


@cache
def shipped() -> Knowledge:
    """The knowledge shipped with the package (read once)."""
    folder = resources.files("godhs_bt.reasoning").joinpath("data")
    return Knowledge({name: json.loads(folder.joinpath(name).read_text(encoding="utf-8")) for name in TABLES})


def _rank(
    query: Query,
    scores: Mapping[str, tuple[float, ...] | None],
    generic: list[str],
    name: Callable[[str], str | None],
) -> list[str]:
    """The candidates in the module docstring's order; ``scores[c]`` is None for an unknown one."""
    searched = {clean_label(s) for s in query.searched}

    def key(item: tuple[int, str]) -> tuple[int, tuple[float, ...], int, int]:
        index, label = item
        score = scores.get(label)
        known = name(label)
        if clean_label(label) in searched:
            group = 3
        elif score is None:
            group = 1
        else:
            group = 0 if any(score) else 2
        pos = generic.index(known) if known in generic else len(generic)
        return (group, tuple(-s for s in score or ()), pos, index)

    return [label for _, label in sorted(enumerate(query.candidates), key=key)]


class PriorBackend:
    """A Backend answering from the prior's tables; see the module docstring.

    Args:
        knowledge: the tables to answer from (default: the shipped ones). ``eval-reasoner --folds``
            passes tables derived from part of the annotators.
    """

    name = "prior"
    model = "prior-v4"

    def __init__(self, knowledge: Knowledge | None = None) -> None:
        self._knowledge = knowledge

    @property
    def knowledge(self) -> Knowledge:
        """The tables this backend answers from."""
        if self._knowledge is None:
            self._knowledge = shipped()
        return self._knowledge

    def complete(self, request: Request) -> Reply:
        """Answer `request.query` as JSON text ``{"answer": [...]}`` over its candidates; the
        reply's note names the proxies a target without evidence was ranked with."""
        query = request.query
        notes = []
        if query.target and query.kind in ("sort_rooms", "sort_carriers", "classify_carriers"):
            notes.append(self._evidence(query).note(query.target))
        rooms = query.candidates if query.kind in ("sort_rooms", "infer_room") else (query.room,)
        unknown = [r for r in rooms if r and self.knowledge.resolve(r, "room") is None]
        if unknown:
            notes.append(f"room types it knows nothing of, ranked as such: {', '.join(unknown)}")
        note = "; ".join(n for n in notes if n) or None
        return Reply(text=json.dumps({"answer": self.answer(query)}), model=self.model, note=note)

    def _evidence(self, query: Query) -> Evidence:
        return self.knowledge.evidence(query.target or "", query.target_like, query.target_category)

    def answer(self, query: Query) -> list[str]:
        """The answer list for one query."""
        if query.kind == "infer_room":
            return self._infer_room(query)
        if query.kind == "sort_rooms":
            return self._sort_rooms(query)
        if query.kind == "classify_carriers":
            return self._classify_carriers(query)
        if query.kind == "sort_carriers":
            return self._sort_carriers(query)
        return self._reason_features(query)

    def _room_row(self, label: str) -> Mapping[str, float] | None:
        key = self.knowledge.resolve_any(label)
        row: Mapping[str, float] | None = self.knowledge.rooms["likelihoods"].get(key) if key else None
        return row

    def _room_ranking(self, query: Query, score: Mapping[str, float]) -> list[str]:
        def room(label: str) -> str | None:
            return self.knowledge.resolve(label, "room")

        scores = {c: ((score.get(c, 0.0),) if room(c) else None) for c in query.candidates}
        return _rank(query, scores, self.knowledge.rooms["generic"], room)

    def _infer_room(self, query: Query) -> list[str]:
        # Naive Bayes over the observed objects (and furniture) with a floor; unknown labels add nothing.
        # Scores are shifted to stay positive, since the ranking reads 0 as "implausible".
        rows = [row for row in map(self._room_row, query.objects) if row is not None]
        seen = {self.knowledge.resolve(o, "carrier") for o in query.objects}
        defining: Mapping[str, list[str]] = self.knowledge.rooms.get("defining", {})
        score = {}
        for cand in query.candidates:
            room = self.knowledge.resolve(cand, "room")
            logs = [math.log(max(row.get(room or "", 0.0), _ROOM_FLOOR)) for row in rows]
            # Furniture that defines the type and was not seen is evidence against it (a bedroom
            # without a bed), which a product over the objects seen cannot express.
            furniture = defining.get(room or "", ())
            if rows and furniture and not seen.intersection(furniture):
                logs.append(math.log(_UNDEFINED))
            score[cand] = sum(logs) - (len(rows) + 1) * math.log(_ROOM_FLOOR) + 1.0
        return self._room_ranking(query, score)

    def _sort_rooms(self, query: Query) -> list[str]:
        row = self.knowledge.mixed(self.knowledge.rooms["likelihoods"], self._evidence(query))
        rooms = {c: self.knowledge.resolve(c, "room") or "" for c in query.candidates}
        if not row:
            # Tables without any object evidence: every known room is as plausible, in the generic order.
            return self._room_ranking(query, dict.fromkeys(query.candidates, 1.0))
        furniture = self._furniture_evidence(query)
        named = self._places(query)[0]
        # A room the name itself names (a kitchen towel's) is raised above the likeliest of the rest.
        lift = PLACE_WEIGHT * max((row.get(r, 0.0) for r in rooms.values()), default=0.0)
        return self._room_ranking(
            query,
            {
                c: (row.get(rooms[c], 0.0) + lift * (rooms[c] in named))
                * (1.0 + FURNITURE_WEIGHT * furniture.get(c, 0.0))
                for c in query.candidates
            },
        )

    def _places(self, query: Query) -> tuple[frozenset[str], frozenset[str]]:
        # The rooms and carriers the target's modifiers name, for a target without its own evidence.
        if not query.target or self._evidence(query).how == "known":
            return frozenset(), frozenset()
        return self.knowledge.places(query.target)

    def _furniture_evidence(self, query: Query) -> dict[str, float]:
        """Per candidate room, the curated evidence for the target summed over the furniture seen there.

        The paper ranks rooms by the objects in them: a study with a desk is where a laptop is, more
        than a bedroom the room type alone rates as high; and a room with more furniture that suits
        the target has more places it may be (each model counts once). Rooms with nothing seen get 0.
        """
        curated = self.knowledge.mixed(self.knowledge.carriers.get("curated", {}), self._evidence(query))
        if not curated:
            return {}
        seen = {clean_label(room): labels for room, labels in query.room_objects}
        evidence = {}
        for cand in query.candidates:
            carriers = [self.knowledge.resolve(o, "carrier") for o in seen.get(clean_label(cand), ())]
            evidence[cand] = sum(curated.get(c, 0.0) for c in set(carriers) if c)
        return evidence

    def _carrier_scores(self, query: Query) -> dict[str, tuple[float, ...] | None]:
        """Each candidate's (score in the room, pooled score); None for a candidate no carrier."""
        data = self.knowledge.carriers
        evidence = self._evidence(query)
        pooled = self.knowledge.mixed(data["likelihoods"], evidence)
        room = self.knowledge.resolve(query.room, "room") if query.room else None
        in_room = self.knowledge.mixed(data["in_room"].get(room, {}), evidence) if room else {}
        curated = self.knowledge.mixed(data.get("curated", {}), evidence)
        named = self._places(query)[1]
        scores: dict[str, tuple[float, ...] | None] = {}
        for cand in query.candidates:
            key = self.knowledge.resolve(cand, "carrier")
            if key is None:
                scores[cand] = None
            elif not pooled and not curated:
                # Tables without any object evidence: the generic order alone (see _rank's tie-break).
                scores[cand] = (1.0,)
            else:
                own = CURATED_WEIGHT * (curated.get(key, 0.0) + PLACE_WEIGHT * (key in named))
                scores[cand] = (own + in_room.get(key, 0.0), own + pooled.get(key, 0.0))
        return scores

    def _carrier(self, label: str) -> str | None:
        return self.knowledge.resolve(label, "carrier")

    def _classify_carriers(self, query: Query) -> list[str]:
        scores = self._carrier_scores(query)
        ranked = _rank(query, scores, self.knowledge.carriers["generic"], self._carrier)
        # A label the tables know as an object (an apple) is no carrier, and a known carrier that
        # never holds the target is dropped; a label they do not know at all (a scene's own
        # workbench) may be a carrier, and stays, after the known ones.
        return [
            c
            for c in ranked
            if any(scores[c] or ()) or (scores[c] is None and self.knowledge.resolve(c, "object") is None)
        ]

    def _sort_carriers(self, query: Query) -> list[str]:
        return _rank(query, self._carrier_scores(query), self.knowledge.carriers["generic"], self._carrier)

    def _reason_features(self, query: Query) -> list[str]:
        data = self.knowledge.features
        carrier = resolve(query.objects[0], data["likelihoods"], "carrier") if query.objects else None
        row: Mapping[str, float] = data["likelihoods"][carrier] if carrier else data["generic"]
        # Features are the caller's closed set ("sides" is no plural to undo): matched by case only.
        scores = {c: row.get(c.strip().lower(), 0.0) for c in query.candidates}
        generic = list(data["generic"])
        ranked = _rank(query, {c: (s,) for c, s in scores.items()}, generic, lambda c: c.strip().lower())
        searched = {s.strip().lower() for s in query.searched}
        chosen = [c for c in ranked if scores[c] > data["threshold"] and c.strip().lower() not in searched]
        # A carrier is searched somewhere: with nothing above the threshold, its likeliest feature.
        return chosen or ranked[:1]
