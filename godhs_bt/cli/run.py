"""``godhs-bt run``: run a tree spec in its world, with its live status, its log and, for a
search, the search's figures.

The longest command: the options that shape the episode (budgets, world settings, blackboard
entries, the model) are checked here before anything is built, so a typo is a usage error
naming the option, not a failure half-way through a room.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

from godhs_bt.cli.exits import EXIT_USAGE
from godhs_bt.cli.options import add_llm_options, llm_options, load_spec_arg
from godhs_bt.vocabulary import FOUND_KEY

if TYPE_CHECKING:
    from godhs_bt.cli.options import Commands


def add_parser(commands: Commands) -> None:
    """Declare ``run`` and its options."""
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
    run.add_argument(
        "--no-skip",
        action="store_true",
        help="tick the tree at every tick period, also while it only waits for the world",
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
    add_llm_options(run)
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
    run.set_defaults(handler=handle)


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


def handle(args: argparse.Namespace) -> int:
    """Run the spec; returns the episode's exit code."""
    from godhs_bt.bt.render import tree_text
    from godhs_bt.bt.runner import Episode, tree_keys
    from godhs_bt.bt.spec import dispose
    from godhs_bt.errors import GodhsError
    from godhs_bt.events import Error, Llm, Map, PathPoses, Recovery, Reordering, Search, Write
    from godhs_bt.params import absolute_key
    from godhs_bt.session import Session

    if args.every < 1 or args.max_ticks < 1:
        raise GodhsError("--every and --max-ticks must be at least 1")
    for option, value in (("--max-wall-s", args.max_wall_s), ("--rate", args.rate)):
        if not 0 < value < float("inf"):
            raise GodhsError(f"{option} must be a number more than 0, got {value:g}")
    spec = load_spec_arg(args.spec)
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
        skip=not args.no_skip,
        **llm_options(args),
    )
    episode = session.episode
    if session.target is not None and session.target.how != "exact":
        print(f"target: {session.target.text()}")

    def show_event(event: dict[str, Any]) -> None:
        # Errors and recoveries always (a model that cannot be reached, a refused motion, a base
        # backing off a contact), on stderr after what stdout printed before them; reorders with
        # the live status.
        if event["event"] == Error.kind and event.get("node") is not None:
            sys.stdout.flush()
            print(
                f"godhs-bt: tick {event['tick']}: error in {event['node']}: {event['message']}",
                file=sys.stderr,
            )
        elif event["event"] == Recovery.kind:
            sys.stdout.flush()
            print(
                f"godhs-bt: tick {event['tick']}: recovery in {event['node']}: {event['message']}",
                file=sys.stderr,
            )
        elif event["event"] == Reordering.kind and args.status:
            print(f"tick {event['tick']}: {event['node']} reordered: {event['reason']}")
            print(f"    {' > '.join(event['old'])}  ->  {' > '.join(event['new'])}")

    episode.events.listen(show_event)
    recorded: list[dict[str, Any]] = []

    def record(event: dict[str, Any]) -> None:
        # What a search's summary counts: its marks, the model's answers, what it found, the
        # robot's path and where the exploration ended (its map with the trajectory).
        if event["event"] in (Search.kind, Llm.kind, PathPoses.kind) or (
            (event["event"] == Write.kind and event.get("key") == FOUND_KEY)
            or (event["event"] == Map.kind and "trajectory" in event)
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
    from godhs_bt.events import Search
    from godhs_bt.metrics import search_summary
    from godhs_bt.params import absolute_key

    scene_model = getattr(session.world, "scene_model", None)
    if scene_model is None or not any(e["event"] == Search.kind for e in events):
        return
    target = session.target.name if session.target is not None else entries.get(absolute_key("target"))
    summary = search_summary(events, scene_model.scene, target)
    if session.target is not None:
        summary["target_phrase"] = session.target.phrase
        summary["target_resolution"] = session.target.record()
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
    for feature in summary["out_of_reach"]:
        print(f"search: out of the robot's reach, {feature}")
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
