"""``godhs-bt report``: aggregate the episode records of a sweep (:mod:`godhs_bt.episodes.report`)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from godhs_bt.cli.options import comma_list

if TYPE_CHECKING:
    from godhs_bt.cli.options import Commands


def add_parser(commands: Commands) -> None:
    """Declare ``report`` and its options."""
    report = commands.add_parser(
        "report",
        help="aggregate the episode records of a sweep of searches",
        description="Aggregate the episodes of any sweep of searches, one row per combination of the "
        "--by axes: R_r, R_c, R_i and OSR in percent with 95% t intervals, success with its Wilson "
        "interval, median search wall and sim time, the episodes' wall time. With --pair A,B, also "
        "OSR(A) - OSR(B) over the episodes of the two trees with the same key but for the tree, with "
        "its t interval and a sign test. A Markdown table by default.",
    )
    report.add_argument(
        "results",
        nargs="+",
        type=Path,
        metavar="RESULTS",
        help="an episode store folder, its episodes.jsonl, or a results JSON with an 'episodes' list "
        "(e.g. results/search.json); several are merged by episode ID, the last one winning",
    )
    # The axes are listed here, not imported from godhs_bt.episodes.report: --help starts fast.
    report.add_argument(
        "--by",
        type=comma_list,
        metavar="AXIS,...",
        help="the axes of the rows (tree): tree, llm (the backend behind any faults), fault_rate, scene, "
        "target, seed, fidelity, prompts, misplaced, repeat; given, --pair is also made per group of them",
    )
    report.add_argument(
        "--pair", type=comma_list, metavar="A,B", help="compare trees A and B episode by episode"
    )
    report_form = report.add_mutually_exclusive_group()
    report_form.add_argument(
        "--md", dest="form", action="store_const", const="md", help="Markdown tables (the default)"
    )
    report_form.add_argument(
        "--csv",
        dest="form",
        action="store_const",
        const="csv",
        help="CSV of the groups; with --pair the pairs follow after one empty line",
    )
    report_form.add_argument(
        "--png", dest="form", action="store_const", const="png", help="a bar chart of OSR per group"
    )
    report.set_defaults(form="md")
    report.add_argument(
        "--out", type=Path, metavar="FILE", help="write here (default: stdout; for --png report.png)"
    )
    report.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """Aggregate the episode records and print or write the tables."""
    from godhs_bt.episodes.report import main

    return main(args.results, by=args.by, pair=args.pair, form=args.form, out=args.out)
