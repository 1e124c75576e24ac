"""Choosing a backend by name: ``prior`` (the offline default) or ``ollama:MODEL``."""

from __future__ import annotations

from godhs_bt.errors import GodhsError
from godhs_bt.reasoning.query import Backend

FORMS = ("prior", "ollama:MODEL (e.g. ollama:qwen2.5:7b)")


def parse_llm_spec(text: str) -> tuple[str, str]:
    """Split a ``--llm`` value into backend name and model.

    Ollama model names hold colons themselves (``qwen2.5:7b``), so only the first colon
    separates. The prior has no model (``""``).

    Raises:
        GodhsError: for a value of another form, listing the valid ones.
    """
    name, sep, model = text.strip().partition(":")
    if name == "prior" and not sep:
        return "prior", ""
    if name == "ollama" and model:
        return "ollama", model
    raise GodhsError(f"unknown language model {text!r}", choices=FORMS)


def make_backend(spec: str, host: str | None = None, timeout_s: float = 60.0) -> Backend:
    """The backend ``spec`` names.

    Args:
        spec: ``prior`` or ``ollama:MODEL``.
        host: the Ollama server (default: OLLAMA_HOST, else http://127.0.0.1:11434).
        timeout_s: per-call timeout of the Ollama backend [s].

    Raises:
        GodhsError: for a spec of another form, listing the valid ones.
    """
    name, model = parse_llm_spec(spec)
    if name == "prior":
        from godhs_bt.reasoning.prior import PriorBackend

        return PriorBackend()
    from godhs_bt.reasoning.ollama import OllamaBackend

    return OllamaBackend(model, host=host, timeout_s=timeout_s)
