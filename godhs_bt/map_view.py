"""``godhs-bt map show LOG --png OUT``: what an exploration built, drawn from its episode log.

The mapping behaviours log what they made once, when it is final, as ``map`` events
(:mod:`godhs_bt.behaviours.mapping`): Explore the occupancy grid (packed, see
:meth:`~godhs_bt.mapping.grid.OccupancyGrid.to_record`), the base's path and the carriers;
SegmentRooms the rooms' outlines; InferRoomTypes their types; ListCarriers the carriers with their
rooms. The latest value of each is drawn: the grid (free, occupied, unknown, and in dark grey the
obstacles only its off-plane layer holds: low furniture the LiDAR passes over), each room's
outline with its ID and inferred type, the exploration's path from the robot's start, and each
carrier's footprint with its ID. A search's log adds the base's path after the exploration (from
the runner's ``path`` events, :func:`godhs_bt.metrics.search_path`), the carriers it searched (its
``search`` events, outlined in blue) and where the target was seen (``{found}``, a star).
matplotlib is imported here only, when a picture is drawn.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from godhs_bt.errors import GodhsError
from godhs_bt.events import Map, Search, Write
from godhs_bt.vocabulary import FOUND_KEY

FIELDS = ("grid", "rooms", "room_types", "carriers", "trajectory")
# The search's path, apart from the exploration's (red) and the searched carriers' outlines (blue).
SEARCH_PATH_COLOUR = "magenta"


def map_layers(events: list[dict[str, Any]]) -> dict[str, Any]:
    """The latest value of each of :data:`FIELDS` among the log's ``map`` events."""
    layers: dict[str, Any] = {}
    for event in events:
        if event.get("event") != Map.kind:
            continue
        layers.update({name: event[name] for name in FIELDS if name in event})
    return layers


def draw(log: str | Path, png: str | Path) -> Path:
    """Draw the map of episode log ``log`` into ``png``; returns the PNG's path.

    Raises:
        GodhsError: the log cannot be read or holds no map (no Explore ran to its end).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from godhs_bt.bt.episode_log import read_log
    from godhs_bt.mapping.grid import OccupancyGrid
    from godhs_bt.metrics import search_path

    try:
        events = read_log(log)
    except OSError as exc:
        raise GodhsError(f"cannot read the episode log {log}: {exc}") from None
    layers = map_layers(events)
    if "grid" not in layers:
        raise GodhsError(f"{log} holds no map: no 'map' event with a grid (an Explore that ended logs one)")
    grid = OccupancyGrid.from_record(layers["grid"])
    states = np.where(
        grid.occupied(), 0.0, np.where(grid.off_plane_occupied(), 0.35, np.where(grid.free(), 1.0, 0.6))
    )
    (x0, x1), (y0, y1) = grid.bounds_m
    figure, axes = plt.subplots(figsize=(max(6.0, (x1 - x0) * 0.6), max(4.0, (y1 - y0) * 0.6)))
    axes.imshow(states.T, origin="lower", extent=(x0, x1, y0, y1), cmap="gray", vmin=0, vmax=1)
    types = layers.get("room_types", {})
    colours = plt.get_cmap("tab10")
    for index, room in enumerate(layers.get("rooms", [])):
        polygon = np.array(room["polygon"])
        if len(polygon) < 3:
            continue
        closed = np.vstack([polygon, polygon[:1]])
        axes.fill(closed[:, 0], closed[:, 1], color=colours(index % 10), alpha=0.25)
        axes.plot(closed[:, 0], closed[:, 1], color=colours(index % 10), linewidth=1.2)
        label = f"{room['id']}\n{types.get(room['id'], '?')}"
        axes.text(
            room["centroid"][0],
            room["centroid"][1],
            label,
            ha="center",
            va="center",
            fontsize=9,
            weight="bold",
        )
    path = np.array(layers.get("trajectory", []))
    if len(path):
        axes.plot(path[:, 0], path[:, 1], color="red", linewidth=1.5, label="exploration's path")
        axes.plot(*path[0], marker="*", color="red", markersize=12, label="start")
    searching = np.array(search_path(events))
    if len(searching):
        axes.plot(searching[:, 0], searching[:, 1], color=SEARCH_PATH_COLOUR, linewidth=2.0,
                  label="search's path")  # fmt: skip
    searched = {e["carrier"] for e in events if e.get("event") == Search.kind}
    for carrier in layers.get("carriers", []):
        footprint = np.array(carrier["footprint"])
        if len(footprint) >= 3:
            closed = np.vstack([footprint, footprint[:1]])
            axes.fill(closed[:, 0], closed[:, 1], color="tab:orange", alpha=0.7)
            if carrier["id"] in searched:
                axes.plot(closed[:, 0], closed[:, 1], color="tab:blue", linewidth=2.0)
        axes.annotate(carrier["id"], carrier["xy"], fontsize=6, ha="center", va="bottom", color="darkblue")
    if searched:
        axes.plot([], [], color="tab:blue", linewidth=2.0, label=f"searched ({len(searched)} carriers)")
    found = [e["value"] for e in events if e.get("event") == Write.kind and e.get("key") == FOUND_KEY]
    if found and found[-1].get("position") is not None:
        x, y = found[-1]["position"][:2]
        axes.plot(x, y, marker="*", color="lime", markeredgecolor="black", markersize=16, linestyle="",
                  label=f"{found[-1]['type']} found")  # fmt: skip
    axes.set_xlabel("x [m]")
    axes.set_ylabel("y [m]")
    axes.set_aspect("equal")
    axes.set_title(
        f"{Path(log).name}: {len(layers.get('rooms', []))} rooms, {len(layers.get('carriers', []))} carriers"
    )
    if len(path) or len(searching) or searched:
        axes.legend(loc="upper right", fontsize=8)
    out = Path(png)
    out.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(out, dpi=110, bbox_inches="tight")
    plt.close(figure)
    return out
