"""How long each bundled scene takes to load: the file checked, then built and settled in pybullet.

An episode starts by building its home, so a slow scene is paid for in every
run of a benchmark of search strategies. For each bundled scene this reports
the rooms, carriers and items, the time to load and check the file, and the
time to build it in a headless DARKO world with the items settled, side by side
with an empty world of the same size (the robot and the floor alone), whose
ratio says what the furniture and items cost.
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path
from typing import Any

from godhs_bt.bench.report import write_results
from godhs_bt.world import create_world


def measure(name: str, repeats: int) -> dict[str, Any]:
    """Counts and median load times of one bundled scene."""
    from godhs_bt.sim.scene import bundled_scenes, load_scene

    path = bundled_scenes()[name]
    check_s, build_s, empty_s = [], [], []
    scene = None
    for _ in range(repeats):
        start = time.perf_counter()
        scene = load_scene(path)
        check_s.append(time.perf_counter() - start)
        (x0, x1), (y0, y1) = scene.bounds_m
        start = time.perf_counter()
        world = create_world({"type": "darko", "scene": name})
        build_s.append(time.perf_counter() - start)
        world.close()
        start = time.perf_counter()
        empty = create_world({"type": "darko", "floor_m": [[x0, x1], [y0, y1]]})
        empty_s.append(time.perf_counter() - start)
        empty.close()
    assert scene is not None
    build, empty_build = statistics.median(build_s), statistics.median(empty_s)
    return {
        "rooms": len(scene.rooms),
        "carriers": len(scene.carriers),
        "items": len(scene.items),
        "check_ms": statistics.median(check_s) * 1e3,
        "load_ms": build * 1e3,
        "empty_world_ms": empty_build * 1e3,
        "ratio_to_empty": build / empty_build,
    }


def main(quick: bool, out_dir: Path, repeats: int | None = None) -> int:
    """``godhs-bt bench scenes``: measure every bundled scene, write ``out_dir/scenes.json``."""
    from godhs_bt.sim.scene import bundled_scenes

    runs = repeats or (1 if quick else 3)
    results = {name: measure(name, runs) for name in sorted(bundled_scenes())}
    path = write_results("scenes", {"quick": quick, "repeats": runs, "scenes": results}, out_dir)
    lines = [
        "| scene | rooms | carriers | items | check ms | load ms | empty world ms | ratio |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, r in results.items():
        lines.append(
            f"| {name} | {r['rooms']} | {r['carriers']} | {r['items']} | {r['check_ms']:.1f} | "
            f"{r['load_ms']:.0f} | {r['empty_world_ms']:.0f} | {r['ratio_to_empty']:.2f} |"
        )
    print("\n".join(lines))
    print(f"\nwrote {path}")
    return 0
