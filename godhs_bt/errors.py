"""Typed exceptions of godhs-bt, all under one base class.

Every message names what is wrong and, where there is a closed set of valid
choices (type IDs, parameter names, allowed values), lists them, so that a user
can fix a spec or a config without reading the code.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import ClassVar

from godhs_bt.vocabulary import FailureCause


def _choices(items: list[str]) -> str:
    if not items:
        return "(none)"
    if len(items) > 40:
        return ", ".join(items[:40]) + f", ... ({len(items)} in all)"
    return ", ".join(items)


class GodhsError(Exception):
    """Base class of every error godhs-bt raises on purpose.

    Args:
        problem: what is wrong, in one sentence.
        choices: the valid alternatives, when there is a closed set of them.

    Attributes:
        cause: what a search that fails on this error failed of (a route, a pose, a door), for
            the failure tables of the benchmarks; None for errors that no search meets.
    """

    cause: ClassVar[FailureCause | None] = None

    def __init__(self, problem: str, choices: Iterable[str] | None = None) -> None:
        self.problem = problem
        self.choices = sorted({str(c) for c in choices}) if choices is not None else None
        text = problem
        if self.choices is not None:
            text += f"; valid choices: {_choices(self.choices)}"
        super().__init__(text)


@dataclass(frozen=True)
class SpecLocation:
    """Where in a tree spec something is: file, line (1-based, 0 if unknown) and node path."""

    file: str
    line: int = 0
    node_path: str = ""

    def __str__(self) -> str:
        where = self.file
        if self.line:
            where += f":{self.line}"
        if self.node_path:
            where += f" at {self.node_path}"
        return where


class CatalogueError(GodhsError):
    """A carrier's box that no carrier model can have (an unknown opening, a panel thicker than its
    sides), or a feature the box has not got (an inside without an opening or shelf levels)."""


class SpecError(GodhsError):
    """A tree spec (or a value in it) is invalid; raised at load, before anything runs.

    Attributes:
        location: file, line and node path of the offending node.
        problem: what is wrong, in one sentence.
        choices: the valid alternatives, when there is a closed set of them.
    """

    def __init__(
        self,
        problem: str,
        location: SpecLocation | None = None,
        choices: Iterable[str] | None = None,
    ) -> None:
        self.location = location
        super().__init__(f"{location}: {problem}" if location else problem, choices)
        self.problem = problem


class RegistryError(GodhsError):
    """A behaviour type is unknown, declared badly, or registered twice."""


class ParameterError(GodhsError):
    """A parameter value resolved at tick time has the wrong type or is missing."""


class WorldError(GodhsError):
    """A world could not be created or refused a request."""


class DoorError(WorldError):
    """The world opens no door or drawer where the robot asked for one."""

    cause = "door_not_opened"


class SettingError(WorldError):
    """A world setting is unknown, missing or invalid.

    Attributes:
        setting: the offending setting's name, or None when the problem is a missing one.
    """

    def __init__(
        self, problem: str, setting: str | None = None, choices: Iterable[str] | None = None
    ) -> None:
        self.setting = setting
        super().__init__(problem, choices)


class MissingDependencyError(GodhsError):
    """An optional heavy library is not importable; the message says how to install it."""

    def __init__(self, module: str, package: str, hint: str = "") -> None:
        self.module = module
        self.package = package
        text = (
            f"this feature needs the Python module '{module}', which is not installed: "
            f"run `pip install {package}`"
        )
        if hint:
            text += f" ({hint})"
        super().__init__(text)


class PromptError(GodhsError):
    """A prompt file is missing, not valid YAML, or lacks a key; the message names file and line."""
