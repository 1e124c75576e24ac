"""The multi-stage query of the paper (Sec. III-A, Fig. 3): clean -> reason -> correct.

A language model's reply is untrusted text: it may be prose around JSON, name labels
that do not exist, repeat or forget some, or not come at all. Each stage below is its
own function so that it can be tested alone, and :func:`ask` chains them so that the
caller always gets an answer over the query's candidates -- corrected, asked again
with the validation error as feedback, or, when nothing valid came back, a
deterministic fallback -- with every attempt recorded for the episode log. The one
exception is a model that cannot be reached at all
(:class:`~godhs_bt.reasoning.query.ModelUnreachable`): asking again cannot help, and a
silent fallback would hide from the caller that no model took part, so it is raised.

Stages: :func:`~godhs_bt.reasoning.labels.clean_labels` (perception labels into surface form)
-> :func:`render` (system and user messages) -> ``Backend.complete`` -> :func:`parse_reply` (JSON out of
the text) -> :func:`validate` (jsonschema against :func:`~godhs_bt.reasoning.schema.answer_schema`)
-> :func:`correct` (near-miss labels mapped onto candidates) -> :func:`fallback`.
"""

from __future__ import annotations

import difflib
import json
import logging
import re
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any, Protocol

from godhs_bt.reasoning.cache import cache_key, reply_options
from godhs_bt.reasoning.faulty import InjectedFault
from godhs_bt.reasoning.labels import clean_label, clean_labels
from godhs_bt.reasoning.prior import PriorBackend, shipped
from godhs_bt.reasoning.prompts import PromptTemplate, load_prompts
from godhs_bt.reasoning.query import (
    ANSWER_FORM,
    Backend,
    BackendError,
    ModelUnreachable,
    Query,
    QueryKind,
    Reply,
    Request,
)
from godhs_bt.reasoning.schema import answer_schema

log = logging.getLogger(__name__)

# ---------------------------------------------------------------- clean

# Kinds whose candidates are perception labels (the observed objects) and so are cleaned too;
# the others' candidates are the caller's closed set (room types and names, features) and
# are kept as given -- singularising the feature "sides" would break it.
_PERCEIVED_CANDIDATES: frozenset[QueryKind] = frozenset({"classify_carriers"})


def clean_query(query: Query) -> Query:
    """``query`` with its perception labels cleaned.

    Cleaned are the objects, the labels of ``room_objects`` and the candidates of
    classify_carriers (:func:`clean_labels`). The target and the room type are put in
    catalogue form but never dropped. Other kinds' candidates, the rooms of ``room_objects``
    and ``searched`` (names of candidates; cleaned like the candidates for classify_carriers)
    only lose duplicates. The answer of :func:`ask`
    is over the cleaned query's candidates.
    """
    if query.kind in _PERCEIVED_CANDIDATES:
        candidates = clean_labels(query.candidates)
        searched = clean_labels(query.searched)
    else:
        candidates = tuple(dict.fromkeys(query.candidates))
        searched = tuple(dict.fromkeys(query.searched))
    target = clean_label(query.target) if query.target is not None else None
    room = clean_label(query.room) if query.room is not None else None
    room_objects = {room_name: clean_labels(labels) for room_name, labels in query.room_objects}
    return replace(
        query,
        candidates=candidates,
        target=target,
        objects=clean_labels(query.objects),
        room=room or None,
        room_objects=tuple(room_objects.items()),
        searched=searched,
        target_like=clean_labels(query.target_like),
    )


# ---------------------------------------------------------------- render


def render(query: Query, prompt: PromptTemplate) -> tuple[dict[str, str], ...]:
    """The chat messages (system, user) that ask ``query`` with ``prompt``.

    Labels are inserted as quoted JSON data, never as instructions (see
    :meth:`~godhs_bt.reasoning.prompts.PromptTemplate.messages`).
    """
    return prompt.messages(query)


