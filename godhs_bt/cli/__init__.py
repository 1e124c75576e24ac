"""The ``godhs-bt`` command line: run, render, nodes, bench, scene.

Exit codes: 0 the search found the target (or a non-search tree succeeded),
1 it ended without success, 2 a usage, spec or config error or a language
model that cannot be reached (a message, no traceback), 3 an internal error
(the traceback with ``--debug``).

Heavy modules are imported inside the commands that need them, so that
``godhs-bt --help`` starts fast.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import inspect
import logging
import os
import sys
import time
import traceback
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from godhs_bt.vocabulary import FOUND_KEY

EXIT_FOUND, EXIT_NOT_FOUND, EXIT_USAGE, EXIT_INTERNAL = 0, 1, 2, 3
# 128 + SIGINT, as a shell reports a program that Ctrl-C ended.
EXIT_INTERRUPTED = 130


def _version() -> str:
    from importlib import metadata

    try:
        return metadata.version("godhs-bt")
    except metadata.PackageNotFoundError:
        from godhs_bt import __version__

        return __version__


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="godhs-bt",
        description="Behaviour trees for language-guided object search (GODHS): run, render and "
        "inspect tree specs.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {_version()}")
    parser.add_argument("--debug", action="store_true", help="show tracebacks of internal errors")
    # --debug is taken after the subcommand too; there it must not reset one given before it.
    debug = argparse.ArgumentParser(add_help=False)
    debug.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS)
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")
    commands.required = True
    real_add_parser = commands.add_parser

    def add_parser(name: str, **kwargs: Any) -> argparse.ArgumentParser:
        return real_add_parser(name, parents=[debug, *kwargs.pop("parents", [])], **kwargs)

    commands.add_parser = add_parser  # type: ignore[method-assign]

    run = commands.add_parser(
        "run",
        help="run a tree spec",
        description="Run a tree spec in its world until it succeeds, fails or a budget runs out. "
        "SPEC is a file or the name of a bundled tree (e.g. demo).",
    )
    run.add_argument("spec", metavar="SPEC")
    run.add_argument("--tree", help="the tree to run (default: the spec's main tree)")
    run.add_argument("--status", action="store_true", help="print the live status tree and reorder events")
    run.add_argument("--every", type=int, default=10, metavar="N", help="with --status: every N ticks (10)")
    run.add_argument("--ascii", action="store_true", help="ASCII instead of unicode")
    run.add_argument("--max-ticks", type=int, default=100_000, metavar="N", help="tick budget (100000)")
    run.add_argument("--max-wall-s", type=float, default=600.0, metavar="S", help="wall-clock budget (600)")
    run.add_argument(
        "--rate", type=float, default=10.0, metavar="HZ", help="ticks per second without a world (10)"
    )
    run.add_argument(
        "--llm-time",
        choices=("wall", "paused", "free"),
        default="wall",
        help="the world's time while the model answers: with the wall clock (default), paused, or free",
    )
    run.add_argument("--seed", type=int, default=0, help="random seed of the world (0)")
    run.add_argument("--gui", action="store_true", help="open the simulator's window (world type darko)")
    run.add_argument(
        "--fidelity", choices=("dynamic", "kinematic"), help="how the darko world moves the robot (dynamic)"
    )
    run.add_argument(
        "--scene", metavar="NAME|FILE", help="the home of the darko world: a bundled scene or a scene file"
    )
    run.add_argument(
        "--target", metavar="TYPE", help="the object to search for: --set target=TYPE (trees that search)"
    )
    _add_llm_options(run)
    run.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="set a blackboard entry the spec uses before the run (VALUE is read as YAML); repeatable",
    )
    run.add_argument(
        "--set-new",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="set a blackboard entry that no node reads (for your own behaviours); repeatable",
    )
    run.add_argument(
        "--log", type=Path, metavar="FILE", help="episode log (default: runs/SPEC-TIME-ID.jsonl)"
    )
    run.add_argument("--append-log", action="store_true", help="append to --log FILE if it exists")
    run.add_argument("--no-log", action="store_true", help="write no episode log")

    render = commands.add_parser(
        "render", help="print a spec's tree", description="Print the static tree of a spec."
    )
    render.add_argument("spec", metavar="SPEC")
    render.add_argument("--tree", help="the tree to render (default: the spec's main tree)")
    render.add_argument("--ascii", action="store_true", help="ASCII instead of unicode")
    render.add_argument(
        "--dot",
        type=Path,
        metavar="FILE",
        help="also write DOT to FILE, and PNG and SVG beside it with graphviz",
    )

    nodes = commands.add_parser(
        "nodes",
        help="list the behaviour types",
        description="List every registered behaviour type with its parameters and blackboard keys.",
    )
    nodes.add_argument("type_id", nargs="?", metavar="TYPE", help="show one type in full")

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
        "--trees", type=_comma_list, metavar="T,...", help="the tree specs (godhs,coverage,random,nearest)"
    )
    search.add_argument(
        "--scenes", type=_comma_list, metavar="S,...", help="only the searches in these scenes"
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
        type=_comma_list,
        metavar="AXIS,...",
        help="the axes of the rows (tree): tree, llm (the backend behind any faults), fault_rate, scene, "
        "target, seed, fidelity, prompts, misplaced, repeat; given, --pair is also made per group of them",
    )
    report.add_argument(
        "--pair", type=_comma_list, metavar="A,B", help="compare trees A and B episode by episode"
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

    sweep = commands.add_parser(
        "sweep",
        help="run a sweep of search episodes",
        description="Run every episode of a sweep file (trees x scenes x targets x models x fault rates "
        "x prompts x seeds), locally or on Ray. The sweep is checked whole first; episodes are stored "
        "as they finish (OUT/episodes.jsonl), so a rerun, here or on a cluster, runs only the rest.",
    )
    sweep.add_argument("config", type=Path, metavar="CONFIG.yaml", help="the sweep file")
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

    ask = commands.add_parser(
        "ask",
        help="ask the language model one question",
        description="Run one query of the reasoning layer and print the prompt (on request), the raw "
        "reply, the corrections and the final answer.",
    )
    ask.add_argument("kind", metavar="KIND", help="infer_room, sort_rooms, classify_carriers, sort_carriers, "
                     "reason_features")  # fmt: skip
    ask.add_argument("--target", help="the object searched for")
    ask.add_argument("--candidates", required=True, help="the allowed answers, comma-separated")
    ask.add_argument(
        "--objects", default="", help="objects seen (comma-separated; reason_features: the carrier)"
    )
    ask.add_argument("--room", help="the type of the room the candidates are in (context)")
    ask.add_argument(
        "--room-objects",
        default="",
        metavar="ROOM=A,B;ROOM=C",
        help="sort_rooms: the objects seen in each room, e.g. 'kitchen=fridge,oven;bedroom=bed' (context)",
    )
    ask.add_argument(
        "--searched", default="", help="candidates already searched in vain, comma-separated (context)"
    )
    ask.add_argument("--show-prompt", action="store_true", help="print the rendered prompt")
    ask.add_argument("--json", action="store_true", help="print one JSON object; 'answer' holds the list")
    _add_llm_options(ask)

    evaluate = commands.add_parser(
        "eval-reasoner",
        help="score a backend against human placements (--annotations) or by its searches (--scene)",
        description="With --annotations: ask sort_carriers for every (room, object) that annotators placed "
        "in the room and report top-1 agreement with their majority first choice, its mean reciprocal rank "
        "and Kendall tau against their mean positive rank. With --scene (instead): rank every item's room, "
        "carrier and feature, and report top-1 and MRR per level and the expected R_r, R_c, R_i and OSR "
        "of searching in these orders, per scene and the mean, for the backend and each --baseline. "
        "As JSON, or a Markdown table with --md.",
    )
    evaluate.add_argument(
        "--annotations", type=Path, metavar="FILE", help="placements in Housekeep's format (or --scene)"
    )
    evaluate.add_argument(
        "--scene",
        action="append",
        default=[],
        metavar="FILE|NAME",
        help="a scene file or bundled scene to search (repeatable; instead of --annotations)",
    )
    evaluate.add_argument(
        "--baseline",
        action="append",
        default=[],
        choices=("given", "random"),
        help="with --scene: also score a baseline: the candidates in their given order, or in a seeded "
        "random order (repeatable)",
    )
    evaluate.add_argument("--seed", type=int, default=0, help="seed of the random baseline (0)")
    evaluate.add_argument("--md", action="store_true", help="a Markdown table instead of JSON")
    evaluate.add_argument("--limit", type=int, metavar="N", help="score only the first N pairs")
    evaluate.add_argument(
        "--folds",
        type=int,
        metavar="K",
        help="split the annotators into K groups; score on each the prior derived from the others",
    )
    _add_llm_options(evaluate)

    scene = commands.add_parser(
        "scene",
        help="generate, check or draw a scene",
        description="Scene files: generate one from a seed, check one, or draw its plan as a PNG. "
        "FILE is a scene file or the name of a bundled scene.",
    )
    scene_commands = scene.add_subparsers(dest="scene_command", metavar="SUBCOMMAND")
    scene_commands.required = True
    generate = scene_commands.add_parser(
        "generate", help="write a random valid scene", description="Write a scene drawn from a seed."
    )
    generate.add_argument(
        "--seed", type=int, default=0, help="random seed (0); the same seed gives the same scene"
    )
    generate.add_argument("--rooms", type=int, default=5, metavar="K", help="number of rooms, 2 to 30 (5)")
    generate.add_argument(
        "--placements", type=Path, metavar="FILE", help="placement table of items (default: the shipped one)"
    )
    generate.add_argument(
        "-o", "--output", type=Path, required=True, metavar="FILE", help="the scene file to write"
    )
    check = scene_commands.add_parser(
        "check", help="check a scene file", description="Load a scene and print counts."
    )
    check.add_argument("file", metavar="FILE")
    show = scene_commands.add_parser(
        "show", help="draw a scene's plan", description="Draw a scene top-down as PNG."
    )
    show.add_argument("file", metavar="FILE")
    show.add_argument("--png", type=Path, required=True, metavar="OUT", help="the PNG to write")

    map_show = _show_command(
        commands,
        ("map", "draw what an exploration mapped", "Draw the map of an episode log."),
        ("draw an episode's map", "Draw the occupancy map, the rooms with their inferred types, the robot's "
         "path and the carriers with their IDs, from an episode log of an exploration."),
    )  # fmt: skip
    map_show.add_argument("log", type=Path, metavar="LOG", help="the episode log (JSON lines)")
    map_show.add_argument("--png", type=Path, required=True, metavar="OUT", help="the PNG to write")

    plan_show = _show_command(
        commands,
        ("plan", "draw a feature's pose plan", "Plan one feature of a carrier and draw it."),
        ("draw a feature's plan", "Plan one feature of one carrier of a scene as the tree does and draw it "
         "from above and from the side: the carrier cloud, the feature map, the EE poses as camera "
         "frusta, the CH poses and both tours."),
    )  # fmt: skip
    plan_show.add_argument("--scene", required=True, metavar="NAME|FILE", help="a bundled scene or a file")
    plan_show.add_argument("--carrier", required=True, metavar="ID", help="the carrier's ID in the scene")
    plan_show.add_argument("--feature", required=True, metavar="F", help="top, bottom, sides or inside")
    plan_show.add_argument("--order", default="both", metavar="ORDER",
                           help="unsorted, ee, ch, both (default) or optimal")  # fmt: skip
    plan_show.add_argument("--png", type=Path, required=True, metavar="OUT", help="the PNG to write")
    return parser


def _show_command(
    commands: Any, command: tuple[str, str, str], show: tuple[str, str]
) -> argparse.ArgumentParser:
    """``godhs-bt COMMAND show``: the command (name, help, description) and its show subcommand
    (help, description), whose parser is returned for its arguments."""
    name, help_text, description = command
    parser = commands.add_parser(name, help=help_text, description=description)
    subcommands = parser.add_subparsers(dest=f"{name}_command", metavar="SUBCOMMAND")
    subcommands.required = True
    return subcommands.add_parser("show", help=show[0], description=show[1])


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``godhs-bt``; returns the exit code."""
    from godhs_bt.deps import one_blas_thread

    one_blas_thread()
    args = _parser().parse_args(argv)
    from godhs_bt.errors import GodhsError

    _show_log_messages()

    try:
        handlers = {
            "run": _run,
            "render": _render,
            "nodes": _nodes,
            "bench": _bench,
            "report": _report,
            "sweep": _sweep,
            "scene": _scene,
            "map": _map,
            "plan": _plan,
            "ask": _ask,
            "eval-reasoner": _eval_reasoner,
        }
        handler = handlers[args.command]
        return handler(args)
    except GodhsError as exc:
        print(f"godhs-bt: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("godhs-bt: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        # The reader went away (e.g. `| head`): stop quietly, as Unix tools do.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_NOT_FOUND
    except Exception as exc:
        print(f"godhs-bt: internal error: {type(exc).__name__}: {exc}", file=sys.stderr)
        if args.debug:
            traceback.print_exc()
        else:
            print("godhs-bt: run again with --debug for the traceback", file=sys.stderr)
        return EXIT_INTERNAL


class _AfterStdout(logging.StreamHandler):
    """Writes log messages to stderr after what stdout holds, so they print in the order they happened."""

    def emit(self, record: logging.LogRecord) -> None:
        sys.stdout.flush()
        super().emit(record)


def _show_log_messages() -> None:
    """Warnings of godhs-bt's modules (a fallback answer, a skipped entry point) on stderr, in order."""
    logger = logging.getLogger("godhs_bt")
    if not any(isinstance(h, _AfterStdout) for h in logger.handlers):
        handler = _AfterStdout(sys.stderr)
        handler.setLevel(logging.WARNING)
        handler.setFormatter(logging.Formatter("godhs-bt: %(levelname)s: %(message)s"))
        logger.addHandler(handler)


def _load(spec_arg: str) -> Any:
    from godhs_bt.bt.spec import load_spec, resolve_spec_path

    return load_spec(resolve_spec_path(spec_arg))


def _new_log_path(spec_label: str) -> Path:
    """runs/SPEC-DATE-TIME.MS-ID.jsonl: never the name of another run's log, however quick the runs."""
    import uuid

    now = time.time()
    stamp = time.strftime("%Y%m%d-%H%M%S", time.localtime(now)) + f".{int(now * 1000) % 1000:03d}"
    return Path("runs") / f"{Path(spec_label).stem}-{stamp}-{uuid.uuid4().hex[:6]}.jsonl"


def _parse_sets(items: list[str], option: str) -> dict[str, Any]:
    from godhs_bt import yaml_lines
    from godhs_bt.errors import GodhsError
    from godhs_bt.params import absolute_key

    entries = {}
    for item in items:
        key, sep, text = item.partition("=")
        if not sep or not key:
            raise GodhsError(f"{option} takes KEY=VALUE, got {item!r}")
        try:
            entries[absolute_key(key.strip())] = yaml_lines.load(text) if text else ""
        except yaml_lines.YamlError as exc:
            raise GodhsError(f"{option} {key}: the value is not valid YAML: {exc.problem}") from None
    return entries


def _run(args: argparse.Namespace) -> int:
    from godhs_bt.bt.render import tree_text
    from godhs_bt.bt.runner import Episode, tree_keys
    from godhs_bt.bt.spec import dispose
    from godhs_bt.errors import GodhsError
    from godhs_bt.params import absolute_key
    from godhs_bt.session import Session

    if args.every < 1 or args.max_ticks < 1:
        raise GodhsError("--every and --max-ticks must be at least 1")
    for option, value in (("--max-wall-s", args.max_wall_s), ("--rate", args.rate)):
        if not 0 < value < float("inf"):
            raise GodhsError(f"{option} must be a number more than 0, got {value:g}")
    spec = _load(args.spec)
    world_settings: dict[str, Any] = {}
    if args.gui:
        world_settings["gui"] = True
    if args.fidelity is not None:
        world_settings["fidelity"] = args.fidelity
    if args.scene is not None:
        world_settings["scene"] = args.scene
    if world_settings and spec.world is None:
        options = " and ".join(f"--{key}" for key in world_settings)
        raise GodhsError(f"{options} need a world: this spec has no 'world' section")
    entries = _parse_sets(args.set, "--set")
    if args.target is not None:
        entries[absolute_key("target")] = args.target
    probe = spec.build(args.tree)
    used = set(spec.initial_blackboard(args.tree)) | tree_keys(probe)
    dispose(probe)
    unknown = sorted(key for key in entries if key not in used)
    if unknown:
        raise GodhsError(
            f"--set {', '.join(k.lstrip('/') for k in unknown)}: no node of this spec reads it "
            "(a typo?); use --set-new for an entry only your own code reads",
            choices=[key.lstrip("/") for key in used],
        )
    entries.update(_parse_sets(args.set_new, "--set-new"))
    log_path = None
    if not args.no_log:
        log_path = args.log or _new_log_path(spec.source.label)
    session = Session(
        spec,
        tree=args.tree,
        world_settings=world_settings or None,
        blackboard=entries,
        seed=args.seed,
        log=log_path,
        append_log=args.append_log,
        rate_hz=args.rate,
        llm_time=args.llm_time,
        **_llm_options(args),
    )
    episode = session.episode

    def show_event(event: dict[str, Any]) -> None:
        # Errors and recoveries always (a model that cannot be reached, a refused motion, a base
        # backing off a contact), on stderr after what stdout printed before them; reorders with
        # the live status.
        if event["event"] == "error" and event.get("node") is not None:
            sys.stdout.flush()
            print(
                f"godhs-bt: tick {event['tick']}: error in {event['node']}: {event['message']}",
                file=sys.stderr,
            )
        elif event["event"] == "recovery":
            sys.stdout.flush()
            print(
                f"godhs-bt: tick {event['tick']}: recovery in {event['node']}: {event['message']}",
                file=sys.stderr,
            )
        elif event["event"] == "reorder" and args.status:
            print(f"tick {event['tick']}: {event['node']} reordered: {event['reason']}")
            print(f"    {' > '.join(event['old'])}  ->  {' > '.join(event['new'])}")

    episode.events.listen(show_event)
    recorded: list[dict[str, Any]] = []

    def record(event: dict[str, Any]) -> None:
        # What a search's summary counts: its marks, the model's answers, what it found, the
        # robot's path and where the exploration ended (its map with the trajectory).
        if event["event"] in ("search", "llm", "path") or (
            (event["event"] == "write" and event.get("key") == FOUND_KEY)
            or (event["event"] == "map" and "trajectory" in event)
        ):
            recorded.append(event)

    episode.events.listen(record)

    def show_status(ep: Episode) -> None:
        if ep.ticks % args.every == 0:
            print(f"--- tick {ep.ticks}, sim time {ep.events.sim_time_s:.1f} s")
            print(tree_text(ep.root, status=True, ascii_only=args.ascii))

    shown_at, shown_width = [0.0], [0]

    def show_progress(ep: Episode) -> None:
        # One line, rewritten about once a second on a terminal: where the tree is now.
        now = time.monotonic()
        if now - shown_at[0] < 1.0:
            return
        shown_at[0] = now
        running = [n for n in ep.root.iterate() if n.status.name == "RUNNING" and not n.children]
        where = running[-1].name if running else ep.root.name
        line = f"tick {ep.ticks}, {ep.events.sim_time_s:.0f} s simulated: {where}"[:120]
        print("\r" + line.ljust(shown_width[0]), end="", flush=True)
        shown_width[0] = len(line)

    def show_final(ep: Episode) -> None:
        # Before the runner stops what is still running, so the last statuses are shown.
        print(f"--- final, tick {ep.ticks}")
        print(tree_text(ep.root, status=True, ascii_only=args.ascii))

    with session:
        result = session.run(
            max_ticks=args.max_ticks,
            max_wall_s=args.max_wall_s,
            on_tick=show_status if args.status else (show_progress if sys.stdout.isatty() else None),
            on_end=show_final if args.status else None,
            handle_signals=True,
        )
    if shown_width[0]:
        print("\r" + " " * shown_width[0] + "\r", end="")
    waiting = ""
    if result.llm_wall_s > 0:
        waiting = (
            f", {result.llm_wall_s:.2f} s waiting for the model ({result.llm_sim_s:.1f} s simulated, "
            f"llm_time {args.llm_time})"
        )
    print(
        f"outcome: {result.outcome.value} ({result.reason}) after {result.ticks} ticks, "
        f"{result.sim_time_s:.1f} s simulated, {result.wall_time_s:.2f} s wall{waiting}, "
        f"{len(result.reorders)} reorder(s)"
    )
    if session.log is not None:
        print(f"episode log: {session.log.path}")
    _search_summary(session, recorded, result, {**spec.initial_blackboard(args.tree), **entries})
    if result.error is not None and result.user_error:
        print(f"godhs-bt: error: {result.error.partition(': ')[2]}", file=sys.stderr)
        return EXIT_USAGE
    if result.error is not None:
        print(f"godhs-bt: internal error: {result.error}", file=sys.stderr)
        if args.debug and result.traceback:
            print(result.traceback, file=sys.stderr)
        elif not args.debug:
            hint = "run again with --debug for the traceback (it is also in the log)"
            print(f"godhs-bt: {hint}", file=sys.stderr)
    return result.outcome.exit_code


def _search_summary(session: Any, events: list[dict[str, Any]], result: Any, entries: dict[str, Any]) -> None:
    """For a search (its tree marked what it searched) in a world with a scene: print the search's
    figures and write them as JSON beside the episode log (SPEC-TIME-ID.summary.json), with a
    picture of the map. ``entries``: the run's initial blackboard (the spec's, then --set's)."""
    import json

    from godhs_bt.errors import GodhsError
    from godhs_bt.metrics import search_summary
    from godhs_bt.params import absolute_key

    scene_model = getattr(session.world, "scene_model", None)
    if scene_model is None or not any(e["event"] == "search" for e in events):
        return
    target = entries.get(absolute_key("target"))
    summary = search_summary(events, scene_model.scene, target)
    summary.update(
        outcome=result.outcome.value,
        sim_time_s=round(result.sim_time_s, 2),
        wall_time_s=round(result.wall_time_s, 2),
        scene=scene_model.scene.name,
    )
    item = summary["found_item"]
    where = f" ({item['type']} on the {item['feature']} of {item['carrier']})" if item else ""
    print(
        f"search: {'found' if summary['found'] else 'not found'} {target}{where}; "
        f"R_r {summary['R_r']:.1f}%, R_c {summary['R_c']:.1f}%, R_i {summary['R_i']:.1f}%, "
        f"OSR {summary['OSR']:.1f}%; {_paths_text(summary)}{summary['sim_time_s']:.1f} s simulated, "
        f"{summary['wall_time_s']:.1f} s wall; {summary['llm_calls']} LLM calls, "
        f"{summary['llm_corrections']} corrected, {summary['llm_fallbacks']} fallbacks"
    )
    if session.log is not None:
        from godhs_bt.map_view import draw

        path = session.log.path.with_suffix(".summary.json")
        path.write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
        print(f"search summary: {path}")
        try:
            picture = draw(session.log.path, session.log.path.with_suffix(".png"))
        except GodhsError as exc:  # a search that ended before its exploration did
            print(f"search map: none ({exc})")
        else:
            print(f"search map: {picture}")


def _paths_text(summary: dict[str, Any]) -> str:
    """The path lengths of a summary for its line, e.g. "base 80.1 m (search 12.0 m), EE 9.5 m; "."""
    parts = []
    for name, key in (("base", "base_path_m"), ("EE", "ee_path_m")):
        if summary[key] is None:
            continue
        search = summary[f"search_{key}"]
        during = f" (search {search:.1f} m)" if search is not None else ""
        parts.append(f"{name} {summary[key]:.1f} m{during}")
    return ", ".join(parts) + "; " if parts else ""


def _render(args: argparse.Namespace) -> int:
    from godhs_bt.bt.render import graphviz_available, tree_text, write_dot

    spec = _load(args.spec)
    root = spec.build(args.tree)
    print(tree_text(root, ascii_only=args.ascii))
    if args.dot is not None:
        written = write_dot(root, args.dot)
        print("wrote " + ", ".join(str(p) for p in written))
        if not graphviz_available():
            print("graphviz is not installed, so no PNG or SVG: install it with `apt-get install graphviz`")
    return EXIT_FOUND


def _nodes(args: argparse.Namespace) -> int:
    from godhs_bt.bt.registry import default_registry
    from godhs_bt.bt.spec import NODE_KINDS
    from godhs_bt.world import world_types

    registry = default_registry()
    kinds = world_types()
    if args.type_id:
        # A type of a world's own (the fake world's GoToPlace) is found there too.
        for kind in kinds.values():
            registry = registry.with_modules(kind.behaviours)
        print(describe_type(registry.get(args.type_id), full=True))
        return EXIT_FOUND
    for btype in registry:
        print(describe_type(btype))
        print()
    for kind in kinds.values():
        own = registry.with_modules(kind.behaviours)
        for btype in own:
            if btype.type_id not in registry:
                print(describe_type(btype) + f"\n  only in worlds of type {kind.name}")
                print()
    print("world types:")
    for kind in kinds.values():
        print(f"  {kind.name}: {kind.doc}; provides {', '.join(c.__name__ for c in kind.provides)}")
    print("node kinds: " + ", ".join(NODE_KINDS) + " (see the README's tree spec reference)")
    return EXIT_FOUND


def describe_type(btype: Any, full: bool = False) -> str:
    """A behaviour type's parameters and keys, as ``godhs-bt nodes`` prints them."""
    import inspect

    lines = [f"{btype.type_id}  ({btype.origin})", f"  {btype.doc}"]
    if full:
        factory_doc = inspect.getdoc(btype.factory) if inspect.isclass(btype.factory) else None
        if factory_doc and "\n" in factory_doc:
            lines += ["  " + line for line in factory_doc.splitlines()[1:] if line.strip()]
    for param in btype.params:
        default = "required" if param.required else f"default {param.default!r}"
        refs = "" if param.ref_ok else ", literal only"
        lines.append(f"  param {param.name}: {param.type_name} ({default}{refs}) - {param.doc}")
    for key in btype.keys:
        default = f"default {key.default}" if key.default else "remapping required"
        logged = ", logged" if key.log else ""
        writer = f", needs a value: {key.written_by} first" if key.written_by else ""
        lines.append(f"  key   {key.name}: {key.access} ({default}{logged}{writer}) - {key.doc}")
    if not btype.params and not btype.keys:
        lines.append("  (no parameters)")
    if btype.requires:
        lines.append("  requires " + ", ".join(c.__name__ for c in btype.requires))
    return "\n".join(lines)


def _bench(args: argparse.Namespace) -> int:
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
            flag = "--" + option.replace("_", "-")
            raise GodhsError(f"bench {args.name} has no {flag} (it is for bench {owners})")
        options[option] = value
    return int(module.main(quick=args.quick, out_dir=args.out, **options))


# The options of single benchmarks, and which take them (for the message when another is given one).
_BENCH_OPTIONS = {
    "fidelity": "explore, planner and search",
    "all_features": "planner",
    "trees": "search",
    "scenes": "search",
    "targets": "search",
    "episodes": "search",
    "stride": "search",
    "workers": "search",
    "llm": "search",
    "seed": "search",
    "explore_each": "search",
}


def _report(args: argparse.Namespace) -> int:
    from godhs_bt.episodes.report import main

    return main(args.results, by=args.by, pair=args.pair, form=args.form, out=args.out)


def _scene_counts(scene: Any) -> str:
    counts = (len(scene.rooms), len(scene.doors), len(scene.carriers), len(scene.items))
    return "{} rooms, {} doors, {} carriers, {} items".format(*counts)


def _sweep(args: argparse.Namespace) -> int:
    from godhs_bt.episodes.report import axis_value, groups, groups_markdown
    from godhs_bt.episodes.store import EpisodeStore
    from godhs_bt.episodes.sweep import load_sweep, run_sweep
    from godhs_bt.errors import GodhsError

    if args.workers is not None and args.workers < 1:
        raise GodhsError(f"--workers must be at least 1, got {args.workers}")
    folder = args.out if args.out is not None else Path("results") / "sweeps" / args.config.stem
    sweep = load_sweep(args.config, folder)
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


def _scene(args: argparse.Namespace) -> int:
    from godhs_bt.errors import GodhsError
    from godhs_bt.sim.scene import load_scene, loads_scene, resolve_scene_path

    if args.scene_command == "generate":
        from godhs_bt.sim.generator import generate, load_placements

        placements = load_placements(args.placements) if args.placements is not None else None
        text = generate(args.seed, args.rooms, placements)
        try:
            args.output.parent.mkdir(parents=True, exist_ok=True)
            args.output.write_text(text, encoding="utf-8")
        except OSError as exc:
            raise GodhsError(f"cannot write {args.output}: {exc}") from None
        print(f"wrote {args.output}: {_scene_counts(loads_scene(text, str(args.output)))}")
        return EXIT_FOUND
    scene = load_scene(resolve_scene_path(args.file))
    if args.scene_command == "check":
        print(f"{scene.source}: ok, {_scene_counts(scene)}")
        return EXIT_FOUND
    from godhs_bt.sim.topdown import draw

    print(f"wrote {draw(scene, args.png)}: {_scene_counts(scene)}")
    return EXIT_FOUND


def _map(args: argparse.Namespace) -> int:
    from godhs_bt.map_view import draw

    print(f"wrote {draw(args.log, args.png)}")
    return 0


def _plan(args: argparse.Namespace) -> int:
    from godhs_bt.plan_view import draw

    print(f"wrote {draw(args.scene, args.carrier, args.feature, args.png, args.order)}")
    return 0


def _add_llm_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--llm",
        default="prior",
        metavar="BACKEND",
        help="prior (offline, the default), ollama:MODEL, openai:MODEL or faulty:RATE:BACKEND",
    )
    parser.add_argument(
        "--llm-host",
        metavar="URL",
        help="the model server (default: OLLAMA_HOST or localhost for ollama, OPENAI_BASE_URL for openai)",
    )
    parser.add_argument("--llm-timeout-s", type=float, default=60.0, metavar="S", help="per call (60)")
    parser.add_argument(
        "--prompts", type=Path, metavar="DIR", help="a folder of prompts replacing the shipped ones"
    )
    parser.add_argument(
        "--cache", type=Path, metavar="FILE", help="reply cache (default for ollama: the user cache folder)"
    )
    parser.add_argument("--no-cache", action="store_true", help="never read or write cached replies")


