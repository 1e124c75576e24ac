"""Choosing a backend by name: ``prior`` (the offline default), ``ollama:MODEL``, ``openai:MODEL``,
or any of them behind fault injection, ``faulty:RATE:INNER``."""

from __future__ import annotations

import math

from godhs_bt.errors import GodhsError
from godhs_bt.reasoning.query import Backend

FORMS = (
    "prior",
    "ollama:MODEL (e.g. ollama:qwen2.5:7b)",
    "openai:MODEL (e.g. openai:Qwen/Qwen2.5-7B-Instruct)",
    "faulty:RATE:INNER (e.g. faulty:0.2:prior, faulty:1.0:ollama:qwen2.5:7b)",
)


def parse_llm_spec(text: str) -> tuple[str, str]:
    """Split a ``--llm`` value into backend name and model.

    Model names hold colons themselves (``qwen2.5:7b``), so only the first colon
    separates. The prior has no model (``""``). For ``faulty`` the "model" is
    ``RATE:INNER``, both checked here.

    Raises:
        GodhsError: for a value of another form, listing the valid ones.
    """
    name, sep, model = text.strip().partition(":")
    if name == "prior" and not sep:
        return "prior", ""
    if name in ("ollama", "openai") and model:
        return name, model
    if name == "faulty" and model:
        _fault_rate_and_inner(text.strip(), model)
        return name, model
    raise GodhsError(f"unknown language model {text!r}", choices=FORMS)


def _fault_rate_and_inner(spec: str, rest: str) -> tuple[float, str]:
    """The rate and the inner spec of ``faulty:RATE:INNER`` (``rest`` is ``RATE:INNER``)."""
    rate_text, _, inner = rest.partition(":")
    try:
        rate = float(rate_text)
    except ValueError:
        rate = math.nan
    if not 0.0 <= rate <= 1.0:
        raise GodhsError(
            f"{spec!r}: the fault rate {rate_text!r} is not a number from 0 to 1 (faulty:RATE:INNER)",
            choices=FORMS,
        )
    try:
        parse_llm_spec(inner)
    except GodhsError:
        raise GodhsError(
            f"{spec!r}: the backend behind the faults, {inner!r}, is not a valid --llm value",
            choices=FORMS,
        ) from None
    return rate, inner


def make_backend(spec: str, host: str | None = None, timeout_s: float = 60.0, seed: int = 0) -> Backend:
    """The backend ``spec`` names.

    Args:
        spec: ``prior``, ``ollama:MODEL``, ``openai:MODEL`` or ``faulty:RATE:INNER``.
        host: the model server: for ``ollama`` its URL (default: OLLAMA_HOST, else
            http://127.0.0.1:11434), for ``openai`` its API root up to ``/v1``
            (default: OPENAI_BASE_URL, else https://api.openai.com/v1).
        timeout_s: per-call timeout of a model server [s].
        seed: the seed of ``faulty``'s draws (a session passes the episode's).

    Raises:
        GodhsError: for a spec of another form, listing the valid ones.
    """
    name, model = parse_llm_spec(spec)
    if name == "prior":
        from godhs_bt.reasoning.prior import PriorBackend

        return PriorBackend()
    if name == "openai":
        from godhs_bt.reasoning.openai_backend import OpenAIBackend

        return OpenAIBackend(model, base_url=host, timeout_s=timeout_s)
    if name == "faulty":
        from godhs_bt.reasoning.faulty import FaultyBackend

        rate, inner = _fault_rate_and_inner(spec.strip(), model)
        return FaultyBackend(make_backend(inner, host, timeout_s, seed), rate, seed=seed)
    from godhs_bt.reasoning.ollama import OllamaBackend

    return OllamaBackend(model, host=host, timeout_s=timeout_s)
