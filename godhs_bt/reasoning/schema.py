"""The JSON schema of one call's answer, built from the query so it names exactly its candidates.

The schema is an object ``{"answer": [...]}`` rather than a bare array: structured-output
modes of chat servers (Ollama's ``format``) decode objects most reliably, and a named field
leaves room to add fields later without breaking old replies. The parser still accepts a
bare array (see :func:`godhs_bt.reasoning.pipeline.parse_reply`).
"""

from __future__ import annotations

from typing import Any

from godhs_bt.reasoning.query import ANSWER_FORM, Query


def answer_schema(query: Query) -> dict[str, Any]:
    """The schema of a valid answer to ``query``.

    ``rank`` answers order every candidate once (exactly ``len(candidates)`` items);
    ``select`` answers pick 0 to ``len(candidates)`` of them. Items are unique and each
    is one of the candidates.
    """
    count = len(query.candidates)
    rank = ANSWER_FORM[query.kind] == "rank"
    answer: dict[str, Any] = {
        "type": "array",
        "items": {"type": "string", "enum": list(query.candidates)},
        "uniqueItems": True,
        "minItems": count if rank else 0,
        "maxItems": count,
    }
    return {
        "type": "object",
        "properties": {"answer": answer},
        "required": ["answer"],
        "additionalProperties": False,
    }
