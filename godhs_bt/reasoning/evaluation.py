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


def load_cases(path: str | Path) -> list[Case]:
    """The scorable (room, object) pairs of an annotation file.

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
    by_room: dict[str, list[tuple[int, str]]] = defaultdict(list)
    for index, pair in enumerate(pairs):
        room, _, receptacle = str(pair).partition("|")
        by_room[room].append((index, receptacle))
    cases = []
    for room, entries in by_room.items():
        receptacles = tuple(r for _, r in entries)
        for j, target in enumerate(objects):
            positive = {r: tuple(v for v in ranks[i][j] if v > 0) for i, r in entries}
            if not any(positive.values()):
                continue
            firsts = [
                r
                for annotator in range(len(ranks[entries[0][0]][j]))
                for i, r in entries
                if ranks[i][j][annotator] == 1
            ]
            if not firsts:
                continue
            # Ties go to the receptacle listed first, so the majority is deterministic.
            counts = Counter(firsts)
            majority = max(receptacles, key=lambda r: (counts.get(r, 0), -receptacles.index(r)))
            cases.append(Case(room, str(target), receptacles, positive, majority))
    return cases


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
        answer = ask(Query("sort_carriers", case.receptacles, target=case.target), backend, **ask_options)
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


def markdown(results: Mapping[str, Any], backend: str) -> str:
    """The figures as a Markdown table."""
    return "\n".join(
        [
            "| backend | pairs | fallbacks | top1 | mrr | kendall_tau |",
            "|---|---|---|---|---|---|",
            f"| {backend} | {results['pairs']} | {results['fallbacks']} | {results['top1']:.3f} | "
            f"{results['mrr']:.3f} | {results['kendall_tau']:.3f} |",
        ]
    )
