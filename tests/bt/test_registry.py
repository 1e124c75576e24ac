"""The behaviour registry: built-in types, declarations, and third-party entry points."""

from __future__ import annotations

import importlib
import logging
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.bt.registry import BUILTIN_TABLES, BehaviourType, Registry, default_registry
from godhs_bt.errors import RegistryError
from godhs_bt.params import Key, Param
from godhs_bt.testing import fake_registry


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
        "MoveBase",
        "SortCarriers",
    ):
        assert type_id in registry
    assert registry.type_ids == sorted(registry.type_ids)


def test_the_fake_worlds_behaviours_come_only_with_the_fake_world() -> None:
    fake = ("GoToPlace", "SearchPlace", "ObservePlace", "PromoteHinted")
    assert not any(type_id in default_registry() for type_id in fake)
    registry = fake_registry()
    assert all(type_id in registry for type_id in fake)
    # The extension leaves the default registry as it was.
    assert "GoToPlace" not in default_registry()


def test_the_builtin_tables_list_exactly_the_types_their_modules_define() -> None:
    for table_module in BUILTIN_TABLES:
        table = importlib.import_module(table_module).TYPES
        defined: dict[str, str] = {}
        for module_name in sorted({target.partition(":")[0] for target in table.values()}):
            scanned = Registry()
            for btype in scanned.add_module(importlib.import_module(module_name)):
                defined[btype.type_id] = module_name
        assert {t: target.partition(":")[0] for t, target in table.items()} == defined


def test_a_spec_imports_only_the_behaviour_modules_it_uses() -> None:
    code = (
        "import sys; from godhs_bt.bt.spec import loads_spec; "
        "loads_spec('trees: {main: {root: {sequence: {memory: true, children: [Success, Log: {message: hi}]}}}}')"
        ".build(); print(sorted(m for m in sys.modules if m.startswith('godhs_bt.behaviours')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "['godhs_bt.behaviours']"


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
