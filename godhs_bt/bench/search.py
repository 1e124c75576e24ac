"""The search benchmark: the paper's Table I, strategies side by side on the same searches.

Every tree of ``--trees`` (GODHS and the baselines: coverage, random, nearest) searches for every
target of a target file (:mod:`godhs_bt.episodes.targets`; the bundled one has 81 searches over
the bundled scenes, most where the scene keeps the object, some misplaced). Each home is explored
once and every search of it starts from that map (:mod:`godhs_bt.episodes.explored`;
``--explore-each`` explores in every episode instead). Episodes run in ``--workers`` processes and
are stored as they finish (``OUT/search_episodes/``), so a rerun skips what finished and a killed
run loses only what was running.

Each episode's record says whether its target could be seen at all (``feasible``, with
``infeasible_reason`` when not: :mod:`godhs_bt.episodes.feasibility`, the world's truth, found
once per search for all the trees); success is given over all the searches and over the
feasible ones, the infeasible ones counted apart, and a failed search whose target no camera
pose sees has the first cause ``infeasible``.

Written: ``OUT/search.json`` (``episodes``: one record each; ``aggregate``: per tree R_r, R_c,
R_i and OSR in percent with their 95% confidence intervals, the success rate with its interval
over all and over the feasible searches, the episode count and the infeasible ones; ``profile``:
per tree, the worker-minutes of its episodes by stage, exploring, ticks (of which the world's),
waiting for planning and for the model, the feasibility check and the rest
(:mod:`godhs_bt.episodes.profile`); ``paper``: Table I's rows; the targets), a Markdown table
shaped like Table I with the paper's rows above ours, and ``OUT/search.png``, the rates as bars
with their intervals.
With a model other than the prior the files are named after it (``search-faulty-0.2-prior.json``),
and when the store also holds the fault-free episodes, the OSR difference is reported.

Targets: GODHS's OSR <= 25% and below every baseline's; success >= 95% for every tree, over all
the searches and over the feasible ones, and no target found that was judged infeasible; the run
(81 searches of four trees) within 30 minutes with two workers; each worker's peak memory
<= 1.5 GB; with ``faulty:0.2:prior``, success >= 95% and OSR within 5 points of the fault-free run.
``--set generated`` runs the shipped searches of homes the search was not built on instead: 200
over 50 generated homes of 3 to 9 rooms, 3 kept and 1 misplaced target each (``sim/generated/``);
every failed search is counted by its first cause (:mod:`godhs_bt.episodes.causes`).
``--set everyday``: 80 searches over 20 more generated homes that declare everyday things the
catalogue lacks under their own names (``sim/everyday.yaml``), two of those and two catalogue items
kept where the home keeps them per home; target: the mean OSR of the declared names within 5 points
of the catalogue names'.
``--quick``: one search in the studio (a few minutes: the baselines search most of it);
``--stride K`` every K-th search of the target file and ``--episodes N`` the first N, for a
smaller run over the same homes.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from godhs_bt.bench.report import Row, at_least, at_most, markdown_table, missed_targets, write_results
from godhs_bt.episodes.figures import RATES, aggregate, rounded
from godhs_bt.episodes.profile import profile
from godhs_bt.errors import GodhsError

TREES = ("godhs", "coverage", "random", "nearest")
# The paper's Table I [%] (Sec. IV-B): its GODHS with two language models and its two baselines.
PAPER_TABLE_I = {
    "GODHS, GPT-4o (paper)": {"R_r": 21.43, "R_c": 20.53, "R_i": 21.17, "OSR": 21.03},
    "GODHS, Qwen2.5 (paper)": {"R_r": 33.85, "R_c": 19.91, "R_i": 19.74, "OSR": 22.61},
    "Coverage (paper)": {"R_r": 58.57, "R_c": 61.71, "R_i": 60.56, "OSR": 60.51},
    "Random (paper)": {"R_r": 47.14, "R_c": 52.10, "R_i": 53.38, "OSR": 51.75},
}
# Which of our trees each paper row is the counterpart of (for the chart).
PAPER_OF = {"godhs": "GODHS, Qwen2.5 (paper)", "coverage": "Coverage (paper)", "random": "Random (paper)"}
TARGET_GODHS_OSR = 25.0
TARGET_SUCCESS = 95.0
TARGET_WALL_MIN = 30.0
TARGET_PEAK_MB = 1536.0
TARGET_FAULTY_OSR_POINTS = 5.0
TARGET_NAMES_OSR_POINTS = 5.0
TARGET_SETS = ("bundled", "generated", "everyday")
QUICK_TARGETS = 1


def table_i(aggregates: Mapping[str, Mapping[str, Any]], llm: str) -> str:
    """Table I: the paper's rows, then ours (mean and 95% interval), with success over all the
    searches and over the feasible ones, the episodes and the infeasible ones among them."""
    lines = [
        "| method | R_r (%) | R_c (%) | R_i (%) | OSR (%) | success (%) | success, feasible (%) | episodes "
        "| infeasible |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name, row in PAPER_TABLE_I.items():
        lines.append(f"| {name} | " + " | ".join(f"{row[r]:.2f}" for r in RATES) + " | – | – | 81 | – |")
    for tree, figures in aggregates.items():
        cells = []
        for rate in RATES:
            low, high = figures[f"{rate}_ci95"]
            interval = f" [{low:.1f}, {high:.1f}]" if math.isfinite(low) else ""
            cells.append(f"{figures[rate]:.2f}{interval}")
        label = f"{tree} ({llm})" if tree == "godhs" else tree
        counts = (
            f" | {figures['success']:.1f} | {figures['success_feasible']:.1f} | {figures['episodes']} "
            f"| {figures['infeasible']} |"
        )
        lines.append(f"| {label} | " + " | ".join(cells) + counts)
    return "\n".join(lines)


def chart(aggregates: Mapping[str, Mapping[str, Any]], path: Path) -> Path:
    """Bars of each tree's rates with their 95% intervals, the paper's counterparts hatched beside."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    trees = list(aggregates)
    fig, ax = plt.subplots(figsize=(8.0, 4.0), dpi=100)
    width = 0.8 / (2 * len(trees))
    for index, tree in enumerate(trees):
        figures = aggregates[tree]
        means = [figures[r] for r in RATES]
        errors = [
            [
                max(0.0, m - figures[f"{r}_ci95"][0]) if math.isfinite(figures[f"{r}_ci95"][0]) else 0.0
                for m, r in zip(means, RATES, strict=True)
            ],
            [
                max(0.0, figures[f"{r}_ci95"][1] - m) if math.isfinite(figures[f"{r}_ci95"][1]) else 0.0
                for m, r in zip(means, RATES, strict=True)
            ],
        ]
        at = [k + (2 * index) * width - 0.4 + width / 2 for k in range(len(RATES))]
        bars = ax.bar(at, means, width, yerr=errors, capsize=2, label=f"{tree} (ours)")
        paper = PAPER_TABLE_I.get(PAPER_OF.get(tree, ""))
        if paper is not None:
            ax.bar(
                [a + width for a in at],
                [paper[r] for r in RATES],
                width,
                color=bars.patches[0].get_facecolor(),
                alpha=0.45,
                hatch="//",
                label=PAPER_OF[tree],
            )
    ax.set_xticks(range(len(RATES)), [f"{r} (%)" for r in RATES])
    ax.set_ylabel("searched (%), lower is better")
    ax.set_ylim(0, 100)
    ax.legend(fontsize=7, ncol=2)
    ax.set_title("Search rates (Table I): ours with 95% intervals, the paper's hatched")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path


