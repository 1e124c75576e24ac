"""``godhs-bt ask KIND``: one query of the reasoning layer, with the prompt, the raw replies,
the corrections and the final answer; or all of it as one JSON object."""

from __future__ import annotations

import argparse
import contextlib
from typing import TYPE_CHECKING

from godhs_bt.cli.exits import EXIT_FOUND
from godhs_bt.cli.options import add_llm_options, comma_list, llm_options

if TYPE_CHECKING:
    from godhs_bt.cli.options import Commands


def add_parser(commands: Commands) -> None:
    """Declare ``ask`` and its options."""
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
    add_llm_options(ask)
    ask.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """Ask one query and print its attempts and answer."""
    import json

    from godhs_bt.errors import GodhsError
    from godhs_bt.reasoning.pipeline import ask
    from godhs_bt.reasoning.query import QUERY_KINDS, Query

    if args.kind not in QUERY_KINDS:
        raise GodhsError(f"unknown query kind '{args.kind}'", choices=QUERY_KINDS)
    candidates = comma_list(args.candidates)
    objects = comma_list(args.objects)
    if not candidates:
        raise GodhsError("--candidates needs at least one candidate, e.g. --candidates fridge,table")
    if args.kind != "infer_room" and not args.target:
        raise GodhsError(f"{args.kind} needs --target, the object searched for")
    from godhs_bt.session import open_services

    target = None
    if args.target:
        from godhs_bt.catalogue import ITEMS
        from godhs_bt.reasoning.phrases import resolve_target

        # A model reads any name: the phrase resolves to a catalogue class where one matches.
        target = resolve_target(args.target, ITEMS, closed=False)
    query = Query(
        args.kind,
        candidates,
        target=target.name if target else None,
        objects=objects,
        room=args.room or None,
        room_objects=_room_objects(args.room_objects),
        searched=comma_list(args.searched),
    )
    with contextlib.closing(open_services(**llm_options(args))) as services:
        assert services.llm is not None
        answer = ask(query, services.llm, prompts=services.prompts, cache=services.cache)
    if args.json:
        from godhs_bt.bt.episode_log import to_jsonable

        record = {
            "target": target.record() if target else None,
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
    if target is not None and target.how != "exact":
        print(f"target: {target.text()}")
    for number, attempt in enumerate(answer.attempts, 1):
        if attempt.note:
            print(f"--- note {number}: {attempt.note}")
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
        rooms[room.strip()] = comma_list(labels)
    return tuple(rooms.items())
