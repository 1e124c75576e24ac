"""How well the prior ranks a name it has no evidence for: each known name withheld in turn.

The offline prior knows a few hundred object names; homes hold many more. To measure what it does
with a name it lacks, each item type of its tables is withheld in turn: its own rows (pooled and per
room carrier rates, curated carrier evidence, room likelihoods) are removed, and the prior is asked
for it under its own name, which it now ranks with the evidence of the known names it is most like
(:meth:`godhs_bt.reasoning.prior.Knowledge.evidence`), and under a synonym where the lexicon has one
the tables lack ("volume" for a book). The same questions with the full tables are the known names'
figures, beside them.

Two references, each giving two levels:

- human placements (Housekeep's format, :mod:`godhs_bt.reasoning.evaluation`): ``carrier``, the
  room's receptacles ranked for the object against the annotators' majority first choice, one case
  per (room, object); ``room``, the file's rooms ranked for the object against the room where most
  annotators placed it, one case per object.
- scenes (:mod:`godhs_bt.reasoning.search_eval`): for each item, the rank of its room among the
  scene's rooms and of its carrier among its room's; the queries carry the item type's category,
  as a run's do (a scene declares it for its own types).

The known names' placement figures are scored on the judgements the shipped tables were derived from
(their own data), so the gap to the withheld figures is an upper bound of what withholding costs.
"""

from __future__ import annotations

import functools
from collections import Counter, defaultdict
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from godhs_bt.reasoning.evaluation import cases_of
from godhs_bt.reasoning.labels import normalise
from godhs_bt.reasoning.pipeline import ask
from godhs_bt.reasoning.prior import Knowledge, PriorBackend, shipped
from godhs_bt.reasoning.query import Query

NAMES = ("known", "withheld", "synonym")
"""The three ways a name is asked: with its evidence, without it, and under a synonym without it."""


@dataclass
class _Tally:
    """top-1 and reciprocal-rank sums over cases."""

    cases: int = 0
    top1: float = 0.0
    reciprocal: float = 0.0

    def add(self, order: Sequence[str], wanted: str) -> None:
        self.cases += 1
        if wanted in order:
            rank = order.index(wanted) + 1
            self.top1 += rank == 1
            self.reciprocal += 1.0 / rank

    def figures(self) -> dict[str, float]:
        count = self.cases or 1
        return {"cases": self.cases, "top1": self.top1 / count, "mrr": self.reciprocal / count}


def withheld_knowledge(knowledge: Knowledge, name: str) -> Knowledge:
    """``knowledge`` without the evidence of the object ``name``: its carrier and room rows."""
    carriers = dict(knowledge.carriers)
    carriers["likelihoods"] = {k: v for k, v in carriers["likelihoods"].items() if k != name}
    carriers["curated"] = {k: v for k, v in carriers.get("curated", {}).items() if k != name}
    carriers["in_room"] = {
        room: {k: v for k, v in rows.items() if k != name} for room, rows in carriers["in_room"].items()
    }
    rooms = dict(knowledge.rooms)
    rooms["likelihoods"] = {k: v for k, v in rooms["likelihoods"].items() if k != name}
    return Knowledge({"carriers.json": carriers, "rooms.json": rooms, "features.json": knowledge.features})


def synonym_of(name: str, knowledge: Knowledge) -> str | None:
    """A synonym of ``name`` in the lexicon's commonest sense that the tables do not know, one word
    before several, or None."""
    from godhs_bt.reasoning.lexicon import shipped as lexicon

    unknown = [s for s in lexicon().synonyms(name) if normalise(s, "object") not in knowledge.evidenced]
    return min(unknown, key=lambda synonym: "_" in synonym, default=None)


class _Askers:
    """The full prior and the one without the name withheld last (names are asked one after the
    other, so one at a time is kept), asking through the pipeline as a search would."""

    def __init__(self, knowledge: Knowledge) -> None:
        self.knowledge = knowledge
        self.full = PriorBackend(knowledge)
        self._withheld: tuple[str, PriorBackend] | None = None

    def answer(self, query: Query, withheld: str | None) -> list[str]:
        backend = self.full
        if withheld is not None:
            if self._withheld is None or self._withheld[0] != withheld:
                self._withheld = (withheld, PriorBackend(withheld_knowledge(self.knowledge, withheld)))
            backend = self._withheld[1]
        return list(ask(query, backend).answer)

    def ways(self, name: str) -> Iterable[tuple[str, str, str | None]]:
        """(how, name asked, name withheld) for each of :data:`NAMES` that applies to ``name``."""
        yield "known", name, None
        yield "withheld", name, name
        synonym = synonym_of(name, self.knowledge)
        if synonym is not None:
            yield "synonym", synonym, name