def _slug(llm: str) -> str:
    return "".join(c if c.isalnum() or c in "._-" else "-" for c in llm)


def _configs(
    trees: Sequence[str],
    targets: Sequence[Any],
    llm: str,
    fidelity: str,
    seed: int,
    explore_each: bool,
    explored_dir: Path,
) -> list[Any]:
    """The benchmark as a sweep: its trees over the target file, with one model, fidelity and seed."""
    from godhs_bt.episodes.sweep import episodes

    return episodes(
        trees,
        targets,
        llms=(llm,),
        seeds=(seed,),
        fidelities=(fidelity,),
        explore_each=explore_each,
        explored_dir=explored_dir,
    )


def run(
    trees: Sequence[str],
    targets: Sequence[Any],
    store: Any,
    workers: int,
    llm: str,
    fidelity: str,
    seed: int,
    explore_each: bool,
) -> dict[str, Any]:
    """Run (or resume) the episodes not yet in ``store`` and aggregate every one of them."""
    from godhs_bt.episodes.sweep import home_of as homes
    from godhs_bt.episodes.sweep import run_sweep

    configs = _configs(trees, targets, llm, fidelity, seed, explore_each, store.explored_dir)
    home_of = homes(configs)
    to_run = sum(not store.finished(c.id) for c in configs)
    print(
        f"bench search: {len(configs)} episodes ({len(trees)} trees x {len(targets)} searches), "
        f"{len(configs) - to_run} already in {store.path}, {to_run} to run with {workers} worker(s)",
        flush=True,
    )
    started = time.monotonic()
    records = run_sweep(configs, store, workers=workers)
    wall_s = time.monotonic() - started
    by_tree: dict[str, list[dict[str, Any]]] = {tree: [] for tree in trees}
    for record in records:
        by_tree[record["key"]["tree"]].append(record)
    aggregates = {tree: aggregate(rs) for tree, rs in by_tree.items()}
    explorations = {}
    if home_of is not None:
        config_of = {c.id: c for c in configs}
        for record in records:
            if record.get("explore"):
                home = home_of(config_of[record["id"]])
                explorations[home] = {"scene": record["key"]["scene"], **record["explore"]}
    peaks = [float(r["worker_peak_rss_mb"]) for r in records if "worker_peak_rss_mb" in r]
    return {
        "trees": list(trees),
        "llm": llm,
        "fidelity": fidelity,
        "seed": seed,
        "workers": workers,
        "explore_each": explore_each,
        "episodes_total": len(configs),
        "episodes_run_now": to_run,
        "wall_time_s": round(wall_s, 1),
        "episode_wall_s_total": round(sum(float(r.get("episode_wall_s", 0.0)) for r in records), 1),
        "explorations": list(explorations.values()),
        "explore_wall_s_total": round(sum(e.get("wall_time_s", 0.0) for e in explorations.values()), 1),
        "worker_peak_rss_mb_max": max(peaks) if peaks else math.nan,
        "aggregate": aggregates,
        "profile": {tree: profile(rs) for tree, rs in by_tree.items()},
        "paper": PAPER_TABLE_I,
        "episodes": records,
    }


