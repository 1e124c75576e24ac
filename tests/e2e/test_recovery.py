"""Recovery in a dead end: a strip as wide as the base plus 0.25 m between a bed and a wall.

The base drives into the strip (its trail records the way), is turned there to a heading the
floor map has no room for (as a CH pose's heading may leave it), and must then leave: the plain
drive finds no route from where it stands; the search's drive (``inspect_mapped.yaml#drive``, a
``recovery`` node) retraces the way it came and drives out. The whole search, sent to the
carrier at the strip's end first, finds its target outside the strip.
"""

from __future__ import annotations

import math
from pathlib import Path

from godhs_bt.bt.episode_log import read_log
from godhs_bt.bt.runner import Outcome
from godhs_bt.bt.spec import load_spec, resolve_spec_path
from godhs_bt.session import Session

# DARKO's base is 0.665 m wide: the strip south of the bed is 0.915 m, closed by the west wall.
STRIP = """\
version: 1
name: strip
start: [3.0, 3.0, 3.1416]
rooms:
  - {id: bedroom, type: bedroom, x: [0, 4.5], y: [0, 4.5]}
carriers:
  - {id: bed, model: bed, room: bedroom, pose: [1.05, 1.715, 0.0]}
  - {id: nightstand, model: nightstand, room: bedroom, pose: [0.25, 0.45, 0.0]}
  - {id: dresser, model: dresser, room: bedroom, pose: [4.2, 3.0, 3.1416]}
items:
  - {type: clock, carrier: dresser, feature: top}
"""
STRIP_END_X, STRIP_WIDTH_M = 2.05, 0.915

TRAP = """\
version: 1
main: main
world: {type: darko, scene: flat}
trees:
  main:
    root:
      sequence:
        name: Trap
        memory: true
        children:
          - subtree: {ref: "inspect_mapped.yaml#explore", name: ExploreHome}
          - GetMappedCarrier: {name: LookUpNightstand, carrier: nightstand_1}
          - NavigateToCHPose: {name: IntoStrip, pose: [1.2, 0.46, 3.1416]}
          # Turned to 160 deg in the strip: the base fits, the floor map's margins do not.
          - MoveBase: {name: Turned, target: [1.2, 0.46, 2.80]}
          - GetMappedCarrier: {name: LookUpDresser, carrier: dresser_1}
          - %s
"""
OUT = [3.3, 3.0, 0.0]


def _run(tmp_path: Path, spec_text: str, blackboard: dict[str, object] | None = None, max_ticks: int = 3000):
    """(result, events, the base's last pose) of ``spec_text`` run in the strip."""
    spec_file, scene_file, log = tmp_path / "tree.yaml", tmp_path / "strip.yaml", tmp_path / "log.jsonl"
    spec_file.write_text(spec_text, encoding="utf-8")
    scene_file.write_text(STRIP, encoding="utf-8")
    settings = {"scene": str(scene_file), "fidelity": "kinematic"}
    with Session(load_spec(spec_file), log=log, world_settings=settings, blackboard=blackboard) as session:
        result = session.run(max_ticks=max_ticks, max_wall_s=300)
        assert session.world is not None
        pose = session.world.base_pose()  # type: ignore[attr-defined]
    return result, read_log(log), pose


def test_the_plain_drive_is_trapped_in_the_strip(tmp_path: Path) -> None:
    result, events, _ = _run(tmp_path, TRAP % f"NavigateToCHPose: {{name: Out, pose: {OUT}}}")
    assert result.outcome is not Outcome.SUCCEEDED
    errors = [e["message"] for e in events if e["event"] == "error"]
    assert any("the start (1.20, 0.46) at 160 deg has no room" in m for m in errors), errors


def test_the_recovery_node_retraces_the_way_in_and_drives_out(tmp_path: Path) -> None:
    drive = f'subtree: {{ref: "inspect_mapped.yaml#drive", name: Out, params: {{pose: {OUT}}}}}'
    result, events, pose = _run(tmp_path, TRAP % drive)
    assert result.outcome is Outcome.SUCCEEDED, result.reason
    assert math.dist(pose[:2], OUT[:2]) < 0.05
    recoveries = [e["message"] for e in events if e["event"] == "recovery" and e["node"].endswith("Out")]
    assert any(m.startswith("Retrace: retraced") for m in recoveries), recoveries


def test_the_search_enters_the_strip_and_finds_the_target_beyond_it(tmp_path: Path) -> None:
    # The model ranks the nightstand first for a clock: the base drives into the strip to it.
    result, events, _ = _run(
        tmp_path, resolve_spec_path("godhs").read_text(encoding="utf-8"), {"target": "clock"}, 6000
    )
    assert result.outcome is Outcome.FOUND, result.reason
    base = [row for e in events if e["event"] == "path" for row in e.get("base", [])]
    assert any(x < STRIP_END_X and y < STRIP_WIDTH_M for _, x, y, _ in base)
