"""How well the robot explores a home it does not know: coverage, rooms, room types, carriers, time.

GODHS starts every search by exploring (Algorithm 1, lines 2-8): its map, its rooms and their
types, and its carrier list are what the search ranks, so they must match the home. For each
bundled scene this benchmark runs the bundled ``explore`` tree (Explore, SegmentRooms,
InferRoomTypes with the offline prior, ListCarriers) from the scene's start and scores what it
produced against the scene's ground truth, which only this scoring reads:

* ``free_space_coverage``: the share of the home's free floor (rooms less walls and carriers,
  rasterised from the scene with the simulator's own wall layout) that the map knows as free;
* ``room_iou_min``: over the scene's rooms, the worst best-IoU with a segmented room;
* ``room_types_correct``: the share of the scene's rooms whose best-matching segmented room was
  typed as the scene says, or as a type the prior's tables cannot tell apart from it
  (:meth:`~godhs_bt.reasoning.prior.Knowledge.alike_room_types`: a corridor and a hall, a study and
  an office); ``room_types_exact`` without that allowance (``room_types`` lists them);
* ``carriers_found``: the share of the scene's carriers matched by a detected carrier of the same
  model whose centre lies within half the carrier's larger side (at least 0.5 m) of its pose,
  each used once, nearest first; ``carrier_position_error_m_median`` is the matched ones' median
  distance and ``false_carriers`` the detected carriers matched to none;
* ``explore_sim_s`` and ``explore_wall_s`` (the Explore behaviour's own), ``base_path_m``,
  ``scan_update_ms`` (median of a scan traced into the grid and merged into M_S) and
  ``segmentation_ms`` (segment_rooms on the final map).

Targets: coverage >= 0.95 and carriers_found >= 0.95 and false_carriers <= 1 in every scene, the
flat's room_iou_min >= 0.8, and the flat explored within 60 s of wall time in kinematic fidelity.
``--quick`` explores the flat only.
"""

from __future__ import annotations

import math
import statistics
import time
from pathlib import Path
from typing import Any

import numpy as np

from godhs_bt.bench.report import Row, at_least, at_most, print_table, write_results
from godhs_bt.metrics import match_carriers

TARGET_COVERAGE = 0.95
TARGET_FLAT_IOU = 0.8
TARGET_CARRIERS = 0.95
TARGET_FALSE_CARRIERS = 1
TARGET_FLAT_WALL_S = 60.0
QUICK_SCENES = ("flat",)


def truth_grid(
    scene: Any, resolution_m: float = 0.05, carriers: bool = True
) -> tuple[Any, dict[str, np.ndarray]]:
    """The ground-truth grid of a scene and each room's free cells in it.

    Walls (and, with ``carriers``, the carriers' footprints) are occupied, the floor of the rooms
    free, everything outside unknown; a cell belongs to what its centre lies in.
    """
    from godhs_bt.mapping.grid import OccupancyGrid
    from godhs_bt.sim.models import WALL_THICKNESS_M, wall_segments

    (x0, x1), (y0, y1) = scene.bounds_m
    frame = OccupancyGrid(resolution_m, bounds_m=((x0 - 0.5, x1 + 0.5), (y0 - 0.5, y1 + 0.5)))
    nx, ny = frame.shape
    centres = frame.centres_of(np.argwhere(np.ones((nx, ny), dtype=bool))).reshape(nx, ny, 2)
    cx, cy = centres[..., 0], centres[..., 1]
    occupied = np.zeros((nx, ny), dtype=bool)
    half = WALL_THICKNESS_M / 2
    for axis, line, (low, high), offset in wall_segments(scene):
        across, along = (cx, cy) if axis == "x" else (cy, cx)
        occupied |= (np.abs(across - (line + offset)) <= half) & (along >= low) & (along <= high)
    if carriers:
        for carrier in scene.carriers:
            x, y, yaw = carrier.pose
            cos, sin = math.cos(yaw), math.sin(yaw)
            ahead, aside = (cx - x) * cos + (cy - y) * sin, -(cx - x) * sin + (cy - y) * cos
            occupied |= (np.abs(ahead) <= carrier.size_m[0] / 2) & (np.abs(aside) <= carrier.size_m[1] / 2)
    rooms = {
        room.id: (cx > room.x[0]) & (cx < room.x[1]) & (cy > room.y[0]) & (cy < room.y[1]) & ~occupied
        for room in scene.rooms
    }
    free = np.logical_or.reduce(list(rooms.values()))
    return OccupancyGrid.from_masks(occupied, free, frame.offset_cells, resolution_m), rooms