def rows(results: Mapping[str, Any], fault_free: Mapping[str, Any] | None, full_run: bool) -> list[Row]:
    """The figures with their targets."""
    aggregates = results["aggregate"]
    out: list[Row] = []
    godhs = aggregates.get("godhs")
    if godhs is not None:
        out.append(
            ("godhs OSR (%)", godhs["OSR"], "the paper's LLM runs: 21.03, 22.61", at_most(TARGET_GODHS_OSR))
        )
        for tree, figures in aggregates.items():
            if tree != "godhs":
                out.append(
                    (
                        f"{tree} OSR - godhs OSR (points)",
                        rounded(figures["OSR"] - godhs["OSR"]),
                        "GODHS searches less",
                        at_least(0.0),
                    )
                )
    for tree, figures in aggregates.items():
        out.append(
            (
                f"{tree} success (%)",
                figures["success"],
                f"{figures['episodes']} episodes",
                at_least(TARGET_SUCCESS),
            )
        )
        unknown = figures["feasibility_unknown"]
        out.append(
            (
                f"{tree} success of feasible (%)",
                figures["success_feasible"],
                f"{figures['episodes_feasible']} feasible, {figures['infeasible']} infeasible"
                + (f", {unknown} not known (counted feasible)" if unknown else ""),
                at_least(TARGET_SUCCESS),
            )
        )
        if figures["found_infeasible"]:
            out.append(
                (
                    f"{tree} found although infeasible",
                    figures["found_infeasible"],
                    "the feasibility sampling missed the pose the robot took",
                    at_most(0),
                )
            )
    wall_min = results["wall_time_s"] / 60
    now, total, workers = results["episodes_run_now"], results["episodes_total"], results["workers"]
    ran = f"{now} of {total} episodes run now, {workers} workers"
    if full_run and now == total:
        out.append(("wall time of the run (min)", rounded(wall_min), ran, at_most(TARGET_WALL_MIN)))
    else:
        out.append(("wall time of the run (min)", rounded(wall_min), ran))
    summed = rounded(results["episode_wall_s_total"] / 60)
    note = "each episode's own, summed over the workers and the runs that made them"
    out.append(("episodes' wall time (min)", summed, note))
    out.append(
        (
            "worker peak memory (MB)",
            results["worker_peak_rss_mb_max"],
            "largest of any worker",
            at_most(TARGET_PEAK_MB),
        )
    )
    out.append(
        (
            "explorations (wall s, total)",
            results["explore_wall_s_total"],
            f"{len(results['explorations'])} homes explored once",
        )
    )
    for tree, minutes in results.get("profile", {}).items():
        stages = ", ".join(
            f"{stage} {minutes[stage]:g}" + (f" (world {minutes['world']:g})" if stage == "ticks" else "")
            for stage in ("exploring", "ticks", "planning", "model", "feasibility", "other")
        )
        out.append((f"{tree} worker-minutes", minutes["episodes"], stages))
    if fault_free is not None:
        for tree, figures in aggregates.items():
            base = fault_free.get(tree)
            if base is not None:
                difference = rounded(abs(figures["OSR"] - base["OSR"]))
                note = f"against {base['episodes']} fault-free episodes"
                out.append(
                    (
                        f"{tree} OSR - fault-free OSR (points)",
                        difference,
                        note,
                        at_most(TARGET_FAULTY_OSR_POINTS),
                    )
                )
    return out


