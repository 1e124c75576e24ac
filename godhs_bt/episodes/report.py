"""``godhs-bt report``: the episode records of any sweep of searches, in numbers, by any axes.

A sweep is whatever a store or a results file holds: one ``bench search`` run, several trees, a
model with and without faults, seeds, prompt sets. This module turns its records into one row per
combination of the chosen axes and, on request, a paired comparison of two trees. Its functions
take plain record dicts (as :mod:`godhs_bt.episodes.store` keeps them), so it needs no simulator,
no tree and no language model, and tests build records by hand.

Design choices:

* The figures of a group are :func:`godhs_bt.episodes.figures.aggregate`'s, the same code that makes
  Table I, so a report of a ``bench search`` store by tree shows Table I's numbers to the digit.
  Records whose worker died are not finished and count nowhere, as there.
* The axes are read from a record's ``key`` (what identifies an episode's result), except two
  derived from its ``llm``: ``llm`` is the backend behind any fault injection and ``fault_rate``
  its rate (0 without one), so that ``faulty:0.2:prior`` and ``prior`` are one model at two rates.
* The paired comparison matches an episode of tree A with the episode of tree B that has the same
  key but for the tree: the same search, model, seed, fidelity and repeat. Both trees searched the
  same home for the same target, so the difference of their OSRs is free of how hard that search
  was; the t interval of the paired differences and the sign test are much sharper than comparing
  two groups' means. The sign test (the share of pairs where A searched less, against one half)
  assumes nothing of the differences' distribution; ties carry no sign and are left out of it.
* Inputs are merged by episode ID, the last one read winning, as in the store itself, so that a
  store and the results file written from it can be given together without counting twice.
"""

from __future__ import annotations

import csv
import io
import json
import logging
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from godhs_bt.episodes.figures import RATES, aggregate, mean_interval
from godhs_bt.episodes.store import UNFINISHED, EpisodeStore
from godhs_bt.errors import GodhsError

_log = logging.getLogger(__name__)

AXES = ("tree", "llm", "fault_rate", "scene", "target", "seed", "fidelity", "prompts", "misplaced", "repeat")
FORMATS = ("md", "csv", "png")
ACCEPTED = (
    "an episode store folder (holding episodes.jsonl), an episodes.jsonl file, or a results JSON "
    "with an 'episodes' list (what `godhs-bt bench search` writes, e.g. results/search.json)"
)
_FAULTY = "faulty:"


@dataclass(frozen=True)
class Group:
    """One row of the report: the episodes that share the values of the axes.

    Attributes:
        values: the axes' values, in the order of the axes.
        figures: :func:`godhs_bt.episodes.figures.aggregate`'s figures of its episodes, plus
            ``episode_wall_min_total``, the episodes' own wall time summed [min].
    """

    values: tuple[Any, ...]
    figures: dict[str, Any]


@dataclass(frozen=True)
class Paired:
    """OSR(A) - OSR(B) over matched pairs of episodes (see the module docstring).

    Attributes:
        values: the values of the grouping axes (tree excluded), or None for all pairs.
        pairs: the number of matched pairs.
        mean, low, high: the mean difference and its 95% t interval [percentage points].
        a_lower, a_higher, ties: the pairs where A searched less, more, as much as B.
        p_value: the two-sided sign test's p-value (1.0 when every pair is a tie).
    """

    values: tuple[Any, ...] | None
    pairs: int
    mean: float
    low: float
    high: float
    a_lower: int
    a_higher: int
    ties: int
    p_value: float


def load_records(paths: Iterable[str | Path]) -> list[dict[str, Any]]:
    """The records of every path (see :data:`ACCEPTED`), merged by episode ID, the last one winning.

    Raises:
        GodhsError: a path that is missing or none of the accepted kinds, named in the message.
    """
    merged: dict[str, dict[str, Any]] = {}
    for path in paths:
        for record in _read(Path(path)):
            merged[str(record["id"])] = record
    return list(merged.values())