def feedback_messages(
    messages: Sequence[Mapping[str, str]], reply: str | None, errors: Sequence[str]
) -> tuple[Mapping[str, str], ...]:
    """The messages of a retry: the first ask, the bad reply and what was wrong with it.

    The feedback is the self-refinement step of the paper: the model sees its own reply
    (cut to :data:`FEEDBACK_REPLY_CHARS`) and the validation errors, and answers again.
    """
    shown = (reply or "")[:FEEDBACK_REPLY_CHARS]
    problems = "\n".join(f"- {e}" for e in errors) or "- no reply"
    note = (
        "Your previous reply was not a valid answer:\n"
        f"{problems}\n"
        "Reply again with only the JSON object described under Output format, using only the allowed outputs."
    )
    return (*messages[:2], {"role": "assistant", "content": shown}, {"role": "user", "content": note})


FEEDBACK_REPLY_CHARS = 2000

# ---------------------------------------------------------------- parse


class ReplyError(ValueError):
    """A reply holds no usable JSON, or its JSON is not an answer; the message says why."""


# Replies longer than this are cut before parsing: no honest answer over a few dozen labels
# is this long, and scanning megabytes of text for JSON would stall a tick.
MAX_REPLY_CHARS = 100_000
# How many "{" / "[" positions of a prose reply are tried as the start of JSON; bounds the
# scan's cost on replies full of brackets.
MAX_JSON_STARTS = 200
_FENCE = re.compile(r"```[ \t]*(?:json|JSON)?[ \t]*\n?(.*?)```", re.DOTALL)


def parse_reply(text: str) -> dict[str, Any]:
    """The answer object in a reply: ``{"answer": ...}``.

    Accepts the JSON alone, inside a ``` code fence, or surrounded by prose (the first
    JSON value that is an object with ``answer`` or an array wins); a bare array is taken
    as the answer. The answer's items are not checked here (:func:`validate` does).

    Raises:
        ReplyError: no such JSON in the text.
    """
    text = text[:MAX_REPLY_CHARS]
    if not text.strip():
        raise ReplyError("the reply is empty")
    chunks = [text.strip(), *(m.group(1).strip() for m in _FENCE.finditer(text))]
    for chunk in chunks:
        found = _as_answer(_loads(chunk))
        if found is not None:
            return found
    decoder = json.JSONDecoder()
    start, tries = _next_start(text, 0), 0
    while start >= 0 and tries < MAX_JSON_STARTS:
        tries += 1
        try:
            value, end = decoder.raw_decode(text, start)
        except RecursionError:
            # Every later start inside the same brackets is as deep; no honest answer nests so.
            raise ReplyError("the reply's JSON is nested too deeply") from None
        except ValueError:
            start = _next_start(text, start + 1)
            continue
        found = _as_answer(value)
        if found is not None:
            return found
        # Not inside a value that is no answer: {"rooms": [...]} does not answer with its array.
        start = _next_start(text, end)
    raise ReplyError('the reply holds no JSON object {"answer": [...]} nor a JSON array')


def _next_start(text: str, position: int) -> int:
    starts = [i for i in (text.find("{", position), text.find("[", position)) if i >= 0]
    return min(starts, default=-1)


_NO_JSON = object()


def _loads(text: str) -> Any:
    try:
        return json.loads(text)
    except (ValueError, RecursionError):
        return _NO_JSON


def _as_answer(value: Any) -> dict[str, Any] | None:
    if isinstance(value, list):
        return {"answer": value}
    if isinstance(value, dict) and "answer" in value:
        return value
    return None


# ---------------------------------------------------------------- validate

# Each error message is cut to this length: a reply's 10,000-character label would otherwise
# be repeated in logs and in the feedback prompt.
MAX_ERROR_CHARS = 300


