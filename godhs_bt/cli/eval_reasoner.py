"""``godhs-bt eval-reasoner``: score a backend against human placements (``--annotations``,
:mod:`godhs_bt.reasoning.evaluation`) or by the searches its answers would make in scenes
(``--scene``, :mod:`godhs_bt.reasoning.search_eval`).

A backend whose every answer was a fallback scores the fallback's order, not the model: the
command says so on stderr and exits 1.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from godhs_bt.cli.exits import EXIT_FOUND, EXIT_NOT_FOUND
from godhs_bt.cli.options import add_llm_options, llm_options

if TYPE_CHECKING:
    from godhs_bt.cli.options import Commands


def add_parser(commands: Commands) -> None:
    """Declare ``eval-reasoner`` and its options."""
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
    evaluate.add_argument(
        "--withheld-names",
        action="store_true",
        help="withhold each item type's own evidence from the prior in turn and score its room and carrier "
        "rankings under its name and a synonym beside the known names' (with --annotations, --scene or both; "
        "--scene all for every bundled scene)",
    )
    add_llm_options(evaluate)
    evaluate.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """Score the backend on the annotations or on the scenes."""
    import json

    from godhs_bt.errors import GodhsError

    if args.withheld_names:
        return _eval_withheld(args)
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

    with contextlib.closing(open_services(**llm_options(args))) as services:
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


def _eval_withheld(args: argparse.Namespace) -> int:
    import json

    from godhs_bt.errors import GodhsError
    from godhs_bt.reasoning import withheld
    from godhs_bt.sim.scene import bundled_scenes, load_scene, resolve_scene_path

    if args.llm != "prior":
        raise GodhsError("--withheld-names withholds evidence from the prior's tables; it needs --llm prior")
    if args.annotations is None and not args.scene:
        raise GodhsError(
            "--withheld-names scores against --annotations FILE (human placements), --scene FILE|NAME "
            "(repeatable; 'all' for every bundled scene), or both"
        )
    for option, value in (("--folds", args.folds), ("--limit", args.limit)):
        if value is not None:
            raise GodhsError(f"{option} does not go with --withheld-names")
    if args.baseline:
        raise GodhsError("--baseline does not go with --withheld-names")
    results: dict[str, Any] = {}
    if args.annotations is not None:
        from godhs_bt.reasoning.evaluation import load_annotations

        results["human placements"] = withheld.evaluate_placements(load_annotations(args.annotations))
    if args.scene:
        names = list(bundled_scenes()) if args.scene == ["all"] else args.scene
        scenes = [load_scene(resolve_scene_path(name)) for name in names]
        results["scenes " + ",".join(s.name for s in scenes)] = withheld.evaluate_scenes(scenes)
    print(withheld.markdown(results) if args.md else json.dumps(results))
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
    with contextlib.closing(open_services(**llm_options(args))) as services:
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