def score(
    scene: Any, grid: Any, rooms: Any, room_types: dict[str, str], carriers: list[dict[str, Any]]
) -> dict[str, Any]:
    """The exploration's figures against the scene's ground truth (see the module docstring)."""
    from godhs_bt.mapping.frontiers import coverage
    from godhs_bt.mapping.records import room_id
    from godhs_bt.mapping.rooms import iou
    from godhs_bt.reasoning.prior import shipped

    truth, room_masks = truth_grid(scene)
    ious: dict[str, float] = {}
    typed: dict[str, dict[str, Any]] = {}
    # The segmentation's labels on the truth's cells (both lie on the world's lattice).
    window = np.zeros(truth.shape, dtype=np.int32)
    if rooms is not None:
        expanded = truth.expanded(grid.cell_bounds)
        i0, j0 = (grid.offset_cells[k] - expanded.offset_cells[k] for k in (0, 1))
        labels = np.zeros(expanded.shape, dtype=np.int32)
        labels[i0 : i0 + grid.shape[0], j0 : j0 + grid.shape[1]] = rooms.labels
        r0, s0 = (truth.offset_cells[k] - expanded.offset_cells[k] for k in (0, 1))
        window = labels[r0 : r0 + truth.shape[0], s0 : s0 + truth.shape[1]]
    types = {room.id: room.type for room in scene.rooms}
    alike = shipped().alike_room_types()
    for room, mask in room_masks.items():
        best, best_label = 0.0, None
        for region in rooms.rooms if rooms is not None else ():
            value = iou(mask, window == region.label)
            if value > best:
                best, best_label = value, region.label
        ious[room] = round(best, 4)
        inferred = room_types.get(room_id(best_label)) if best_label is not None else None
        typed[room] = {
            "type": types[room],
            "inferred": inferred,
            "exact": inferred == types[room],
            "correct": inferred in alike.get(types[room], {types[room]}),
        }
    matched, false = match_carriers(scene, carriers)
    errors = [distance for _, distance in matched.values()]
    return {
        "free_space_coverage": round(coverage(grid, truth), 4),
        "room_iou_min": min(ious.values()) if ious else 0.0,
        "room_ious": ious,
        "rooms_found": len(rooms.rooms) if rooms is not None else 0,
        "rooms_in_scene": len(scene.rooms),
        "room_types_correct": round(sum(t["correct"] for t in typed.values()) / len(typed), 4),
        "room_types_exact": round(sum(t["exact"] for t in typed.values()) / len(typed), 4),
        "room_types": typed,
        "carriers_found": round(len(matched) / len(scene.carriers), 4),
        "carriers_in_scene": len(scene.carriers),
        "carriers_detected": len(carriers),
        "carrier_position_error_m_median": round(statistics.median(errors), 4) if errors else math.nan,
        "false_carriers": len(false),
        "false_carrier_ids": false,
        "missed_carriers": sorted(c.id for c in scene.carriers if c.id not in matched),
    }


