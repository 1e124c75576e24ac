"""``godhs-bt sweep``: run every episode of a sweep file on local processes or Ray
(:mod:`godhs_bt.episodes.sweep`), then print its table by the strategy axes that vary."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from godhs_bt.cli.exits import EXIT_FOUND

if TYPE_CHECKING:
    from godhs_bt.cli.options import Commands


def add_parser(commands: Commands) -> None:
    """Declare ``sweep`` and its options."""
    sweep = commands.add_parser(
        "sweep",
        help="run a sweep of search episodes",
        description="Run every episode of a sweep file (trees x scenes x targets x models x fault rates "
        "x prompts x seeds), locally or on Ray. The sweep is checked whole first; episodes are stored "
        "as they finish (OUT/episodes.jsonl), so a rerun, here or on a cluster, runs only the rest.",
    )
    sweep.add_argument(
        "config", metavar="CONFIG.yaml", help="the sweep file, or a shipped sweep's name (generated)"
    )
    sweep.add_argument(
        "--ray",
        nargs="?",
        const=True,
        default=False,
        metavar="ADDRESS",
        help="run on Ray: a local instance of --workers CPUs, or join the cluster at ADDRESS",
    )
    sweep.add_argument(
        "--workers", type=int, metavar="K", help="episodes at once (local: 1; Ray: the cluster's CPUs)"
    )
    sweep.add_argument(
        "--quick", action="store_true", help="only the first search of the sweep, with every tree and model"
    )
    sweep.add_argument(
        "--out", type=Path, metavar="DIR", help="the sweep's folder (results/sweeps/NAME of CONFIG.yaml)"
    )
    sweep.add_argument(
        "--check", action="store_true", help="check the sweep file and count its episodes; run nothing"
    )
    sweep.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """Check the sweep file, run the episodes not yet stored, print the table."""
    from godhs_bt.episodes.report import axis_value, groups, groups_markdown
    from godhs_bt.episodes.store import EpisodeStore
    from godhs_bt.episodes.sweep import load_sweep, resolve_sweep_path, run_sweep
    from godhs_bt.errors import GodhsError

    if args.workers is not None and args.workers < 1:
        raise GodhsError(f"--workers must be at least 1, got {args.workers}")
    config = resolve_sweep_path(args.config)
    # A shipped sweep's folder is named after it, not after its file.
    name = Path(args.config).stem if Path(args.config).is_file() else args.config
    folder = args.out if args.out is not None else Path("results") / "sweeps" / name
    sweep = load_sweep(config, folder)
    configs = list(sweep.configs)
    if args.quick:
        first = configs[0].target.key()
        configs = [c for c in configs if c.target.key() == first and c.seed == configs[0].seed]
    store = EpisodeStore(folder)
    to_run = sum(not store.finished(c.id) for c in configs)
    where = "Ray" if args.ray is True else f"the Ray cluster at {args.ray}" if args.ray else "local processes"
    print(f"sweep {sweep.describe()}", flush=True)
    if args.check:
        return EXIT_FOUND
    print(
        f"sweep: {len(configs)} episodes{' (--quick)' if args.quick else ''}, {len(configs) - to_run} "
        f"already in {store.path}, {to_run} to run on {where}",
        flush=True,
    )
    records = run_sweep(configs, store, workers=args.workers, ray=args.ray)
    # By the tree and whichever of the sweep's other strategy axes vary, not by home or target.
    by = ["tree"] + [
        axis
        for axis in ("llm", "fault_rate", "prompts", "fidelity")
        if len({str(axis_value(record, axis)) for record in records}) > 1
    ]
    print(groups_markdown(groups(records, by), by))
    print(
        f"\nthe records are in {store.path}; compare them with: godhs-bt report {folder} --by {','.join(by)}"
    )
    return EXIT_FOUND
