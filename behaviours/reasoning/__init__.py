"""The language-model behaviours of GODHS: every ranking and room type the search asks a model for.

* :mod:`.ask`: :class:`~.ask.Ask`, what every query behaviour shares (its query on the
  session's query threads, RUNNING until the answer is in, the fallback when the model cannot be
  reached), and :func:`~.ask.emit_answer`, the ``llm`` event of an answer;
* :mod:`.queries`: InferRoom, SortRooms, ClassifyCarrier, SortCarriers and ReasonFeatures.

The backend is ``services.llm`` handed down in ``setup`` (the offline ``prior`` by default in the
CLI); ``services.prompts`` and ``services.cache`` are used when present. The mapping's
InferRoomTypes asks its ``infer_room`` queries the same way.
"""

from __future__ import annotations

from .ask import Ask, emit_answer

__all__ = ["Ask", "emit_answer"]