def validate(value: Any, schema: Mapping[str, Any]) -> list[str]:
    """What is wrong with ``value`` against ``schema``, one message per problem (empty: valid)."""
    # Imported at the first validation: jsonschema takes longer to import than the CLI takes to
    # start, and the tree's behaviours import this module whenever they are listed or loaded.
    import jsonschema

    validator = jsonschema.Draft202012Validator(schema)
    try:
        errors = sorted(validator.iter_errors(value), key=lambda e: [str(p) for p in e.absolute_path])
    except RecursionError:
        return ["the reply is nested too deeply"]
    messages = []
    for error in errors:
        where = "/".join(str(p) for p in error.absolute_path)
        text = f"at {where}: {error.message}" if where else error.message
        messages.append(text if len(text) <= MAX_ERROR_CHARS else text[:MAX_ERROR_CHARS] + "...")
    return messages


# ---------------------------------------------------------------- correct

# difflib similarity a label must reach to be taken for a candidate ("kitchn" -> "kitchen"
# is 0.92, "bed" -> "bedroom" 0.6): high enough that an unrelated word is dropped, not
# mistaken for a candidate.
CLOSE_MATCH_CUTOFF = 0.8


class CorrectionError(ValueError):
    """A reply cannot be corrected into an answer (nothing in it names a candidate)."""


@dataclass(frozen=True)
class Correction:
    """The corrected answer and what was changed, one line per change."""

    answer: list[str]
    changes: list[str]


def correct(value: Any, query: Query) -> Correction:
    """Turn a parsed reply into a valid answer over ``query.candidates``, if it can be done.

    Each item that is a string is mapped onto a candidate: exactly; then by its
    :func:`clean_label` form against the candidates' clean forms (case, plural,
    ``-``/space/``_``); then by :func:`difflib.get_close_matches` with
    :data:`CLOSE_MATCH_CUTOFF`. Items that map to nothing, non-strings, and repeats are
    dropped. A ``rank`` answer then gets its missing candidates appended after the ranked
    ones, in the candidates' given order (the model gave no opinion on them, and the
    caller's order is the deterministic default).

    Raises:
        CorrectionError: the reply is not an ``{"answer": [...]}`` (or a string answer),
            or it listed items and none of them maps onto a candidate.
    """
    answer = value.get("answer") if isinstance(value, dict) else None
    changes: list[str] = []
    if isinstance(answer, str):
        changes.append("a single label was given instead of a list")
        answer = [answer]
    if not isinstance(answer, list):
        raise CorrectionError("the answer is not a list of labels")
    if isinstance(value, dict) and set(value) != {"answer"}:
        extra = ", ".join(sorted(str(k) for k in value if k != "answer"))
        changes.append(f"dropped fields besides answer: {extra}"[:MAX_ERROR_CHARS])
    candidates = list(query.candidates)
    by_clean: dict[str, str] = {}
    for candidate in candidates:
        by_clean.setdefault(clean_label(candidate), candidate)
    chosen: dict[str, None] = {}
    for item in answer:
        shown = _short(repr(item))
        if not isinstance(item, str):
            changes.append(f"dropped {shown}: not a label")
            continue
        mapped = _match(item, candidates, by_clean)
        if mapped is None:
            changes.append(f"dropped {shown}: not an allowed output")
        elif mapped in chosen:
            changes.append(f"dropped {shown}: repeats {mapped}")
        else:
            if mapped != item:
                changes.append(f"mapped {shown} onto {mapped}")
            chosen[mapped] = None
    if answer and not chosen:
        raise CorrectionError("no label in the answer is one of the allowed outputs")
    result = list(chosen)
    if ANSWER_FORM[query.kind] == "rank":
        if not result and candidates:
            raise CorrectionError("the ranking is empty")
        missing = [c for c in candidates if c not in chosen]
        if missing:
            changes.append(f"appended unranked {', '.join(missing)}"[:MAX_ERROR_CHARS])
            result.extend(missing)
    return Correction(result, changes)