def names_rows(results: Mapping[str, Any]) -> list[Row]:
    """Per tree, the OSR of searches for names the catalogue lacks (a scene declares them under
    their everyday names) beside that of catalogue names, when the run has both."""
    from godhs_bt.catalogue import ITEMS

    out: list[Row] = []
    for tree in results["trees"]:
        episodes = [r for r in results["episodes"] if r["key"]["tree"] == tree]
        declared = [r for r in episodes if r["key"]["target"] not in ITEMS]
        catalogue = [r for r in episodes if r["key"]["target"] in ITEMS]
        if not declared or not catalogue:
            continue
        named, known = aggregate(declared), aggregate(catalogue)
        out.append(
            (
                f"{tree} OSR, declared names (%)",
                named["OSR"],
                f"{named['episodes']} searches; success {named['success']}%",
            )
        )
        out.append(
            (
                f"{tree} OSR, catalogue names (%)",
                known["OSR"],
                f"{known['episodes']} searches; success {known['success']}%",
            )
        )
        out.append(
            (
                f"{tree} OSR declared - catalogue names (points)",
                rounded(named["OSR"] - known["OSR"]),
                "a name the tables lack costs the search",
                at_most(TARGET_NAMES_OSR_POINTS),
            )
        )
    return out


def _fault_free(store: Any, results: Mapping[str, Any], targets: Sequence[Any]) -> dict[str, Any] | None:
    """For a run with faults: the same episodes' aggregates without them, when the store has them."""
    llm = str(results["llm"])
    if not llm.startswith("faulty:"):
        return None
    inner = llm.split(":", 2)[2]
    configs = _configs(
        results["trees"],
        targets,
        inner,
        results["fidelity"],
        results["seed"],
        results["explore_each"],
        store.explored_dir,
    )
    found = {
        tree: [r for c in configs if c.tree == tree and (r := store.get(c.id)) is not None]
        for tree in results["trees"]
    }
    if not all(len(found[tree]) == len([c for c in configs if c.tree == tree]) for tree in found):
        print(
            f"bench search: the fault-free ({inner}) episodes are not all in the store; run them to compare",
            file=sys.stderr,
        )
        return None
    return {tree: aggregate(rs) for tree, rs in found.items()}


