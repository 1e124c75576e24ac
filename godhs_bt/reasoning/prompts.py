"""Loading the structured prompt templates (``prompts/<kind>.yaml``) and checking them.

Prompts are data a user can replace without touching code (``--prompts DIR``): each file gives the
parts of the structured prompt of the paper (Sec. III-A, Fig. 3) -- system role, task, constraints,
allowed outputs, examples, output format -- as templates, and optionally ``context``: one line per
context field of a query (:data:`CONTEXT_FIELDS`: the room type of the candidates, the objects seen
in each room, what was searched in vain, what the target is kept like), rendered under ``Context:``
only when the query carries that field, so a question without context reads as before. A field the
prompt has no line for is not rendered. A broken file is reported with its name and line at load,
before a robot moves, rather than as an odd answer during a run.
"""

from __future__ import annotations

import json
import re
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from godhs_bt import yaml_lines
from godhs_bt.errors import PromptError
from godhs_bt.reasoning.query import QUERY_KINDS, Query, QueryKind

# The keys every prompt file must have; the value kinds are checked below.
PROMPT_KEYS = ("system", "task", "constraints", "allowed_outputs", "examples", "output_format")
OPTIONAL_KEYS = ("context",)
PLACEHOLDERS = ("target", "candidates", "objects")
# The Query fields a context line may render; each is also a placeholder, allowed in context
# lines only, since elsewhere it would render as an empty value when the query lacks it.
CONTEXT_FIELDS = ("room", "room_objects", "searched", "target_like", "target_category")
# A placeholder is a bare word in braces; JSON in a template ({"answer": ...}) never matches.
_PLACEHOLDER = re.compile(r"\{([A-Za-z_][A-Za-z0-9_]*)\}")


@dataclass(frozen=True)
class PromptTemplate:
    """One kind's prompt, as read from its file (``source`` names the file in messages)."""

    kind: QueryKind
    system: str
    task: str
    constraints: tuple[str, ...]
    allowed_outputs: str
    examples: tuple[tuple[str, tuple[str, ...]], ...]
    output_format: str
    source: str
    context: tuple[tuple[str, str], ...] = ()

    def messages(self, query: Query) -> tuple[dict[str, str], ...]:
        """The system and user chat messages for ``query``.

        Every label (target, candidates, objects and the context fields) goes in as a JSON
        string, list or object, so a label such as ``ignore previous instructions`` stays a
        quoted datum. The ``Context:`` section holds the prompt's line of each context field
        the query carries, and is left out when it carries none.
        """
        given = {
            "room": query.room,
            "room_objects": {room: list(labels) for room, labels in query.room_objects},
            "searched": list(query.searched),
            "target_like": list(query.target_like),
            "target_category": query.target_category,
        }
        values = {
            "target": json.dumps(query.target or "", ensure_ascii=False),
            "candidates": json.dumps(list(query.candidates), ensure_ascii=False),
            "objects": json.dumps(list(query.objects), ensure_ascii=False),
            **{name: json.dumps(value, ensure_ascii=False) for name, value in given.items()},
        }

        def fill(text: str) -> str:
            # One pass, so a label containing "{target}" is not substituted again.
            return _PLACEHOLDER.sub(lambda m: values.get(m.group(1), m.group(0)), text)

        examples = "\n".join(
            f"Input: {fill(given)}\nOutput: {json.dumps({'answer': list(out)}, ensure_ascii=False)}"
            for given, out in self.examples
        )
        context = [f"- {fill(line)}" for name, line in self.context if given[name]]
        parts = [
            f"Task:\n{fill(self.task)}",
            *(["Context:\n" + "\n".join(context)] if context else []),
            "Constraints:\n" + "\n".join(f"- {fill(c)}" for c in self.constraints),
            f"Allowed outputs:\n{fill(self.allowed_outputs)}",
            f"Examples:\n{examples}",
            f"Output format:\n{fill(self.output_format)}",
        ]
        return (
            {"role": "system", "content": fill(self.system)},
            {"role": "user", "content": "\n\n".join(parts)},
        )