def _match(item: str, candidates: list[str], by_clean: Mapping[str, str]) -> str | None:
    if item in by_clean.values():
        return item
    # A reply's label is cut before cleaning: difflib is quadratic in the string's length.
    cleaned = clean_label(item[:200])
    if cleaned in by_clean:
        return by_clean[cleaned]
    close = difflib.get_close_matches(cleaned, list(by_clean), n=1, cutoff=CLOSE_MATCH_CUTOFF)
    return by_clean[close[0]] if close else None


def _short(text: str, limit: int = 60) -> str:
    return text if len(text) <= limit else text[:limit] + "..."


# ---------------------------------------------------------------- fallback


def fallback(query: Query) -> list[str]:
    """The answer when no attempt gave a valid one: every candidate, in the given order.

    For ``rank`` this keeps the caller's order; for ``select`` it keeps everything, since
    leaving out a carrier or a feature could hide the target, while searching one too
    many only costs time.
    """
    return list(query.candidates)


# ---------------------------------------------------------------- ask


class Cache(Protocol):
    """Where replies are kept between runs (see ``godhs_bt.reasoning.cache``)."""

    def get(self, key: str) -> str | None: ...

    def put(self, key: str, text: str) -> None: ...


@dataclass
class Attempt:
    """One ask of the backend (or of the cache) and what became of its reply.

    Attributes:
        messages: the chat messages sent.
        reply: the raw reply text (``None`` when the backend failed).
        errors: what was wrong: backend error, parse or validation errors (a valid attempt
            keeps the validation errors that :func:`correct` then repaired).
        corrections: the changes :func:`correct` made.
        latency_s: the backend's time (0 for a cached reply).
        prompt_tokens, completion_tokens: the backend's token counts.
        cached: the reply came from the cache.
        valid: this attempt gave the answer.
        fault: the fault a fault-injecting backend made of this call
            (``godhs_bt.reasoning.faulty``), or None.
        note: the backend's note on its reply (:attr:`~godhs_bt.reasoning.query.Reply.note`),
            or None.
    """

    messages: tuple[Mapping[str, str], ...]
    reply: str | None = None
    errors: list[str] = field(default_factory=list)
    corrections: list[str] = field(default_factory=list)
    latency_s: float = 0.0
    prompt_tokens: int = 0
    completion_tokens: int = 0
    cached: bool = False
    valid: bool = False
    fault: str | None = None
    note: str | None = None

    @property
    def tokens(self) -> int:
        """Prompt and completion tokens together."""
        return self.prompt_tokens + self.completion_tokens


@dataclass
class Answer:
    """The answer to a query, always over the (cleaned) query's candidates.

    Attributes:
        answer: the labels, in order.
        query: the cleaned query that was asked (:func:`clean_query`).
        attempts: every ask, in order (none when there was nothing to decide).
        fallback: no attempt was valid; ``answer`` is :func:`fallback`.
        corrected: the accepted reply needed :func:`correct` changes.
        labels: each label of the query that the prior's sources know, with the name it has there
            (:func:`~godhs_bt.reasoning.labels.resolve`: ``counter_stove`` -> ``counter``).
        unknown: the labels of the query that match nothing in the sources, which the prior
            ranks after every known plausible one.
    """

    answer: list[str]
    query: Query
    attempts: list[Attempt] = field(default_factory=list)
    fallback: bool = False
    corrected: bool = False
    labels: dict[str, str] = field(default_factory=dict)
    unknown: tuple[str, ...] = ()