def _read(path: Path) -> list[dict[str, Any]]:
    if path.is_dir():
        if not (path / "episodes.jsonl").is_file():
            # bench search's OUT folder holds its store one level down: point the user at it.
            inside = sorted(str(p.parent) for p in path.glob("*/episodes.jsonl"))
            hint = f" (stores inside it: {', '.join(inside)})" if inside else ""
            raise GodhsError(f"{path}: a folder without episodes.jsonl{hint}; RESULTS is {ACCEPTED}")
        return _kept(EpisodeStore(path), str(path / "episodes.jsonl"))
    if not path.is_file():
        raise GodhsError(f"{path}: no such file or folder; RESULTS is {ACCEPTED}")
    if path.name == "episodes.jsonl":
        return _kept(EpisodeStore(path.parent), str(path))
    if path.suffix == ".jsonl":
        # The store's reader (which skips a line cut short) reads only a store's own file name.
        raise GodhsError(
            f"{path}: a JSON-lines file other than a store's episodes.jsonl; rename it or give its "
            f"folder as a store. RESULTS is {ACCEPTED}"
        )
    try:
        results = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise GodhsError(f"{path}: not readable as JSON ({exc}); RESULTS is {ACCEPTED}") from None
    episodes = results.get("episodes") if isinstance(results, dict) else None
    if not isinstance(episodes, list):
        raise GodhsError(f"{path}: a JSON without an 'episodes' list; RESULTS is {ACCEPTED}")
    return _kept(episodes, str(path))


def _kept(records: Iterable[Any], source: str) -> list[dict[str, Any]]:
    """The records that have an ID and a key; each other one is named in the log and skipped."""
    kept = []
    for index, record in enumerate(records):
        if isinstance(record, dict) and "id" in record and isinstance(record.get("key"), dict):
            kept.append(record)
        else:
            _log.warning("%s: episode record %d has no id or no key; skipped", source, index + 1)
    return kept


def split_llm(llm: str) -> tuple[str, float]:
    """The backend behind any fault injection and the fault rate: ``faulty:0.2:prior`` -> (prior, 0.2).

    Raises:
        GodhsError: a ``faulty:`` value whose rate is not a number.
    """
    if not llm.startswith(_FAULTY):
        return llm, 0.0
    rate_text, _, inner = llm[len(_FAULTY) :].partition(":")
    try:
        return inner, float(rate_text)
    except ValueError:
        raise GodhsError(
            f"llm {llm!r}: the fault rate {rate_text!r} is not a number (faulty:RATE:INNER)"
        ) from None


def axis_value(record: Mapping[str, Any], axis: str) -> Any:
    """The value of ``axis`` (one of :data:`AXES`) of ``record``; None where its key lacks it."""
    key = record.get("key") or {}
    if axis in ("llm", "fault_rate"):
        if key.get("llm") is None:
            return None
        llm, rate = split_llm(str(key["llm"]))
        return llm if axis == "llm" else rate
    return key.get(axis)


def check_axes(axes: Sequence[str]) -> tuple[str, ...]:
    """``axes`` without repeats, each a valid axis.

    Raises:
        GodhsError: no axis or an unknown one, listing the valid ones.
    """
    if not axes:
        raise GodhsError("--by needs at least one axis", choices=AXES)
    for axis in axes:
        if axis not in AXES:
            raise GodhsError(f"unknown axis '{axis}' in --by", choices=AXES)
    return tuple(dict.fromkeys(axes))


def finished(records: Iterable[Mapping[str, Any]]) -> list[Mapping[str, Any]]:
    """The records of episodes that finished (not those whose worker died)."""
    return [r for r in records if r.get("outcome") not in UNFINISHED]


def _order(values: tuple[Any, ...]) -> tuple[Any, ...]:
    # None (an axis a record's key lacks) sorts last; the type name keeps a stray string among
    # numbers from making the comparison fail.
    return tuple((v is None, type(v).__name__, v if v is not None else 0) for v in values)


def _grouped(
    records: Iterable[Mapping[str, Any]], axes: Sequence[str]
) -> list[tuple[tuple[Any, ...], list[Mapping[str, Any]]]]:
    by_values: dict[tuple[Any, ...], list[Mapping[str, Any]]] = {}
    for record in records:
        by_values.setdefault(tuple(axis_value(record, a) for a in axes), []).append(record)
    return sorted(by_values.items(), key=lambda item: _order(item[0]))


def groups(records: Iterable[Mapping[str, Any]], axes: Sequence[str]) -> list[Group]:
    """One :class:`Group` per combination of the axes' values among the finished episodes, sorted."""
    axes = check_axes(axes)
    out = []
    for values, members in _grouped(finished(records), axes):
        figures = aggregate(members)
        walls_s = sum(float(r.get("episode_wall_s", 0.0)) for r in members)
        figures["episode_wall_min_total"] = round(walls_s / 60.0, 2)
        out.append(Group(values, figures))
    return out


