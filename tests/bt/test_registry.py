"""The behaviour registry: built-in types, declarations, and third-party entry points."""

from __future__ import annotations

import logging
import sys
import textwrap
from pathlib import Path

import pytest

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.bt.params import Key, Param
from godhs_bt.bt.registry import BehaviourType, Registry, default_registry
from godhs_bt.errors import RegistryError


class Ping(Behaviour):
    """Always SUCCESS.

    A second paragraph for `nodes TYPE`.
    """

    type_id = "Ping"
    params = (Param("times", int, "how often", default=1),)
    keys = (Key("out", "write", "where", default="{pong}", log=True),)

    def update(self) -> Status:
        return Status.SUCCESS


def test_default_registry_has_the_builtin_types() -> None:
    registry = default_registry()
    for type_id in (
        "Success",
        "Failure",
        "Running",
        "TickCounter",
        "SetBlackboard",
        "CheckBlackboard",
        "Wait",
        "Log",
        "GoToPlace",
        "SearchPlace",
        "ObservePlace",
        "PromoteHinted",
    ):
        assert type_id in registry
    assert registry.type_ids == sorted(registry.type_ids)


def test_behaviour_type_of_class_takes_declarations_and_first_doc_line() -> None:
    btype = BehaviourType.of_class(Ping)
    assert btype.type_id == "Ping" and btype.doc == "Always SUCCESS."
    assert btype.names == ["times", "out"]
    assert btype.origin == __name__


def test_unknown_type_lists_the_valid_ids() -> None:
    registry = Registry()
    registry.add(Ping)
    with pytest.raises(RegistryError) as info:
        registry.get("Pong")
    assert info.value.choices == ["Ping"]


def test_bad_ids_and_clashes_are_refused() -> None:
    registry = Registry()
    registry.add(Ping)
    registry.add(Ping)  # the same class again is harmless

    class Other(Ping):
        type_id = "Ping"

    with pytest.raises(RegistryError, match="registered twice"):
        registry.add(Other)

    class Lower(Ping):
        type_id = "lower"

    with pytest.raises(RegistryError, match="CamelCase"):
        registry.add(Lower)


def _fake_distribution(root: Path, name: str, entry_points: str) -> None:
    dist = root / f"{name}-0.1.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {name}\nVersion: 0.1\n")
    (dist / "entry_points.txt").write_text(textwrap.dedent(entry_points))


PLUGIN = '''
from godhs_bt import Behaviour, Param, Status


class Beep(Behaviour):
    """Beeps, then SUCCESS."""

    type_id = "Beep"
    params = (Param("volume", float, "how loud", default=0.5),)

    def update(self) -> Status:
        return Status.SUCCESS
'''


@pytest.fixture
def plugin_path(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    (tmp_path / "beep_plugin.py").write_text(PLUGIN)
    _fake_distribution(
        tmp_path,
        "beep_plugin",
        """
        [godhs_bt.behaviours]
        beep = beep_plugin
        broken = beep_plugin_missing_module
        """,
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    yield tmp_path
    sys.modules.pop("beep_plugin", None)


def test_entry_points_register_modules_and_skip_broken_ones_with_a_warning(
    plugin_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    registry = Registry()
    with caplog.at_level(logging.WARNING):
        registry.add_entry_points()
    assert "Beep" in registry
    assert registry.get("Beep").params[0].name == "volume"
    assert any("beep_plugin_missing_module" in r.getMessage() for r in caplog.records)
