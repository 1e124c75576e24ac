"""Why a search did not find its target: its first cause, read from the episode's events.

A failure table says what to fix next only if each failed search is counted once, by the first
thing that stood between the robot and the target. The search's own marks (``search`` events)
and errors (``error`` events, each with the :data:`~godhs_bt.vocabulary.FailureCause` of the
error raised) say how far it came with each carrier that held an item of the target's type:

1. the carrier was not in the robot's carrier list at the end (``not_in_map``);
2. it was listed, but the search never started on it: the budget ran out (``budget``), the base
   was trapped (``trapped``: its routes failed from one spot, carrier after carrier, to the end),
   or the search chose otherwise (``not_tried``);
3. the search started on it and failed there: the cause of the first error it met on it (its
   cloud, its door, the route to it, the poses round it), or ``not_tried`` when none (the
   target's feature was not among those it searched);
4. it inspected the feature that held the item and did not see it (``inspected_not_seen``).

An error belongs to the carrier whose ``carrier`` mark (MarkSearched) came last before it: each
carrier's features start with one. With several carriers holding the target's type (any item of
the type counts), the one the search came furthest with names the cause.

Before all of these comes ``infeasible``: no camera pose the robot can take sees the target
(the record's ``feasible`` false, :mod:`godhs_bt.episodes.feasibility`), the benchmark's truth,
never the robot's. Nothing could have found the target, so whatever the events say stood in the
search's way, the cause is that (:func:`infeasible_first`); only a crash keeps its own, a bug to
fix whatever the target.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from godhs_bt.events import Error, Search
from godhs_bt.metrics import by_carrier, marked_carriers, match_carriers, path_rows
from godhs_bt.vocabulary import FAILURE_CAUSES, FailureCause

# Route errors in a row from one spot, over this many carriers at least, to the episode's end:
# the base is trapped, not one carrier out of reach.
TRAPPED_CARRIERS = 2
# The base "stood" through them when it moved less than this [m].
TRAPPED_MOVE_M = 0.2

# What the outcomes of an episode that never searched say.
_OUTCOME_CAUSES: dict[str, FailureCause] = {"explore_failed": "explore_failed", "crashed": "crashed"}


@dataclass(frozen=True)
class FirstCause:
    """Why one search failed: its :data:`~godhs_bt.vocabulary.FailureCause` and the message that
    says it (an error's, or what the events show)."""

    cause: FailureCause
    message: str


@dataclass
class _Carrier:
    """What the search did with one mapped carrier: the errors met on it, the features inspected."""

    errors: list[Mapping[str, Any]] = field(default_factory=list)
    regions: set[str] = field(default_factory=set)


def first_cause(
    outcome: str,
    reason: str,
    events: Sequence[Mapping[str, Any]],
    scene: Any,
    target: str,
    mapped: Sequence[Mapping[str, Any]] | None,
) -> FirstCause:
    """The first cause of a search that did not find ``target``.

    Args:
        outcome, reason: how the episode ended (its record's ``outcome`` and ``reason``).
        events: the episode's events, in order (its ``search``, ``error`` and ``path`` ones).
        scene: the scene searched, with the target placed.
        target: the item type searched for.
        mapped: the robot's carrier list at the end ({id, model, xy} each); None when the tree
            keeps none (the carriers the search marked stand for it).
    """
    if outcome in _OUTCOME_CAUSES:
        return FirstCause(_OUTCOME_CAUSES[outcome], reason)
    holders = [(item.carrier, item.feature) for item in scene.items if item.type == target]
    if not holders:
        return FirstCause("other", f"the scene holds no {target}")
    carriers = _what_was_done(events)
    listed = list(mapped) if mapped is not None else marked_carriers(events)
    matched, _ = match_carriers(scene, listed)
    trapped = _trapped(events)
    best: tuple[int, FirstCause] | None = None
    for carrier_id, feature in holders:
        found = _cause_of(carrier_id, feature, matched, carriers, outcome, reason, trapped, target)
        if best is None or found[0] > best[0]:
            best = found
    assert best is not None
    return best[1]


def infeasible_first(record: Mapping[str, Any]) -> FirstCause | None:
    """``infeasible`` with the record's ``infeasible_reason``, for a search that did not find its
    target and whose target no camera pose sees (``feasible`` false); None for any other record,
    and for a crash, whose cause stays ``crashed``."""
    if record.get("found") or record.get("feasible") is not False or record.get("outcome") == "crashed":
        return None
    return FirstCause("infeasible", str(record.get("infeasible_reason") or "no camera pose sees the target"))


def _cause_of(
    carrier_id: str,
    feature: str,
    matched: Mapping[str, tuple[str, float]],
    carriers: Mapping[str, _Carrier],
    outcome: str,
    reason: str,
    trapped: FirstCause | None,
    target: str,
) -> tuple[int, FirstCause]:
    """How far the search came with the scene's carrier ``carrier_id`` (0 to 3), and why it stopped."""
    if carrier_id not in matched:
        return 0, FirstCause(
            "not_in_map", f"{carrier_id}, which held the {target}, is not in the carrier list"
        )
    mapped_id = matched[carrier_id][0]
    # The robot numbers its carriers its own way: the scene's name beside its where they differ.
    named = mapped_id if mapped_id == carrier_id else f"{mapped_id} (the scene's {carrier_id})"
    done = carriers.get(mapped_id)
    if done is not None and feature in done.regions:
        # Views not taken (a drive to a CH pose that failed, an arm refused) leave parts of the
        # feature unseen: the first such error on the carrier says which.
        met = (
            f" ({len(done.errors)} error(s) on it, the first {done.errors[0].get('node')}: "
            f"{done.errors[0].get('message')})"
            if done.errors
            else ""
        )
        return 3, FirstCause(
            "inspected_not_seen", f"the {feature} of {named} was inspected; no view showed the {target}{met}"
        )
    if done is not None:
        for error in done.errors:
            if error.get("cause"):
                return 2, FirstCause(error["cause"], f"{error.get('node')}: {error.get('message')}")
        if done.errors:
            error = done.errors[0]
            return 2, FirstCause("other", f"{error.get('node')}: {error.get('message')}")
        return 2, FirstCause(
            "not_tried", f"{named} was searched, but not its {feature}, which held the {target}"
        )
    if outcome == "budget":
        return 1, FirstCause("budget", f"{reason}, before the search came to {named}")
    if trapped is not None:
        return 1, trapped
    return 1, FirstCause("not_tried", f"the search never came to {named}, which held the {target}")


def _what_was_done(events: Sequence[Mapping[str, Any]]) -> dict[str, _Carrier]:
    """Each mapped carrier the search started on, with the errors met on it and the regions inspected."""
    carriers: dict[str, _Carrier] = {}
    for carrier, event in by_carrier(events):
        if carrier is None:
            continue
        done = carriers.setdefault(carrier, _Carrier())
        if event.get("event") == Search.kind and event.get("level") == "region":
            done.regions.add(str(event.get("feature")))
        elif event.get("event") == Error.kind:
            done.errors.append(event)
    return carriers


def _trapped(events: Sequence[Mapping[str, Any]]) -> FirstCause | None:
    """The base trapped: the episode's last errors are route failures on carriers one after
    another (at least :data:`TRAPPED_CARRIERS`), while the base stood where the first of them
    left it."""
    run: list[Mapping[str, Any]] = []
    carriers: set[str] = set()
    for carrier, event in by_carrier(events):
        kind = event.get("event")
        if kind == Search.kind and event.get("level") == "region":
            # A feature inspected: the base reached it, so it was not trapped before.
            run, carriers = [], set()
        elif kind == Error.kind:
            if event.get("cause") == "no_route":
                run.append(event)
                carriers.add(carrier or "")
            else:
                run, carriers = [], set()
    if len(carriers) < TRAPPED_CARRIERS:
        return None
    since = int(run[0].get("tick", 0))
    rows = [row for row in path_rows(events, "base") if row[0] >= since]
    if rows and any(math.dist(rows[0][1:3], row[1:3]) > TRAPPED_MOVE_M for row in rows):
        return None
    first = run[0]
    return FirstCause(
        "trapped",
        f"the base stood where it was while its routes failed for {len(carriers)} carriers in a row, "
        f"the first: {first.get('node')}: {first.get('message')}",
    )


# The messages of the failures most common among the episodes, listed under the table.
COMMON_MESSAGES = 8


def cause_table(records: Sequence[Mapping[str, Any]]) -> dict[str, dict[str, int]]:
    """Per tree, how many failed searches each first cause ended (the records' ``cause``)."""
    table: dict[str, dict[str, int]] = {}
    for record in records:
        cause = record.get("cause")
        if record.get("found") or not cause:
            continue
        tree = str(record.get("key", {}).get("tree", ""))
        row = table.setdefault(tree, {})
        row[cause] = row.get(cause, 0) + 1
    return table


def common_messages(
    records: Sequence[Mapping[str, Any]], most: int = COMMON_MESSAGES
) -> list[tuple[int, str, str]]:
    """The first causes' messages that failed the most episodes, each once: (episodes, cause,
    one message as it stood). Messages that differ only in their numbers (a position, a count)
    are one message: a home's every fridge fails the same way at its own coordinates."""
    counts: dict[tuple[str, str], list[Any]] = {}
    for record in records:
        cause, message = record.get("cause"), record.get("cause_message")
        if record.get("found") or not cause:
            continue
        shape = re.sub(r"-?\d+(\.\d+)?", "#", str(message or ""))
        entry = counts.setdefault((str(cause), shape), [0, str(message or "")])
        entry[0] += 1
    ranked = sorted(counts.items(), key=lambda item: (-item[1][0], item[0]))
    return [(count, cause, message) for (cause, _), (count, message) in ranked[:most]]


def causes_markdown(records: Sequence[Mapping[str, Any]]) -> str:
    """The failed searches per tree by first cause (a Markdown table, the causes in the order of
    :data:`~godhs_bt.vocabulary.FAILURE_CAUSES`), then the most common messages; "" when none failed."""
    table = cause_table(records)
    if not table:
        return ""
    present = [c for c in FAILURE_CAUSES if any(c in row for row in table.values())]
    lines = [
        "| tree | failed | " + " | ".join(present) + " |",
        "|---|---|" + "---|" * len(present),
    ]
    for tree, row in table.items():
        cells = [str(row.get(cause, 0)) for cause in present]
        lines.append(f"| {tree} | {sum(row.values())} | " + " | ".join(cells) + " |")
    lines += ["", "The most common first causes, each once:", ""]
    lines += [f"- {count} x {cause}: {message}" for count, cause, message in common_messages(records)]
    return "\n".join(lines)


__all__ = [
    "COMMON_MESSAGES",
    "TRAPPED_CARRIERS",
    "TRAPPED_MOVE_M",
    "FirstCause",
    "cause_table",
    "causes_markdown",
    "common_messages",
    "first_cause",
    "infeasible_first",
]
