"""Scoring a backend's carrier ranking against human placement judgements.

The annotation file has the format of Housekeep's placements (MIT):
``room_receptacles`` ("room|receptacle" strings), ``objects`` (categories) and
``ranks[i][j]``, one integer per annotator for receptacle i and object j (> 0:
the object belongs there, 1 being that annotator's first choice within the
room; < 0 or 0: misplaced there, or implausible).

For every (room, object) that at least one annotator placed in that room, the
backend is asked ``sort_carriers`` with the room's receptacles as candidates,
and three figures compare its order with people's:

* ``top1``: how often its first carrier is the annotators' majority first choice;
* ``mrr``: the mean reciprocal rank of that majority choice in its order;
* ``kendall_tau``: the mean Kendall tau between its order of the receptacles
  people placed the object on and their order by mean positive rank.

With ``folds`` (:func:`evaluate_folds`), the prior is derived from some annotators and
scored against the others' majority, so that its figures are never scored on its own data.

``fallbacks`` counts the answers that were the pipeline's fallback (the
receptacles in their given order) rather than the backend's: figures over
fallbacks score the annotation file's order, not the model.
"""

from __future__ import annotations

import json
from collections import Counter, defaultdict
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from godhs_bt.errors import GodhsError
from godhs_bt.reasoning.pipeline import ask
from godhs_bt.reasoning.query import Backend, Query


@dataclass(frozen=True)
class Case:
    """One (room, object) to score: the room's receptacles and each annotator's positive ranks."""

    room: str
    target: str
    receptacles: tuple[str, ...]
    # receptacle -> the positive ranks annotators gave it (empty when nobody placed it there)
    positive_ranks: Mapping[str, tuple[int, ...]]
    majority_first: str


def load_annotations(path: str | Path) -> dict[str, Any]:
    """An annotation file's contents, checked to be in the placements format.

    Raises:
        GodhsError: when the file is not in the placements format (naming what is missing).
    """
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise GodhsError(f"cannot read annotations {path}: {exc}") from None
    for key in ("room_receptacles", "objects", "ranks"):
        if not isinstance(data, dict) or key not in data:
            raise GodhsError(f"{path}: annotations need '{key}' (the format of Housekeep's placements.json)")
    pairs, objects, ranks = data["room_receptacles"], data["objects"], data["ranks"]
    if len(ranks) != len(pairs) or any(len(row) != len(objects) for row in ranks):
        raise GodhsError(f"{path}: 'ranks' must have one row per room_receptacle and one column per object")
    return data


def load_cases(path: str | Path) -> list[Case]:
    """The scorable (room, object) pairs of an annotation file (see :func:`cases_of`).

    Raises:
        GodhsError: when the file is not in the placements format (naming what is missing).
    """
    return cases_of(load_annotations(path))


def cases_of(data: Mapping[str, Any], annotators: Sequence[int] | None = None) -> list[Case]:
    """The scorable (room, object) pairs of annotations, by some annotators' judgements (default: all)."""
    pairs, objects, ranks = data["room_receptacles"], data["objects"], data["ranks"]
    by_room: dict[str, list[tuple[int, str]]] = defaultdict(list)
    for index, pair in enumerate(pairs):
        room, _, receptacle = str(pair).partition("|")
        by_room[room].append((index, receptacle))
    cases = []
    for room, entries in by_room.items():
        receptacles = tuple(r for _, r in entries)
        for j, target in enumerate(objects):
            votes = {r: _chosen(ranks[i][j], annotators) for i, r in entries}
            positive = {r: tuple(v for v in chosen if v > 0) for r, chosen in votes.items()}
            if not any(positive.values()):
                continue
            firsts = [r for r, chosen in votes.items() for v in chosen if v == 1]
            if not firsts:
                continue
            # Ties go to the receptacle listed first, so the majority is deterministic.
            counts = Counter(firsts)
            majority = max(receptacles, key=lambda r: (counts.get(r, 0), -receptacles.index(r)))
            cases.append(Case(room, str(target), receptacles, positive, majority))
    return cases


def _chosen(votes: Sequence[int], annotators: Sequence[int] | None) -> list[int]:
    return list(votes) if annotators is None else [votes[a] for a in annotators]