def _match(record: Mapping[str, Any]) -> str:
    """What a pair shares: the key but for the tree, as one comparable text."""
    return json.dumps({k: v for k, v in record["key"].items() if k != "tree"}, sort_keys=True, default=str)


def matched_pairs(
    records: Iterable[Mapping[str, Any]], tree_a: str, tree_b: str
) -> list[tuple[Mapping[str, Any], Mapping[str, Any]]]:
    """The finished episodes of trees A and B with the same key but for the tree, as (A, B) pairs.

    Raises:
        GodhsError: the two trees are one, a tree has no finished episodes, or no episode of A has
            its counterpart of B; the message names the trees present.
    """
    done = finished(records)
    present = sorted({str(axis_value(r, "tree")) for r in done})
    if tree_a == tree_b:
        raise GodhsError(f"--pair {tree_a},{tree_b}: compares two different trees", choices=present)
    of_tree: dict[str, dict[str, Mapping[str, Any]]] = {tree_a: {}, tree_b: {}}
    for record in done:
        tree = axis_value(record, "tree")
        if tree in of_tree:
            of_tree[tree][_match(record)] = record
    for tree in (tree_a, tree_b):
        if not of_tree[tree]:
            raise GodhsError(f"--pair: no finished episodes of the tree '{tree}'", choices=present)
    pairs = [(a, of_tree[tree_b][m]) for m, a in of_tree[tree_a].items() if m in of_tree[tree_b]]
    if not pairs:
        raise GodhsError(
            f"--pair {tree_a},{tree_b}: no episode of {tree_a} has one of {tree_b} with the same key "
            "(search, model, seed, fidelity, repeat)",
            choices=present,
        )
    return pairs


def compare(
    pairs: Sequence[tuple[Mapping[str, Any], Mapping[str, Any]]], values: tuple[Any, ...] | None = None
) -> Paired:
    """OSR(A) - OSR(B) over ``pairs``: mean with its t interval, the signs, the sign test's p-value."""
    from scipy import stats

    # As aggregate counts it: an episode with no rates recorded (a crash before searching) searched 0%.
    differences = [float(a.get("OSR", 0.0)) - float(b.get("OSR", 0.0)) for a, b in pairs]
    mean, low, high = mean_interval(differences)
    a_lower = sum(d < 0 for d in differences)
    a_higher = sum(d > 0 for d in differences)
    untied = a_lower + a_higher
    p_value = float(stats.binomtest(a_lower, untied, 0.5).pvalue) if untied else 1.0
    return Paired(
        values, len(differences), mean, low, high, a_lower, a_higher, len(differences) - untied, p_value
    )


def paired(
    records: Iterable[Mapping[str, Any]], tree_a: str, tree_b: str, axes: Sequence[str] = ()
) -> list[Paired]:
    """The comparison of all pairs, then of the pairs of each group of ``axes`` (tree left out)."""
    pairs = matched_pairs(records, tree_a, tree_b)
    out = [compare(pairs)]
    by = [a for a in check_axes(axes) if a != "tree"] if axes else []
    if by:
        # Both episodes of a pair have the same values of every axis but the tree: A's stand for both.
        grouped: dict[tuple[Any, ...], list[tuple[Mapping[str, Any], Mapping[str, Any]]]] = {}
        for a, b in pairs:
            grouped.setdefault(tuple(axis_value(a, axis) for axis in by), []).append((a, b))
        for values in sorted(grouped, key=_order):
            out.append(compare(grouped[values], values))
    return out


def _shown(value: Any) -> str:
    if value is None:
        return "–"
    if isinstance(value, float):
        return f"{value:g}"
    return str(value).lower() if isinstance(value, bool) else str(value)


def _number(value: float, digits: int = 2) -> str:
    return f"{value:.{digits}f}" if math.isfinite(value) else "–"


def _with_interval(value: float, interval: Sequence[float], digits: int = 2) -> str:
    low, high = interval
    # One episode has no interval: the mean alone, as Table I shows it.
    bounds = f" [{low:.1f}, {high:.1f}]" if math.isfinite(low) and math.isfinite(high) else ""
    return _number(value, digits) + bounds


_GROUP_COLUMNS = (
    "episodes",
    *(f"{rate} (%)" for rate in RATES),
    "success (%)",
    "success, feasible (%)",
    "infeasible",
    "search wall (s, median)",
    "search sim (s, median)",
    "episodes' wall (min, total)",
)


