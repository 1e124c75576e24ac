"""A top-down picture of a scene, to see at a glance what a scene file (or the generator) made.

Reading coordinates in YAML does not show a blocked doorway or a sofa facing the wall; a plan
does. :func:`draw` renders rooms (filled by type, labelled with id and type), doorways (gaps in
the walls), carriers (their rotated footprints with ids and a tick on the front) and items
(dots in their catalogue colour, labelled with their type, one marker per feature) to a PNG.

matplotlib is imported inside :func:`draw` with the Agg backend, so importing the simulator
stays fast and needs no display.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from .catalogue import ITEMS
from .scene import Scene

# Pale fills by room type, so that kinds of room stand apart; others are grey.
ROOM_COLOURS = {
    "corridor": "#eeeeee",
    "hall": "#e8e4dc",
    "living_room": "#fdf0d5",
    "kitchen": "#e3f2e1",
    "dining_room": "#f3ead9",
    "bedroom": "#e4ebf7",
    "kids_room": "#f7e4ef",
    "study": "#ece4f5",
    "office": "#e6eef0",
    "bathroom": "#dcf1f5",
    "restroom": "#dcf1f5",
    "laundry_room": "#eef5dc",
    "storage_room": "#f0ece4",
    "garage": "#e0e0e0",
}
FEATURE_MARKERS = {"top": "o", "inside": "s", "bottom": "v", "sides": "D"}


def draw(scene: Scene, png_path: str | Path, dpi: int = 110) -> Path:
    """Write a top-down plan of ``scene`` to ``png_path``; returns the path."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Polygon, Rectangle

    (x_min, x_max), (y_min, y_max) = scene.bounds_m
    width, height = x_max - x_min, y_max - y_min
    scale = min(1.4, 16.0 / max(width, 1.0))  # inches per metre: large flats shrink to fit
    fig, ax = plt.subplots(figsize=(max(6.0, width * scale + 1.5), max(4.5, height * scale + 1.5)))
    wall: dict[str, Any] = {"color": "#333333", "linewidth": 2.2, "solid_capstyle": "butt", "zorder": 3}

    for room in scene.rooms:
        ax.add_patch(
            Rectangle(
                (room.x[0], room.y[0]), room.x[1] - room.x[0], room.y[1] - room.y[0],
                facecolor=ROOM_COLOURS.get(room.type, "#f2f2f2"), edgecolor="none", zorder=1,
            )
        )  # fmt: skip
        label = room.id if room.id == room.type else f"{room.id}\n({room.type})"
        ax.text(
            (room.x[0] + room.x[1]) / 2, room.y[1] - 0.15, label, ha="center", va="top", fontsize=9,
            fontweight="bold", color="#444444", zorder=13,
            bbox={"boxstyle": "round,pad=0.15", "facecolor": "white", "edgecolor": "none", "alpha": 0.7},
        )  # fmt: skip
    for room in scene.rooms:
        x0, x1, y0, y1 = room.x[0], room.x[1], room.y[0], room.y[1]
        for (ax_, ay), (bx, by) in (((x0, y0), (x1, y0)), ((x1, y0), (x1, y1)), ((x1, y1), (x0, y1)),
                                     ((x0, y1), (x0, y0))):  # fmt: skip
            ax.plot([ax_, bx], [ay, by], **wall)
    for door in scene.doors:
        # A doorway is a gap in the wall: paint the floor over the wall, then mark the jambs.
        x, y = door.at
        half = door.width_m / 2
        first = scene.room(door.rooms[0])
        vertical = abs(x - first.x[0]) < 1e-6 or abs(x - first.x[1]) < 1e-6
        ends = ((x, y - half), (x, y + half)) if vertical else ((x - half, y), (x + half, y))
        ax.plot(*zip(*ends, strict=True), color="white", linewidth=4.5, solid_capstyle="butt", zorder=4)
        colour = "#2e8b57" if door.open else "#8b4513"
        ax.plot(
            *zip(*ends, strict=True),
            color=colour,
            linewidth=1.2,
            linestyle=":" if door.open else "-",
            zorder=5,
        )
        for ex, ey in ends:
            ax.plot(ex, ey, marker="|" if not vertical else "_", color="#333333", markersize=7, zorder=5)

    offsets: dict[str, int] = {}
    for carrier in scene.carriers:
        corners = carrier.footprint()
        ax.add_patch(
            Polygon(corners, closed=True, facecolor="#c9b79c", edgecolor="#6b5a45", linewidth=1.0, zorder=6)
        )
        x, y, yaw = carrier.pose
        # A tick from the centre towards the front (+x of the model), where it opens.
        reach = carrier.size_m[0] / 2
        ax.plot([x, x + reach * math.cos(yaw)], [y, y + reach * math.sin(yaw)], color="#6b5a45",
                linewidth=1.0, zorder=7)  # fmt: skip
        label_box = {"boxstyle": "round,pad=0.1", "facecolor": "#f5efe6", "edgecolor": "none", "alpha": 0.8}
        ax.text(x, y, carrier.id, ha="center", va="center", fontsize=6.5, color="#2b2118", zorder=9,
                bbox=label_box)  # fmt: skip
        offsets[carrier.id] = 0

    for item in scene.items:
        carrier = scene.carrier(item.carrier)
        x, y, _ = carrier.pose
        # Items on one carrier sit on a small ring around its centre so that none hides another.
        index = offsets[carrier.id]
        offsets[carrier.id] += 1
        angle = math.pi / 2 + index * 2.4
        radius = 0.28 + 0.06 * (index // 3)
        ix, iy = x + radius * math.cos(angle), y + radius * math.sin(angle)
        rgba = ITEMS[item.type].rgba if item.type in ITEMS else (0.2, 0.2, 0.2, 1.0)
        ax.plot(ix, iy, marker=FEATURE_MARKERS.get(item.feature, "o"), markersize=6, color=rgba,
                markeredgecolor="black", markeredgewidth=0.6, zorder=10)  # fmt: skip
        ax.text(ix + 0.09, iy, item.type, fontsize=6, va="center", color="#1a1a1a", zorder=11)

    if scene.start is not None:
        sx, sy, syaw = scene.start
        ax.plot(sx, sy, marker="*", markersize=13, color="#d62728", markeredgecolor="black", zorder=12)
        ax.annotate("", (sx + 0.5 * math.cos(syaw), sy + 0.5 * math.sin(syaw)), (sx, sy),
                    arrowprops={"arrowstyle": "->", "color": "#d62728"}, zorder=12)  # fmt: skip

    handles: list[Any] = [
        Line2D(
            [], [], marker=m, linestyle="none", color="#999999", markeredgecolor="black", label=f"item: {f}"
        )
        for f, m in FEATURE_MARKERS.items()
    ]
    handles += [
        Line2D(
            [],
            [],
            marker="*",
            linestyle="none",
            color="#d62728",
            markeredgecolor="black",
            label="robot start",
        ),
        Line2D([], [], color="#2e8b57", linestyle=":", label="doorway"),
    ]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    ax.set_title(
        f"{scene.name}: {len(scene.rooms)} rooms, {len(scene.carriers)} carriers, {len(scene.items)} items",
        fontsize=11,
    )
    ax.set_xlim(x_min - 0.3, x_max + 0.3)
    ax.set_ylim(y_min - 0.3, y_max + 0.3)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.tick_params(labelsize=8)
    fig.tight_layout()
    path = Path(png_path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path