def main(
    quick: bool,
    out_dir: Path,
    fidelity: str | None = None,
    trees: Sequence[str] | None = None,
    scenes: Sequence[str] | None = None,
    targets: Path | None = None,
    episodes: int | None = None,
    stride: int | None = None,
    workers: int | None = None,
    llm: str | None = None,
    seed: int | None = None,
    explore_each: bool = False,
    target_set: str | None = None,
) -> int:
    """``godhs-bt bench search``: run, write ``out_dir/search.json``, the table and the chart.

    ``target_set``: the shipped searches to run, ``bundled`` (the default) or ``generated``
    (:func:`~godhs_bt.episodes.targets.generated_targets_path`); ``targets``, a file of one's own.
    """
    from godhs_bt.episodes.targets import (
        default_targets_path,
        everyday_targets_path,
        generated_targets_path,
        load_targets,
    )

    trees = tuple(trees or TREES)
    if target_set is not None and targets is not None:
        raise GodhsError("give --set or --targets, not both: --set names a shipped target file")
    if target_set not in (None, *TARGET_SETS):
        raise GodhsError(f"unknown target set '{target_set}'", choices=TARGET_SETS)
    shipped = {
        "generated": generated_targets_path,
        "everyday": everyday_targets_path,
    }.get(target_set or "bundled", default_targets_path)()
    chosen = load_targets(targets or shipped)
    if scenes:
        known = sorted({t.scene for t in chosen})
        unknown = [s for s in scenes if s not in known]
        if unknown:
            raise GodhsError(
                f"--scenes {', '.join(unknown)}: the target file has no search there", choices=known
            )
        chosen = [t for t in chosen if t.scene in scenes]
    if quick:
        chosen = [t for t in chosen if t.scene == "studio"][:QUICK_TARGETS] or chosen[:QUICK_TARGETS]
    if stride is not None:
        if stride < 1:
            raise GodhsError(f"--stride must be at least 1, got {stride}")
        chosen = chosen[::stride]
    if episodes is not None:
        if episodes < 1:
            raise GodhsError(f"--episodes must be at least 1, got {episodes}")
        chosen = chosen[:episodes]
    if workers is None:
        workers = 1
    if workers < 1:
        raise GodhsError(f"--workers must be at least 1, got {workers}")
    llm = llm or "prior"
    from godhs_bt.episodes.store import EpisodeStore

    store = EpisodeStore(out_dir / "search_episodes")
    results = run(trees, chosen, store, workers, llm, fidelity or "kinematic", seed or 0, explore_each)
    results["quick"] = quick
    results["set"] = "file" if targets is not None else (target_set or "bundled")
    # The wall-time target is that of the bundled 81.
    full_run = (
        not quick
        and targets is None
        and target_set in (None, "bundled")
        and not scenes
        and episodes is None
        and stride is None
        and set(trees) == set(TREES)
    )
    fault_free = _fault_free(store, results, chosen)
    table_rows = rows(results, fault_free, full_run) + names_rows(results)
    name = "search" if llm == "prior" else f"search-{_slug(llm)}"
    results["targets"] = {
        row[0]: {"value": row[1], "target": str(row[3]) if len(row) == 4 else None} for row in table_rows
    }
    path = write_results(name, results, out_dir)
    picture = chart(results["aggregate"], out_dir / f"{name}.png")
    from godhs_bt.episodes.causes import causes_markdown

    markdown = table_i(results["aggregate"], llm) + "\n\n" + markdown_table(table_rows)
    failures = causes_markdown(results["episodes"])
    if failures:
        markdown += "\n\nWhy the searches that failed failed (their first cause):\n\n" + failures
    (out_dir / f"{name}.md").write_text(markdown + "\n", encoding="utf-8")
    print(markdown)
    print(f"\nwrote {path}, {out_dir / f'{name}.md'} and {picture}", flush=True)
    for line in missed_targets(table_rows):
        print(f"godhs-bt bench search: {line}", file=sys.stderr)
    return 0