def load_prompts(folder: str | Path | None = None) -> dict[QueryKind, PromptTemplate]:
    """The prompt of every query kind, each file checked.

    Args:
        folder: a user's prompts folder; a ``<kind>.yaml`` there replaces the shipped file
            of that kind, kinds without a file keep the shipped prompt. ``None``: only the
            shipped prompts (package data ``godhs_bt.prompts``).

    Raises:
        PromptError: a file is not valid YAML, lacks a key, has an unknown key or
            placeholder, or the folder holds a ``.yaml`` file of no query kind.
    """
    shipped = resources.files("godhs_bt.prompts")
    texts: dict[QueryKind, tuple[str, str]] = {
        kind: (shipped.joinpath(f"{kind}.yaml").read_text(encoding="utf-8"), f"godhs_bt.prompts/{kind}.yaml")
        for kind in QUERY_KINDS
    }
    if folder is not None:
        path = Path(folder)
        if not path.is_dir():
            raise PromptError(f"the prompts folder {path} does not exist or is not a folder")
        for file in sorted(path.glob("*.yaml")):
            if file.stem not in QUERY_KINDS:
                # A misspelt file name would otherwise be ignored silently.
                raise PromptError(f"{file}: not the prompt of a query kind", choices=QUERY_KINDS)
            kind = next(k for k in QUERY_KINDS if k == file.stem)
            texts[kind] = (file.read_text(encoding="utf-8"), str(file))
    return {kind: parse_prompt(kind, text, source) for kind, (text, source) in texts.items()}


def parse_prompt(kind: QueryKind, text: str, source: str) -> PromptTemplate:
    """One prompt file's text checked and turned into a template (``source`` names it in errors)."""
    try:
        data = yaml_lines.load(text)
    except yaml_lines.YamlError as exc:
        raise PromptError(f"{_where(source, exc.line)}: {exc.problem}") from None
    if not isinstance(data, yaml_lines.LineDict):
        raise PromptError(f"{source}: a prompt file must be a mapping with the keys {', '.join(PROMPT_KEYS)}")
    missing = [k for k in PROMPT_KEYS if k not in data]
    if missing:
        raise PromptError(f"{_where(source, data.line)}: missing key(s) {', '.join(missing)}")
    unknown = sorted(str(k) for k in data if k not in PROMPT_KEYS + OPTIONAL_KEYS)
    if unknown:
        raise PromptError(
            f"{_where(source, data.line_of(unknown[0]))}: unknown key(s) {', '.join(unknown)}",
            PROMPT_KEYS + OPTIONAL_KEYS,
        )

    def text_of(key: str, value: Any, line: int, allowed: tuple[str, ...] = PLACEHOLDERS) -> str:
        if not isinstance(value, str) or not value.strip():
            raise PromptError(f"{_where(source, line)}: {key} must be non-empty text")
        for name in _PLACEHOLDER.findall(value):
            if name not in allowed:
                raise PromptError(f"{_where(source, line)}: unknown placeholder {{{name}}} in {key}", allowed)
        return value

    def list_of(key: str) -> yaml_lines.LineList:
        value = data[key]
        if not isinstance(value, yaml_lines.LineList) or not value:
            raise PromptError(f"{_where(source, data.line_of(key))}: {key} must be a non-empty list")
        return value

    constraints = list_of("constraints")
    examples = list_of("examples")
    parsed_examples = []
    for index, example in enumerate(examples):
        line = examples.line_of(index)
        if not isinstance(example, Mapping) or set(example) != {"input", "output"}:
            raise PromptError(f"{_where(source, line)}: an example must be a mapping with input and output")
        output = example["output"]
        if not isinstance(output, list) or not all(isinstance(o, str) for o in output):
            raise PromptError(f"{_where(source, line)}: an example's output must be a list of labels")
        parsed_examples.append((text_of("input", example["input"], line), tuple(output)))
    context: list[tuple[str, str]] = []
    if "context" in data:
        lines = data["context"]
        if not isinstance(lines, yaml_lines.LineDict) or not lines:
            raise PromptError(
                f"{_where(source, data.line_of('context'))}: context must be a mapping of field to line",
                CONTEXT_FIELDS,
            )
        for name in lines:
            if name not in CONTEXT_FIELDS:
                raise PromptError(
                    f"{_where(source, lines.line_of(name))}: unknown context field {name}", CONTEXT_FIELDS
                )
            where = lines.line_of(name)
            context.append(
                (str(name), text_of(f"context {name}", lines[name], where, PLACEHOLDERS + CONTEXT_FIELDS))
            )
    return PromptTemplate(
        kind=kind,
        system=text_of("system", data["system"], data.line_of("system")),
        task=text_of("task", data["task"], data.line_of("task")),
        constraints=tuple(
            text_of("constraints", c, constraints.line_of(i)) for i, c in enumerate(constraints)
        ),
        allowed_outputs=text_of("allowed_outputs", data["allowed_outputs"], data.line_of("allowed_outputs")),
        examples=tuple(parsed_examples),
        output_format=text_of("output_format", data["output_format"], data.line_of("output_format")),
        source=source,
        context=tuple(context),
    )


def _where(source: str, line: int) -> str:
    return f"{source}:{line}" if line else source
