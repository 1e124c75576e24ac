"""``godhs-bt bench NAME``: run one benchmark of :mod:`godhs_bt.bench`.

The benchmarks are listed from :data:`godhs_bt.bench.SUMMARIES`, one line each, so that
``--help`` imports none of them. The options of single benchmarks are declared here once and
passed only to a benchmark whose ``main`` takes them; given to another, they are a usage error
that names the benchmarks they are for.
"""

from __future__ import annotations

import argparse
import importlib
import inspect
from pathlib import Path
from typing import TYPE_CHECKING, Any

from godhs_bt.cli.options import comma_list

if TYPE_CHECKING:
    from godhs_bt.cli.options import Commands


def add_parser(commands: Commands) -> None:
    """Declare ``bench`` and the options of its benchmarks."""
    from godhs_bt.bench import SUMMARIES

    bench = commands.add_parser(
        "bench",
        help="run a benchmark",
        description="Run a benchmark; writes results/NAME.json and prints a Markdown table. A figure "
        "that misses its target is marked in the table and named on stderr.",
        epilog="benchmarks:\n" + "\n".join(f"  {name:<10} {line}" for name, line in SUMMARIES.items()),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    bench.add_argument("name", metavar="NAME")
    bench.add_argument(
        "--quick", action="store_true", help="a short run (under a minute; bench search: a few)"
    )
    bench.add_argument("--out", type=Path, default=Path("results"), metavar="DIR", help="results folder")
    bench.add_argument(
        "--fidelity",
        choices=("dynamic", "kinematic"),
        help="the darko world's fidelity (bench explore, planner, search)",
    )
    bench.add_argument(
        "--all-features",
        action="store_true",
        help="bench planner: plan every carrier feature of the bundled scenes without executing; "
        "writes planner_all_features.json (with --quick, every 8th)",
    )
    search = bench.add_argument_group("bench search")
    search.add_argument(
        "--trees", type=comma_list, metavar="T,...", help="the tree specs (godhs,coverage,random,nearest)"
    )
    search.add_argument(
        "--scenes", type=comma_list, metavar="S,...", help="only the searches in these scenes"
    )
    search.add_argument(
        "--set",
        dest="target_set",
        choices=("bundled", "generated", "everyday"),
        help="the shipped searches: bundled (the 81 in the bundled homes, the default), generated "
        "(200 in 50 generated homes) or everyday (80 in 20 generated homes that declare everyday things "
        "the catalogue lacks)",
    )
    search.add_argument(
        "--targets", type=Path, metavar="FILE", help="a target file (default: the bundled 81)"
    )
    search.add_argument(
        "--episodes", type=int, metavar="N", help="only the first N searches of the target file"
    )
    search.add_argument(
        "--stride", type=int, metavar="K", help="every K-th search of the target file, from the first"
    )
    search.add_argument("--workers", type=int, metavar="K", help="worker processes (1)")
    search.add_argument(
        "--llm", metavar="BACKEND", help="prior (the default), ollama:MODEL, faulty:RATE:BACKEND"
    )
    search.add_argument("--seed", type=int, metavar="N", help="the worlds' seed (0)")
    search.add_argument(
        "--explore-each", action="store_true", help="explore in every episode, not once per home"
    )
    bench.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """Run the benchmark NAME with the options it takes; returns its exit code."""
    from godhs_bt.bench import BENCHMARKS
    from godhs_bt.errors import GodhsError

    if args.name not in BENCHMARKS:
        raise GodhsError(f"unknown benchmark '{args.name}'", choices=BENCHMARKS)
    module = importlib.import_module(BENCHMARKS[args.name])
    # The options of one benchmark only: each is passed when given, and is an error for a
    # benchmark that does not take it.
    takes = inspect.signature(module.main).parameters
    options: dict[str, Any] = {}
    for option, owners in _BENCH_OPTIONS.items():
        value = getattr(args, option)
        if value is None or value is False:
            continue
        if option not in takes:
            flag = _FLAGS.get(option, "--" + option.replace("_", "-"))
            raise GodhsError(f"bench {args.name} has no {flag} (it is for bench {owners})")
        options[option] = value
    return int(module.main(quick=args.quick, out_dir=args.out, **options))


# Options whose flag is not their name.
_FLAGS = {"target_set": "--set"}
# The options of single benchmarks, and which take them (for the message when another is given one).
_BENCH_OPTIONS = {
    "fidelity": "explore, planner and search",
    "all_features": "planner",
    "trees": "search",
    "scenes": "search",
    "target_set": "search",
    "targets": "search",
    "episodes": "search",
    "stride": "search",
    "workers": "search",
    "llm": "search",
    "seed": "search",
    "explore_each": "search",
}