def _llm_options(args: argparse.Namespace) -> dict[str, Any]:
    """The language-model options of ``run``, ``ask`` and ``eval-reasoner``, as Session takes them."""
    from godhs_bt.session import DEFAULT_CACHE

    return {
        "llm": args.llm,
        "llm_host": args.llm_host,
        "llm_timeout_s": args.llm_timeout_s,
        "prompts": args.prompts,
        "cache": None if args.no_cache else (args.cache or DEFAULT_CACHE),
    }


def _ask(args: argparse.Namespace) -> int:
    import json

    from godhs_bt.errors import GodhsError
    from godhs_bt.reasoning.pipeline import ask
    from godhs_bt.reasoning.query import QUERY_KINDS, Query

    if args.kind not in QUERY_KINDS:
        raise GodhsError(f"unknown query kind '{args.kind}'", choices=QUERY_KINDS)
    candidates = _comma_list(args.candidates)
    objects = _comma_list(args.objects)
    if not candidates:
        raise GodhsError("--candidates needs at least one candidate, e.g. --candidates fridge,table")
    if args.kind != "infer_room" and not args.target:
        raise GodhsError(f"{args.kind} needs --target, the object searched for")
    from godhs_bt.session import open_services

    query = Query(
        args.kind,
        candidates,
        target=args.target,
        objects=objects,
        room=args.room or None,
        room_objects=_room_objects(args.room_objects),
        searched=_comma_list(args.searched),
    )
    with contextlib.closing(open_services(**_llm_options(args))) as services:
        assert services.llm is not None
        answer = ask(query, services.llm, prompts=services.prompts, cache=services.cache)
    if args.json:
        from godhs_bt.bt.episode_log import to_jsonable

        record = {
            "query": query,
            "answer": answer.answer,
            "fallback": answer.fallback,
            "corrected": answer.corrected,
            "labels": answer.labels,
            "unknown": answer.unknown,
            "attempts": answer.attempts,
        }
        print(json.dumps(record, default=to_jsonable))
        return EXIT_FOUND
    for number, attempt in enumerate(answer.attempts, 1):
        if args.show_prompt:
            for message in attempt.messages:
                print(f"--- prompt {number} ({message.get('role')})\n{message.get('content')}")
        print(f"--- reply {number}{' (cached)' if attempt.cached else ''}\n{attempt.reply}")
        if attempt.errors:
            print("--- errors: " + "; ".join(attempt.errors))
        if attempt.corrections:
            print("--- corrections: " + "; ".join(attempt.corrections))
    print(("fallback: " if answer.fallback else "answer: ") + ", ".join(answer.answer))
    return EXIT_FOUND