def _by_target(cases: Iterable[Any]) -> dict[str, list[Any]]:
    grouped: dict[str, list[Any]] = defaultdict(list)
    for case in cases:
        grouped[case.target].append(case)
    return grouped


def evaluate_placements(data: Mapping[str, Any], knowledge: Knowledge | None = None) -> dict[str, Any]:
    """Carrier and room figures on human placements (see the module docstring), per way of asking.

    Only objects the tables hold evidence for are scored (the others have nothing to withhold).
    """
    askers = _Askers(knowledge or shipped())
    evidenced = askers.knowledge.evidenced
    tallies = {level: {way: _Tally() for way in NAMES} for level in ("room", "carrier")}
    synonyms: dict[str, str] = {}
    room_votes = _room_votes(data)
    rooms = tuple(dict.fromkeys(str(pair).partition("|")[0] for pair in data["room_receptacles"]))
    for target, cases in sorted(_by_target(cases_of(data)).items()):
        name = normalise(target, "object")
        if name not in evidenced:
            continue
        for way, asked, withheld in askers.ways(name):
            if way == "synonym":
                synonyms[name] = asked
            for case in cases:
                query = Query("sort_carriers", case.receptacles, target=asked, room=case.room)
                tallies["carrier"][way].add(askers.answer(query, withheld), case.majority_first)
            if target in room_votes:
                order = askers.answer(Query("sort_rooms", rooms, target=asked), withheld)
                tallies["room"][way].add(order, room_votes[target])
    return _result(tallies, synonyms)


def _room_votes(data: Mapping[str, Any]) -> dict[str, str]:
    """Per object, the room where most annotators placed it on some receptacle (ties: file order)."""
    pairs, objects, ranks = data["room_receptacles"], data["objects"], data["ranks"]
    rooms = [str(pair).partition("|")[0] for pair in pairs]
    order = list(dict.fromkeys(rooms))
    majority = {}
    for j, target in enumerate(objects):
        placed: dict[str, set[int]] = defaultdict(set)
        for i, room in enumerate(rooms):
            for annotator, vote in enumerate(ranks[i][j]):
                if vote > 0:
                    placed[room].add(annotator)
        if placed:
            counts = Counter({room: len(who) for room, who in placed.items()})
            majority[str(target)] = max(order, key=lambda r: (counts.get(r, 0), -order.index(r)))
    return majority


def evaluate_scenes(scenes: Sequence[Any], knowledge: Knowledge | None = None) -> dict[str, Any]:
    """Room and carrier figures on scenes' items (see the module docstring), per way of asking."""
    from godhs_bt.reasoning.search_eval import search_order

    askers = _Askers(knowledge or shipped())
    tallies = {level: {way: _Tally() for way in NAMES} for level in ("room", "carrier")}
    synonyms: dict[str, str] = {}
    for scene in scenes:
        for item_type in sorted({item.type for item in scene.items}):
            name = normalise(item_type, "object")
            if name not in askers.knowledge.evidenced:
                continue
            for way, asked, withheld in askers.ways(name):
                if way == "synonym":
                    synonyms[name] = asked
                answer = functools.partial(askers.answer, withheld=withheld)
                order = search_order(scene, asked, answer, item_type=item_type)
                for item in (i for i in scene.items if i.type == item_type):
                    room = scene.carrier(item.carrier).room
                    tallies["room"][way].add(order.rooms, room)
                    tallies["carrier"][way].add(order.carriers[room], item.carrier)
    return _result(tallies, synonyms)


def _result(tallies: Mapping[str, Mapping[str, _Tally]], synonyms: Mapping[str, str]) -> dict[str, Any]:
    levels: dict[str, dict[str, Any]] = {
        level: {way: t.figures() for way, t in ways.items()} for level, ways in tallies.items()
    }
    for ways in levels.values():
        ways["gap_mrr"] = ways["known"]["mrr"] - ways["withheld"]["mrr"]
    return {"levels": levels, "synonyms": dict(sorted(synonyms.items()))}


def markdown(results: Mapping[str, Mapping[str, Any]]) -> str:
    """One table: per reference and level, top-1 and MRR of known, withheld and synonym names."""
    lines = [
        "| reference | level | cases | known top1 | known mrr | withheld top1 | withheld mrr | "
        "synonym top1 | synonym mrr | mrr gap |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for reference, result in results.items():
        for level, ways in result["levels"].items():
            known, held, synonym = ways["known"], ways["withheld"], ways["synonym"]
            lines.append(
                f"| {reference} | {level} | {known['cases']} | {known['top1']:.3f} | {known['mrr']:.3f} | "
                f"{held['top1']:.3f} | {held['mrr']:.3f} | {synonym['top1']:.3f} ({synonym['cases']}) | "
                f"{synonym['mrr']:.3f} | {ways['gap_mrr']:.3f} |"
            )
    return "\n".join(lines)