def explore(scene_name: str, fidelity: str = "kinematic", seed: int = 0) -> dict[str, Any]:
    """Run the bundled explore tree in one scene and score it."""
    import py_trees

    from godhs_bt.bt.spec import load_spec, resolve_spec_path
    from godhs_bt.mapping.rooms import segment_rooms
    from godhs_bt.session import Session
    from godhs_bt.sim.scene import load_scene, resolve_scene_path

    spec = load_spec(resolve_spec_path("explore"))
    started = time.perf_counter()
    with Session(
        spec, world_settings={"scene": scene_name, "fidelity": fidelity}, seed=seed, llm="prior"
    ) as session:
        result = session.run(max_ticks=100_000, max_wall_s=900.0)
    wall_s = time.perf_counter() - started
    storage = py_trees.blackboard.Blackboard.storage
    grid, rooms = storage.get("/grid"), storage.get("/rooms")
    if grid is None:  # scored as nothing found, so that the other scenes still run
        failed: dict[str, Any] = {name: math.nan for name in COLUMNS}
        return {
            **failed,
            "outcome": result.outcome.value,
            "reason": result.reason,
            "room_types": {},
            "missed_carriers": ["(no map)"],
            "room_ious": {},
        }
    report = storage.get("/explore_report") or {}
    figures = score(
        load_scene(resolve_scene_path(scene_name)),
        grid,
        rooms,
        storage.get("/room_types") or {},
        storage.get("/carrier_list") or [],
    )
    segmentation = []
    for _ in range(3):
        begun = time.perf_counter()
        segment_rooms(grid)
        segmentation.append((time.perf_counter() - begun) * 1e3)
    return {
        "outcome": result.outcome.value,
        "reason": result.reason,
        **figures,
        "explore_sim_s": report.get("sim_s", math.nan),
        "explore_wall_s": report.get("wall_s", math.nan),
        "episode_wall_s": round(wall_s, 3),
        "base_path_m": report.get("base_path_m", math.nan),
        "frontiers": report.get("goals"),
        "scan_update_ms": report.get("scan_update_ms", math.nan),
        "capture_ms": report.get("capture_ms", math.nan),
        "segmentation_ms": round(statistics.median(segmentation), 3),
    }


COLUMNS = (
    "free_space_coverage",
    "room_iou_min",
    "room_types_correct",
    "room_types_exact",
    "carriers_found",
    "carrier_position_error_m_median",
    "false_carriers",
    "explore_sim_s",
    "explore_wall_s",
    "base_path_m",
    "scan_update_ms",
    "segmentation_ms",
)


def table(results: dict[str, Any]) -> str:
    """One row per scene, the figures as columns."""
    lines = ["| scene | " + " | ".join(COLUMNS) + " |", "|---" * (len(COLUMNS) + 1) + "|"]
    for name, figures in results["scenes"].items():
        shown = [f"{figures[c]:.4g}" if isinstance(figures[c], float) else str(figures[c]) for c in COLUMNS]
        lines.append(f"| {name} | " + " | ".join(shown) + " |")
    return "\n".join(lines)


def rows(results: dict[str, Any]) -> list[Row]:
    """The figures with targets, per scene."""
    figures: list[Row] = []
    for name, f in results["scenes"].items():
        figures.append(
            (f"free_space_coverage {name}", f["free_space_coverage"], "", at_least(TARGET_COVERAGE))
        )
        if name == "flat":
            figures.append((f"room_iou_min {name}", f["room_iou_min"], "", at_least(TARGET_FLAT_IOU)))
        else:
            figures.append((f"room_iou_min {name}", f["room_iou_min"], ""))
        wrong = [f"{room} as {t['inferred']}" for room, t in f["room_types"].items() if not t["correct"]]
        figures.append(
            (f"room_types_correct {name}", f["room_types_correct"], "wrong: " + (", ".join(wrong) or "none"))
        )
        missed = ", ".join(f["missed_carriers"]) or "none"
        figures.append(
            (f"carriers_found {name}", f["carriers_found"], f"missed: {missed}", at_least(TARGET_CARRIERS))
        )
        figures.append((f"false_carriers {name}", f["false_carriers"], "", at_most(TARGET_FALSE_CARRIERS)))
        if name == "flat" and results["fidelity"] == "kinematic":
            figures.append(
                (f"explore_wall_s {name}", f["explore_wall_s"], "kinematic", at_most(TARGET_FLAT_WALL_S))
            )
    return figures


def run(scenes: tuple[str, ...] | None, fidelity: str) -> dict[str, Any]:
    """Explore every scene; the figures written to ``results/explore.json``."""
    from godhs_bt.sim.scene import bundled_scenes

    names = scenes if scenes is not None else tuple(sorted(bundled_scenes()))
    return {"fidelity": fidelity, "scenes": {name: explore(name, fidelity) for name in names}}


def main(quick: bool, out_dir: Path, fidelity: str | None = None) -> int:
    """``godhs-bt bench explore``: explore, write ``out_dir/explore.json``, print the tables."""
    results = run(QUICK_SCENES if quick else None, fidelity or "kinematic")
    path = write_results("explore", {"quick": quick, **results}, out_dir)
    print(table(results) + "\n")
    print_table("explore", rows(results), path)
    return 0