def _comma_list(text: str) -> tuple[str, ...]:
    return tuple(item.strip() for item in text.split(",") if item.strip())


def _room_objects(text: str) -> tuple[tuple[str, tuple[str, ...]], ...]:
    """``--room-objects 'kitchen=fridge,oven;bedroom=bed'`` as Query.room_objects."""
    from godhs_bt.errors import GodhsError

    rooms: dict[str, tuple[str, ...]] = {}
    for entry in (e.strip() for e in text.split(";")):
        if not entry:
            continue
        room, sep, labels = entry.partition("=")
        if not sep or not room.strip():
            raise GodhsError(
                f"--room-objects takes ROOM=LABEL,LABEL;ROOM=LABEL, e.g. 'kitchen=fridge,oven;bedroom=bed', "
                f"got {entry!r}"
            )
        if room.strip() in rooms:
            raise GodhsError(f"--room-objects names the room {room.strip()!r} twice")
        rooms[room.strip()] = _comma_list(labels)
    return tuple(rooms.items())


def _eval_reasoner(args: argparse.Namespace) -> int:
    import json

    from godhs_bt.errors import GodhsError

    if (args.annotations is None) == (not args.scene):
        raise GodhsError(
            "eval-reasoner takes either --annotations FILE (human placements) or --scene FILE|NAME "
            "(searches in scenes, repeatable), not both and not neither"
        )
    if args.scene:
        return _eval_reasoner_scenes(args)
    if args.baseline:
        raise GodhsError("--baseline goes with --scene, not with --annotations")
    from godhs_bt.reasoning.evaluation import evaluate, load_cases, markdown

    if args.folds is not None:
        from godhs_bt.reasoning.evaluation import evaluate_folds, load_annotations

        if args.llm != "prior":
            raise GodhsError("--folds derives the prior from part of the annotators; it needs --llm prior")
        folds = evaluate_folds(load_annotations(args.annotations), args.folds, limit=args.limit)
        print(markdown(folds, args.llm) if args.md else json.dumps(folds))
        return EXIT_FOUND
    cases = load_cases(args.annotations)
    if args.limit is not None:
        cases = cases[: max(args.limit, 0)]
    from godhs_bt.session import open_services

    with contextlib.closing(open_services(**_llm_options(args))) as services:
        assert services.llm is not None
        results = evaluate(services.llm, cases, prompts=services.prompts, cache=services.cache)
    print(markdown(results, args.llm) if args.md else json.dumps(results))
    if results["pairs"] and results["fallbacks"] == results["pairs"]:
        print(
            f"godhs-bt: every answer was a fallback: {args.llm} gave no valid reply in "
            f"{results['pairs']} pairs, so the figures score the annotations' receptacle order, not "
            f"the model; `godhs-bt ask sort_carriers --llm {args.llm} ...` shows its replies",
            file=sys.stderr,
        )
        return EXIT_NOT_FOUND
    return EXIT_FOUND