def ask(
    query: Query,
    backend: Backend,
    prompts: Mapping[QueryKind, PromptTemplate] | None = None,
    max_retries: int = 2,
    cache: Cache | None = None,
) -> Answer:
    """Ask ``query`` of ``backend`` and return a valid answer, whatever the backend replies.

    At most ``1 + max_retries`` attempts are made. A reply that parses and validates is
    taken as it is; one that parses but fails validation is :func:`correct`-ed if it can
    be; otherwise the next attempt carries the reply and its errors as feedback. A
    :class:`BackendError` is recorded and counts as an attempt. When no attempt gives an
    answer, the :func:`fallback` is returned and a warning logged.

    With a ``cache``, a stored reply for the same request is used instead of the backend
    and goes through parse, validate and correct like a fresh one; only replies that
    gave an answer are stored, so a bad reply is not replayed.

    Nothing to decide (no candidates, or a ranking of one) asks nothing.

    Raises:
        ModelUnreachable: the backend cannot reach its model; no further attempt is made
            (the caller decides: stop, or go on with :func:`fallback` of the cleaned query).
    """
    query = clean_query(query)
    knowledge = backend.knowledge if isinstance(backend, PriorBackend) else shipped()
    labels, unknown = knowledge.labels(query)
    if not query.candidates or (ANSWER_FORM[query.kind] == "rank" and len(query.candidates) == 1):
        return Answer(list(query.candidates), query, labels=labels, unknown=unknown)
    prompt = (prompts if prompts is not None else _shipped_prompts())[query.kind]
    schema = answer_schema(query)
    first = render(query, prompt)
    messages: tuple[Mapping[str, str], ...] = first
    attempts: list[Attempt] = []
    for _ in range(1 + max(0, max_retries)):
        attempt = Attempt(messages)
        attempts.append(attempt)
        key = (
            cache_key(backend.name, backend.model, messages, schema, reply_options(backend))
            if cache is not None
            else ""
        )
        text = cache.get(key) if cache is not None else None
        if text is not None:
            attempt.cached = True
        else:
            text = _complete(backend, Request(query, messages, schema), attempt)
        if text is not None:
            attempt.reply = text
            result = _answer_of(text, query, schema, attempt)
            if result is not None:
                attempt.valid = True
                if cache is not None and not attempt.cached:
                    cache.put(key, text)
                corrected = bool(attempt.corrections)
                return Answer(result, query, attempts, corrected=corrected, labels=labels, unknown=unknown)
        messages = feedback_messages(first, attempt.reply, attempt.errors)
    answer = fallback(query)
    log.warning(
        "%s: no valid answer after %d attempt(s) (last: %s); falling back to %s",
        query.kind,
        len(attempts),
        "; ".join(attempts[-1].errors)[:MAX_ERROR_CHARS],
        answer,
    )
    return Answer(answer, query, attempts, fallback=True, labels=labels, unknown=unknown)


def _complete(backend: Backend, request: Request, attempt: Attempt) -> str | None:
    started = time.perf_counter()
    try:
        reply: Reply = backend.complete(request)
    except ModelUnreachable:
        raise
    except BackendError as exc:
        attempt.latency_s = time.perf_counter() - started
        attempt.errors.append(f"backend error: {exc}")
        attempt.fault = exc.fault if isinstance(exc, InjectedFault) else None
        return None
    attempt.latency_s = reply.latency_s or time.perf_counter() - started
    attempt.fault = reply.fault
    attempt.note = reply.note
    attempt.prompt_tokens = reply.prompt_tokens
    attempt.completion_tokens = reply.completion_tokens
    return reply.text


def _answer_of(text: str, query: Query, schema: Mapping[str, Any], attempt: Attempt) -> list[str] | None:
    """The answer in one reply (recording errors and corrections on ``attempt``), or None."""
    try:
        value = parse_reply(text)
    except ReplyError as exc:
        attempt.errors.append(str(exc))
        return None
    errors = validate(value, schema)
    if not errors:
        return list(value["answer"])
    attempt.errors.extend(errors)
    try:
        correction = correct(value, query)
    except CorrectionError as exc:
        attempt.errors.append(str(exc))
        return None
    attempt.corrections.extend(correction.changes)
    return correction.answer


_PROMPTS: dict[QueryKind, PromptTemplate] = {}


def _shipped_prompts() -> Mapping[QueryKind, PromptTemplate]:
    # Read once: the shipped files do not change while the process runs.
    if not _PROMPTS:
        _PROMPTS.update(load_prompts())
    return _PROMPTS