def groups_markdown(rows: Sequence[Group], axes: Sequence[str]) -> str:
    """The groups as a Markdown table: rates and success (over all the episodes and over those
    whose target some camera pose sees) with their 95% intervals in brackets, and the episodes
    whose target none sees."""
    header = [*axes, *_GROUP_COLUMNS]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for row in rows:
        f = row.figures
        cells = [
            *(_shown(v) for v in row.values),
            str(f["episodes"]),
            *(_with_interval(f[rate], f[f"{rate}_ci95"]) for rate in RATES),
            _with_interval(f["success"], f["success_ci95"], 1),
            _with_interval(f["success_feasible"], f["success_feasible_ci95"], 1),
            str(f["infeasible"]),
            _number(f["search_wall_s_median"], 1),
            _number(f["search_sim_s_median"], 1),
            _number(f["episode_wall_min_total"], 1),
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _pair_label(tree_a: str, tree_b: str) -> str:
    return f"OSR {tree_a} - {tree_b} (points)"


def paired_markdown(rows: Sequence[Paired], tree_a: str, tree_b: str, axes: Sequence[str]) -> str:
    """The paired comparison as a Markdown table: all pairs first, then each group's."""
    by = [a for a in axes if a != "tree"]
    header = [
        *by,
        "pairs",
        _pair_label(tree_a, tree_b),
        f"{tree_a} < {tree_b}",
        f"{tree_a} > {tree_b}",
        "ties",
        "sign test p",
    ]
    lines = [
        f"Paired OSR, {tree_a} against {tree_b}: episodes with the same key but for the tree "
        "(finished ones only), mean difference with its 95% t interval.",
        "",
        "| " + " | ".join(header) + " |",
        "|" + "---|" * len(header),
    ]
    for row in rows:
        values = ["all"] * len(by) if row.values is None else [_shown(v) for v in row.values]
        cells = [
            *values,
            str(row.pairs),
            _with_interval(row.mean, (row.low, row.high)),
            str(row.a_lower),
            str(row.a_higher),
            str(row.ties),
            f"{row.p_value:.4g}",
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _csv_number(value: Any) -> Any:
    return "" if isinstance(value, float) and not math.isfinite(value) else value


def groups_csv(rows: Sequence[Group], axes: Sequence[str]) -> str:
    """The groups as CSV, one column per figure (means, interval bounds apart, no units in cells)."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    shares = (*RATES, "success", "success_feasible")
    rate_columns = [c for rate in shares for c in (rate, f"{rate}_low", f"{rate}_high")]
    writer.writerow(
        [
            *axes,
            "episodes",
            *rate_columns,
            "infeasible",
            "search_wall_s_median",
            "search_sim_s_median",
            "episode_wall_min_total",
        ]
    )
    for row in rows:
        f = row.figures
        rates = [_csv_number(v) for rate in shares for v in (f[rate], *f[f"{rate}_ci95"])]
        writer.writerow(
            [
                *("" if v is None else v for v in row.values),
                f["episodes"],
                *rates,
                f["infeasible"],
                *(_csv_number(f[k]) for k in ("search_wall_s_median", "search_sim_s_median")),
                f["episode_wall_min_total"],
            ]
        )
    return out.getvalue()


def paired_csv(rows: Sequence[Paired], axes: Sequence[str]) -> str:
    """The paired comparison as CSV; the row of all pairs has empty group columns."""
    by = [a for a in axes if a != "tree"]
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(
        [
            *by,
            "pairs",
            "osr_difference",
            "osr_difference_low",
            "osr_difference_high",
            "a_lower",
            "a_higher",
            "ties",
            "sign_test_p",
        ]
    )
    for row in rows:
        values = [""] * len(by) if row.values is None else ["" if v is None else v for v in row.values]
        numbers = (_csv_number(round(x, 4) if math.isfinite(x) else x) for x in (row.mean, row.low, row.high))
        writer.writerow([*values, row.pairs, *numbers, row.a_lower, row.a_higher, row.ties, row.p_value])
    return out.getvalue()


def chart(rows: Sequence[Group], axes: Sequence[str], path: Path) -> Path:
    """Bars of each group's OSR with its 95% interval, written as a PNG to ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = [", ".join(_shown(v) for v in row.values) for row in rows]
    means = [row.figures["OSR"] for row in rows]
    # A group of one episode has no interval: its bar gets no error bar, not one of zero length.
    with_interval = [
        (index, row.figures["OSR_ci95"])
        for index, row in enumerate(rows)
        if all(math.isfinite(bound) for bound in row.figures["OSR_ci95"])
    ]
    fig, ax = plt.subplots(figsize=(max(4.0, 0.7 * len(rows) + 2.0), 4.0), dpi=100)
    ax.bar(range(len(rows)), means)
    if with_interval:
        at = [index for index, _ in with_interval]
        ax.errorbar(
            at,
            [means[index] for index in at],
            yerr=[
                [max(0.0, means[index] - low) for index, (low, _) in with_interval],
                [max(0.0, high - means[index]) for index, (_, high) in with_interval],
            ],
            fmt="none",
            ecolor="black",
            capsize=3,
        )
    # Many or long labels (several axes) overlap unless slanted.
    slanted = len(rows) > 6 or max((len(label) for label in labels), default=0) > 12
    ax.set_xticks(
        range(len(rows)), labels, rotation=30 if slanted else 0, ha="right" if slanted else "center"
    )
    ax.set_xlabel(", ".join(axes))
    ax.set_ylabel("OSR (%), lower is better")
    ax.set_ylim(0, 100)
    ax.set_title("OSR per group, with 95% intervals")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path


def main(
    results: Sequence[str | Path],
    by: Sequence[str] | None = None,
    pair: Sequence[str] | None = None,
    form: str = "md",
    out: Path | None = None,
) -> int:
    """``godhs-bt report``: print (or write to ``out``) the groups table and the paired comparison.

    Args:
        results: the store folders, episodes.jsonl files and results JSON files to read.
        by: the axes (default: tree); given, the paired comparison is made per group of them too.
        pair: two tree names, A and B, to compare episode by episode.
        form: ``md`` (Markdown), ``csv`` (the groups, then after one empty line the pairs) or ``png``.
        out: where to write; for ``png`` by default ``report.png``, otherwise stdout.

    Raises:
        GodhsError: a bad input, axis or pair, or a file that cannot be written.
    """
    if form not in FORMATS:
        raise GodhsError(f"unknown report format '{form}'", choices=FORMATS)
    axes = check_axes(by or ("tree",))
    if pair is not None and len(pair) != 2:
        raise GodhsError(f"--pair takes two tree names, A,B; got {','.join(pair) or 'none'}")
    records = load_records(results)
    rows = groups(records, axes)
    unfinished = len(records) - len(finished(records))
    if not rows:
        raise GodhsError(
            f"no finished episodes in {', '.join(str(r) for r in results)} "
            f"({len(records)} records, {unfinished} of them of a worker that died)"
        )
    comparison = None
    if pair is not None:
        tree_a, tree_b = pair
        comparison = paired(records, tree_a, tree_b, axes if by else ())
    note = f"{unfinished} episode(s) whose worker died are left out." if unfinished else ""
    if form == "png":
        picture = out or Path("report.png")
        try:
            written = chart(rows, axes, picture)
        except OSError as exc:
            raise GodhsError(f"cannot write {picture}: {exc}") from None
        print(f"wrote {written}")
        if note:
            _log.warning(note)
        return 0
    if form == "csv":
        text = groups_csv(rows, axes)
        if comparison is not None:
            text += "\n" + paired_csv(comparison, axes)
        if note:
            _log.warning(note)
    else:
        from godhs_bt.episodes.causes import causes_markdown

        parts = [groups_markdown(rows, axes)]
        if note:
            parts.append(note)
        if comparison is not None:
            parts.append(paired_markdown(comparison, tree_a, tree_b, axes))
        failures = causes_markdown(finished(records))
        if failures:
            parts.append("Why the searches that failed failed (their first cause):\n\n" + failures)
        text = "\n\n".join(parts) + "\n"
    if out is None:
        print(text, end="")
        return 0
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise GodhsError(f"cannot write {out}: {exc}") from None
    print(f"wrote {out}")
    return 0


__all__ = [
    "AXES",
    "Group",
    "Paired",
    "axis_value",
    "chart",
    "check_axes",
    "compare",
    "groups",
    "groups_csv",
    "groups_markdown",
    "load_records",
    "main",
    "matched_pairs",
    "paired",
    "paired_csv",
    "paired_markdown",
    "split_llm",
]