def _eval_reasoner_scenes(args: argparse.Namespace) -> int:
    import json

    from godhs_bt.errors import GodhsError
    from godhs_bt.reasoning import search_eval
    from godhs_bt.session import open_services
    from godhs_bt.sim.scene import load_scene, resolve_scene_path

    if args.limit is not None:
        raise GodhsError("--limit goes with --annotations, not with --scene")
    scenes = {}
    for name in args.scene:
        scene = load_scene(resolve_scene_path(name))
        if scene.name in scenes:
            raise GodhsError(f"--scene {name}: the scene '{scene.name}' is given twice")
        scenes[scene.name] = scene
    results: dict[str, Any] = {}
    with contextlib.closing(open_services(**_llm_options(args))) as services:
        assert services.llm is not None
        backends = {args.llm: services.llm} | {
            f"baseline:{b}": search_eval.make_baseline(b, args.seed) for b in dict.fromkeys(args.baseline)
        }
        for label, backend in backends.items():
            # The baselines answer at once, so their replies are not worth caching.
            cache = services.cache if backend is services.llm else None
            per_scene = {
                name: search_eval.score(scene, backend, prompts=services.prompts, cache=cache)
                for name, scene in scenes.items()
            }
            results[label] = {
                "scenes": per_scene,
                "mean": search_eval.mean_over_scenes(list(per_scene.values())),
            }
    print(search_eval.markdown(results) if args.md else json.dumps(results))
    mean = results[args.llm]["mean"]
    if mean["fallbacks"] and mean["fallbacks"] == mean["queries"]:
        print(
            f"godhs-bt: every answer was a fallback: {args.llm} gave no valid reply in {mean['queries']} "
            "queries, so its figures score the scene's own order, not the model",
            file=sys.stderr,
        )
        return EXIT_NOT_FOUND
    return EXIT_FOUND


if __name__ == "__main__":
    sys.exit(main())