def kendall_tau(order: Sequence[str], reference: Mapping[str, float]) -> float | None:
    """Kendall's tau-b of positions in ``order`` against ascending ``reference``; None below 2 items."""
    from scipy.stats import kendalltau

    items = [r for r in order if r in reference]
    if len(items) < 2:
        return None
    tau = kendalltau([items.index(r) for r in items], [reference[r] for r in items]).statistic
    return None if tau != tau else float(tau)  # NaN when every reference value ties


def evaluate(
    backend: Backend,
    cases: Sequence[Case],
    on_case: Callable[[int, int], None] | None = None,
    **ask_options: Any,
) -> dict[str, Any]:
    """Ask ``backend`` every case and return ``top1``, ``mrr``, ``kendall_tau``, ``pairs`` and ``fallbacks``.

    Raises:
        ModelUnreachable: the backend cannot reach its model; the remaining cases are not asked.
    """
    top1 = reciprocal = 0.0
    taus: list[float] = []
    fallbacks = 0
    for number, case in enumerate(cases, 1):
        query = Query("sort_carriers", case.receptacles, target=case.target, room=case.room)
        answer = ask(query, backend, **ask_options)
        order = list(answer.answer)
        fallbacks += answer.fallback
        top1 += bool(order) and order[0] == case.majority_first
        if case.majority_first in order:
            reciprocal += 1.0 / (order.index(case.majority_first) + 1)
        mean_rank = {r: sum(v) / len(v) for r, v in case.positive_ranks.items() if v}
        tau = kendall_tau(order, mean_rank)
        if tau is not None:
            taus.append(tau)
        if on_case is not None:
            on_case(number, len(cases))
    pairs = len(cases)
    return {
        "top1": top1 / pairs if pairs else 0.0,
        "mrr": reciprocal / pairs if pairs else 0.0,
        "kendall_tau": sum(taus) / len(taus) if taus else 0.0,
        "pairs": pairs,
        "tau_pairs": len(taus),
        "fallbacks": fallbacks,
    }


def evaluate_folds(data: Mapping[str, Any], folds: int, limit: int | None = None) -> dict[str, Any]:
    """The prior scored on annotators it was not derived from, ``folds`` groups in turn.

    The annotators are split into ``folds`` contiguous groups; for each, the prior's tables are
    derived in memory from the other annotators (:func:`godhs_bt.reasoning.derivation.derive`, as
    scripts/derive_prior.py does, but from the annotation file alone: the other sources are not
    shipped) and scored (:func:`evaluate`) on the cases of that group's judgements.

    Returns:
        ``folds``: one entry per group (``annotators``, numbered from 1, and the figures of
        :func:`evaluate`); ``mean``: each figure's mean over the folds.

    Raises:
        GodhsError: fewer than 2 folds, or more folds than annotators.
    """
    from godhs_bt.reasoning.derivation import derive
    from godhs_bt.reasoning.prior import Knowledge, PriorBackend

    count = len(data["ranks"][0][0]) if data["ranks"] and data["objects"] else 0
    if not 2 <= folds <= count:
        raise GodhsError(f"--folds must be between 2 and the number of annotators ({count}), not {folds}")
    groups = [list(range(g * count // folds, (g + 1) * count // folds)) for g in range(folds)]
    results = []
    for group in groups:
        others = [a for a in range(count) if a not in group]
        backend = PriorBackend(Knowledge(derive(data, annotators=others)))
        cases = cases_of(data, annotators=group)[: None if limit is None else max(limit, 0)]
        results.append({"annotators": [a + 1 for a in group], **evaluate(backend, cases)})
    figures = ("top1", "mrr", "kendall_tau", "pairs", "tau_pairs", "fallbacks")
    mean = {f: sum(r[f] for r in results) / len(results) for f in figures}
    return {"folds": results, "mean": mean}


def markdown(results: Mapping[str, Any], backend: str) -> str:
    """The figures as a Markdown table (one row per fold and their mean, for :func:`evaluate_folds`)."""
    rows = [(backend, results)]
    if "folds" in results:
        rows = [(f"{backend}, annotators {','.join(map(str, r['annotators']))}", r) for r in results["folds"]]
        rows.append((f"{backend}, mean", results["mean"]))
    return "\n".join(
        [
            "| backend | pairs | fallbacks | top1 | mrr | kendall_tau |",
            "|---|---|---|---|---|---|",
            *(
                f"| {name} | {r['pairs']:g} | {r['fallbacks']:g} | {r['top1']:.3f} | "
                f"{r['mrr']:.3f} | {r['kendall_tau']:.3f} |"
                for name, r in rows
            ),
        ]
    )
