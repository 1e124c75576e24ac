"""A top-down picture of a scene, to see at a glance what a scene file (or the generator) made.

Reading coordinates in YAML does not show a blocked doorway or a sofa facing the wall; a plan
does. :func:`plan_figure` draws rooms (filled by type, labelled with id and type), doorways
(green gaps in the walls), closed doors (a brown leaf across the gap with its swing),
carriers (their rotated footprints with ids and a tick on the front), items (markers in their
catalogue colour, the shape telling the feature, labelled with their type) and the robot's
start; :func:`draw` writes that picture to a PNG.

Every item is drawn inside its carrier's footprint, on a grid laid over the footprint in the
carrier's own frame, so that a small nightstand's items stay on the nightstand. Labels are
placed one by one (rooms, then carriers, then items) at the free spot nearest to what they
name that overlaps no label placed before, and avoids markers, other carriers and walls where
it can; a label pushed away from its marker or carrier gets a thin leader line back to it.
The placement works in the figure's pixels, so it is exact for the PNG written and the same
on every run.

matplotlib is imported inside the functions that draw, and without pyplot (the figure has its
own Agg canvas), so importing the simulator stays fast and needs no display.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from godhs_bt.vocabulary import FEATURES

from .scene import EPS_M, Carrier, Door, Scene

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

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
DOORWAY_COLOUR = "#2ca25f"
DOOR_COLOUR = "#8b4513"
CARRIER_FILL, CARRIER_EDGE = "#c9b79c", "#6b5a45"
# The plan is at most this wide [in]; larger homes get fewer inches per metre.
MAX_PLAN_WIDTH_IN = 20.0
MAX_SCALE_IN_PER_M = 1.4
# Item markers [pt]: as large as this, but never larger than a fraction of their grid cell.
MARKER_PT = 6.5
MIN_MARKER_PT = 3.5
MARKER_CELL_FRACTION = 0.75
# Label placement [px]: the free space kept around each label, the spacing of candidate spots,
# and how far from what it names a label is first looked for.
LABEL_PAD_PX = 2.0
SEARCH_STEP_PX = 5.0
SEARCH_RADIUS_PX = 110.0
# What a label costs besides its distance [px]: covering an item marker, a line (a wall or a
# carrier's front tick), or (per unit of its own area) another carrier's footprint.
COVER_MARKER_PX = 60.0
COVER_LINE_PX = 35.0
COVER_CARRIER_PX = 30.0
# Where along a candidate's leader line it is checked for crossing a label (fractions of it).
LEADER_SAMPLES = np.linspace(0.1, 0.9, 9)
# A room's label may move far within its room to stand on free floor.
COVER_CARRIER_BY_ROOM_LABEL_PX = 400.0

Box = tuple[float, float, float, float]  # (x0, y0, x1, y1) [px]


def item_positions(scene: Scene) -> list[tuple[float, float]]:
    """Where each item of ``scene.items`` is drawn [m], in the same order.

    A carrier's items are spread over a grid that covers its footprint in the carrier's frame,
    one item to a cell, with about as many columns per row as the footprint is longer than wide.
    They are taken feature by feature (top, bottom, sides, inside), so that alike markers sit
    together; every position is the centre of a cell and so lies inside the rotated footprint.
    """
    groups: dict[str, list[int]] = {}
    for index, item in enumerate(scene.items):
        groups.setdefault(item.carrier, []).append(index)
    positions: list[tuple[float, float]] = [(0.0, 0.0)] * len(scene.items)
    for carrier_id, indices in groups.items():
        carrier = scene.carrier(carrier_id)
        ordered = sorted(indices, key=lambda i: FEATURES.index(scene.items[i].feature))
        columns, rows = _grid(carrier, len(ordered))
        length, width = carrier.size_m[0], carrier.size_m[1]
        x, y, yaw = carrier.pose
        cos, sin = math.cos(yaw), math.sin(yaw)
        for slot, index in enumerate(ordered):
            # Rows run along the carrier's y axis, columns along its x axis.
            local_x = -length / 2 + (slot % columns + 0.5) * length / columns
            local_y = width / 2 - (slot // columns + 0.5) * width / rows
            positions[index] = (x + local_x * cos - local_y * sin, y + local_x * sin + local_y * cos)
    return positions


def _grid(carrier: Carrier, count: int) -> tuple[int, int]:
    """(columns, rows) of the grid that holds ``count`` items on ``carrier``."""
    length, width = carrier.size_m[0], carrier.size_m[1]
    columns = max(1, min(count, round(math.sqrt(count * length / width))))
    return columns, math.ceil(count / columns)


def plan_figure(scene: Scene, dpi: int = 110) -> Figure:
    """The top-down plan of ``scene`` as a matplotlib Figure with its own Agg canvas.

    The figure is laid out before the labels are placed, and nothing moves afterwards, so the
    window extents of its artists are those of the PNG: ``ax.texts`` of its one axes are the
    room, carrier and item labels (and the robot's start arrow, without text), and the item
    markers are the lines whose gid is ``item:<index into scene.items>``.

    Args:
        scene: the scene to draw.
        dpi: pixels per inch of the figure (and of the PNG that :func:`draw` writes).

    Returns:
        The figure; it holds no pyplot state, so dropping it frees it.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    (x_min, x_max), (y_min, y_max) = scene.bounds_m
    width, height = x_max - x_min, y_max - y_min
    scale = min(MAX_SCALE_IN_PER_M, MAX_PLAN_WIDTH_IN / max(width, 1.0))  # [in/m]
    fig = Figure(figsize=(max(6.0, width * scale + 2.5), max(4.5, height * scale + 1.2)), dpi=dpi)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()

    _draw_rooms(ax, scene)
    _draw_doors(ax, scene)
    _draw_carriers(ax, scene)
    if scene.start is not None:
        sx, sy, syaw = scene.start
        ax.plot(sx, sy, marker="*", markersize=13, color="#d62728", markeredgecolor="black", zorder=12)
        ax.annotate("", (sx + 0.5 * math.cos(syaw), sy + 0.5 * math.sin(syaw)), (sx, sy),
                    arrowprops={"arrowstyle": "->", "color": "#d62728"}, zorder=12)  # fmt: skip
    _legend(ax)
    ax.set_title(
        f"{scene.name}: {len(scene.rooms)} rooms, {len(scene.doors)} doors, "
        f"{len(scene.carriers)} carriers, {len(scene.items)} items",
        fontsize=11,
    )
    ax.set_xlim(x_min - 0.3, x_max + 0.3)
    ax.set_ylim(y_min - 0.3, y_max + 0.3)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.tick_params(labelsize=8)
    fig.tight_layout()
    # Markers are sized and labels placed in pixels, so the axes must have their final place and
    # aspect first.
    fig.canvas.draw()
    (x0, _), (x1, _) = ax.transData.transform([(0.0, 0.0), (1.0, 0.0)])
    markers = _draw_items(ax, scene, (x1 - x0) * 72.0 / dpi)
    _place_labels(ax, scene, markers)
    return fig


def draw(scene: Scene, png_path: str | Path, dpi: int = 110) -> Path:
    """Write the top-down plan of ``scene`` (see :func:`plan_figure`) to a PNG.

    Args:
        scene: the scene to draw.
        png_path: the PNG to write; missing folders are made.
        dpi: pixels per inch.

    Returns:
        The path written.
    """
    fig = plan_figure(scene, dpi)
    path = Path(png_path)
    path.parent.mkdir(parents=True, exist_ok=True)
    # The legend stands right of the plan, which the layout of an equal-aspect axes may not leave
    # room for; the PNG is cut to what is drawn.
    fig.savefig(path, dpi=dpi, bbox_inches="tight", pad_inches=0.1)
    return path


# -- drawing ----------------------------------------------------------------------------------------


def _draw_rooms(ax: Axes, scene: Scene) -> None:
    from matplotlib.patches import Rectangle

    for room in scene.rooms:
        ax.add_patch(
            Rectangle(
                (room.x[0], room.y[0]), room.x[1] - room.x[0], room.y[1] - room.y[0],
                facecolor=ROOM_COLOURS.get(room.type, "#f2f2f2"), edgecolor="#333333", linewidth=2.2,
                zorder=1,
            )
        )  # fmt: skip


def _door_geometry(scene: Scene, door: Door) -> tuple[tuple[float, float], tuple[float, float], bool, float]:
    """(one end, the other end, whether the wall is vertical, +1 or -1 towards the first room)."""
    x, y = door.at
    half = door.width_m / 2
    first = scene.room(door.rooms[0])
    if abs(x - first.x[0]) < EPS_M or abs(x - first.x[1]) < EPS_M:
        return (x, y - half), (x, y + half), True, 1.0 if abs(x - first.x[0]) < EPS_M else -1.0
    return (x - half, y), (x + half, y), False, 1.0 if abs(y - first.y[0]) < EPS_M else -1.0


def _draw_doors(ax: Axes, scene: Scene) -> None:
    from matplotlib.patches import Arc

    for door in scene.doors:
        start, end, vertical, into = _door_geometry(scene, door)
        xs, ys = (start[0], end[0]), (start[1], end[1])
        # A doorway is a gap in the wall: paint the floor over the wall, then mark it.
        ax.plot(xs, ys, color="white", linewidth=4.0, solid_capstyle="butt", zorder=4)
        jamb = "_" if vertical else "|"
        ax.plot(xs, ys, linestyle="none", marker=jamb, color="#333333", markersize=9, zorder=5)
        if door.open:
            ax.plot(xs, ys, color=DOORWAY_COLOUR, linewidth=5.0, alpha=0.75, solid_capstyle="butt", zorder=5)
            continue
        # A closed door: its leaf across the gap and the quarter circle it swings through,
        # hinged at the first end and opening into the first room.
        ax.plot(xs, ys, color=DOOR_COLOUR, linewidth=3.0, solid_capstyle="butt", zorder=5)
        along = 90.0 if vertical else 0.0
        across = (0.0 if into > 0 else 180.0) if vertical else (90.0 if into > 0 else 270.0)
        theta1, theta2 = (along, across) if (across - along) % 360.0 <= 180.0 else (across, along)
        ax.add_patch(
            Arc(start, 2 * door.width_m, 2 * door.width_m, theta1=theta1, theta2=theta2,
                color=DOOR_COLOUR, linewidth=0.9, linestyle="--", zorder=5)
        )  # fmt: skip


def _draw_carriers(ax: Axes, scene: Scene) -> None:
    from matplotlib.patches import Polygon

    for carrier in scene.carriers:
        ax.add_patch(
            Polygon(carrier.footprint(), closed=True, facecolor=CARRIER_FILL, edgecolor=CARRIER_EDGE,
                    linewidth=1.0, zorder=6)
        )  # fmt: skip
        x, y, yaw = carrier.pose
        # A tick from the centre towards the front (+x of the model), where it opens.
        reach = carrier.size_m[0] / 2
        ax.plot([x, x + reach * math.cos(yaw)], [y, y + reach * math.sin(yaw)], color=CARRIER_EDGE,
                linewidth=1.0, zorder=7)  # fmt: skip


def _draw_items(ax: Axes, scene: Scene, pt_per_m: float) -> list[float]:
    """Draw the item markers; returns each one's size [pt], in the order of ``scene.items``."""
    counts: dict[str, int] = {}
    for item in scene.items:
        counts[item.carrier] = counts.get(item.carrier, 0) + 1
    sizes = []
    for index, (item, (ix, iy)) in enumerate(zip(scene.items, item_positions(scene), strict=True)):
        carrier = scene.carrier(item.carrier)
        columns, rows = _grid(carrier, counts[item.carrier])
        cell_m = min(carrier.size_m[0] / columns, carrier.size_m[1] / rows)
        size = max(MIN_MARKER_PT, min(MARKER_PT, MARKER_CELL_FRACTION * cell_m * pt_per_m))
        rgba = scene.item_type(item.type).rgba
        ax.plot(ix, iy, marker=FEATURE_MARKERS[item.feature], markersize=size, color=rgba,
                markeredgecolor="black", markeredgewidth=0.6, zorder=10, gid=f"item:{index}")  # fmt: skip
        sizes.append(size)
    return sizes


def _legend(ax: Axes) -> None:
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles: list[Any] = [
        Line2D([], [], color=DOORWAY_COLOUR, linewidth=5.0, alpha=0.75, label="doorway (open)"),
        Line2D([], [], color=DOOR_COLOUR, linewidth=3.0, label="closed door (dashed: its swing)"),
        Patch(facecolor=CARRIER_FILL, edgecolor=CARRIER_EDGE, label="carrier (tick: its front)"),
    ]
    marker_style: dict[str, Any] = {"linestyle": "none", "markeredgecolor": "black"}
    handles += [
        Line2D([], [], marker=marker, color="#999999", label=f"item: {feature}", **marker_style)
        for feature, marker in FEATURE_MARKERS.items()
    ]
    handles.append(
        Line2D([], [], marker="*", markersize=10, color="#d62728", label="robot start", **marker_style)
    )
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)


# -- labels ---------------------------------------------------------------------------------------


def _place_labels(ax: Axes, scene: Scene, marker_sizes: Sequence[float]) -> None:
    """Add the room, carrier and item labels where they overlap no other label, with leaders."""
    from matplotlib import patheffects

    renderer = ax.figure.canvas.get_renderer()  # type: ignore[attr-defined]
    to_px = ax.transData.transform
    px_per_pt = ax.figure.dpi / 72.0
    frame = ax.get_window_extent(renderer)
    placer = _Placer((frame.x0, frame.y0, frame.x1, frame.y1))

    def px_box(points: Sequence[tuple[float, float]]) -> Box:
        corners = to_px(np.asarray(points, dtype=float))
        return (*corners.min(axis=0), *corners.max(axis=0))

    markers = []
    for (ix, iy), size in zip(item_positions(scene), marker_sizes, strict=True):
        cx, cy = to_px((ix, iy))
        half = size * px_per_pt / 2
        markers.append((cx - half, cy - half, cx + half, cy + half))
    # Doorways and the robot's start are to be seen as much as the items are.
    for door in scene.doors:
        start, end, _, _ = _door_geometry(scene, door)
        x0, y0, x1, y1 = px_box([start, end])
        markers.append((x0 - 5, y0 - 5, x1 + 5, y1 + 5))
    if scene.start is not None:
        sx, sy = to_px(scene.start[:2])
        markers.append((sx - 8, sy - 8, sx + 8, sy + 8))
    carriers = {carrier.id: px_box(carrier.footprint()) for carrier in scene.carriers}
    lines: list[Box] = []
    for room in scene.rooms:
        x0, y0, x1, y1 = px_box([(room.x[0], room.y[0]), (room.x[1], room.y[1])])
        lines += [(x0 - 1, y0 - 1, x1 + 1, y0 + 1), (x0 - 1, y1 - 1, x1 + 1, y1 + 1),
                  (x0 - 1, y0 - 1, x0 + 1, y1 + 1), (x1 - 1, y0 - 1, x1 + 1, y1 + 1)]  # fmt: skip
    for carrier in scene.carriers:
        x, y, yaw = carrier.pose
        reach = carrier.size_m[0] / 2
        lines.append(px_box([(x, y), (x + reach * math.cos(yaw), y + reach * math.sin(yaw))]))
    placer.markers = np.asarray(markers, dtype=float).reshape(-1, 4)
    placer.lines = np.asarray(lines, dtype=float).reshape(-1, 4)

    def label(text: str, anchor: Box, style: dict[str, Any], leader_px: float = 2.0, **where: Any) -> None:
        artist = ax.text(0.0, 0.0, text, ha="center", va="center", **style)
        extent = artist.get_window_extent(renderer)
        box, leader = placer.place(anchor, extent.width, extent.height, leader_px, **where)
        centre = ((box[0] + box[2]) / 2, (box[1] + box[3]) / 2)
        inverse = ax.transData.inverted()
        artist.set_position(tuple(inverse.transform(centre)))
        if leader is not None:
            (ax_, ay), (bx, by) = inverse.transform(leader)
            ax.plot([ax_, bx], [ay, by], color="#555555", linewidth=0.5, zorder=8)

    room_style = {"fontsize": 9, "fontweight": "bold", "color": "#444444", "zorder": 13,
                  "bbox": {"boxstyle": "round,pad=0.15", "facecolor": "white", "edgecolor": "none",
                           "alpha": 0.7}}  # fmt: skip
    for room in scene.rooms:
        area = px_box([(room.x[0], room.y[0]), (room.x[1], room.y[1])])
        # Room labels stay in their room, clear of its walls and as near its top edge as they can.
        inside = (area[0] + 8, area[1] + 8, area[2] - 8, area[3] - 8)
        text = room.id if room.id == room.type else f"{room.id}\n({room.type})"
        label(text, (inside[0], inside[3], inside[2], inside[3]), room_style, within=inside,
              carriers=carriers, cover_carrier_px=COVER_CARRIER_BY_ROOM_LABEL_PX)  # fmt: skip

    carrier_style = {"fontsize": 6.5, "color": "#2b2118", "zorder": 9,
                     "bbox": {"boxstyle": "round,pad=0.1", "facecolor": "#f5efe6", "edgecolor": "none",
                              "alpha": 0.85}}  # fmt: skip
    for carrier in scene.carriers:
        label(carrier.id, carriers[carrier.id], carrier_style, own=carrier.id, carriers=carriers)

    item_style = {"fontsize": 6, "color": "#1a1a1a", "zorder": 11,
                  "path_effects": [patheffects.withStroke(linewidth=2.0, foreground="white")]}  # fmt: skip
    for item, box, size in zip(scene.items, markers[: len(scene.items)], marker_sizes, strict=True):
        centre = ((box[0] + box[2]) / 2, (box[1] + box[3]) / 2)
        label(item.type, (*centre, *centre), item_style, carriers=carriers,
              gap_px=size * px_per_pt / 2 + 1.5, leader_px=size * px_per_pt / 2 + 4.0)  # fmt: skip


class _Placer:
    """Chooses label boxes that overlap no box chosen before, in a frame [px].

    A label is looked for on a grid of spots around what it names, nearest first; a spot is
    allowed when it keeps :data:`LABEL_PAD_PX` from every label placed and lies in the frame
    (and in ``within``); among the allowed, the cheapest wins: its distance to what it names
    plus the cost of the markers, lines and other carriers it covers and of the labels its
    leader line would cross. The grid grows until a spot is allowed.
    """

    def __init__(self, frame: Box) -> None:
        self.frame = frame
        self.placed = np.zeros((0, 4))
        self.markers = np.zeros((0, 4))
        self.lines = np.zeros((0, 4))

    def place(
        self,
        anchor: Box,
        width: float,
        height: float,
        leader_px: float,
        within: Box | None = None,
        own: str | None = None,
        carriers: dict[str, Box] | None = None,
        gap_px: float = 1.0,
        cover_carrier_px: float = COVER_CARRIER_PX,
    ) -> tuple[Box, tuple[tuple[float, float], tuple[float, float]] | None]:
        """A ``width`` x ``height`` label's box [px] for what lies in ``anchor``, and its leader line.

        Both are reserved: later labels keep off the box and, where they can, off the leader.

        Args:
            anchor: the box of what the label names (a point for an item) [px].
            width: the label's width [px].
            height: the label's height [px].
            leader_px: a label farther than this from its anchor gets a leader line [px].
            within: a box the label must lie in, or None for the whole frame.
            own: the carrier the label names, whose footprint it may cover freely.
            carriers: every carrier's footprint box, by id, to keep off; None to ignore them.
            gap_px: the distance kept from a point anchor [px].
            cover_carrier_px: the cost of covering other carriers, per unit of the label's area [px].

        Returns:
            The label's box (x0, y0, x1, y1) and the leader's (start, end), or None without one.
        """
        bounds = within or self.frame
        radius = SEARCH_RADIUS_PX
        # Beyond this radius the grid covers the whole frame, and growing it would find nothing new.
        largest = 2 * max(self.frame[2] - self.frame[0], self.frame[3] - self.frame[1])
        others = np.asarray([b for k, b in (carriers or {}).items() if k != own], dtype=float).reshape(-1, 4)
        while True:
            centres = self._spots(anchor, width, height, radius, gap_px)
            boxes = np.column_stack(
                (centres[:, 0] - width / 2, centres[:, 1] - height / 2,
                 centres[:, 0] + width / 2, centres[:, 1] + height / 2)
            )  # fmt: skip
            allowed = (
                (boxes[:, 0] >= bounds[0])
                & (boxes[:, 1] >= bounds[1])
                & (boxes[:, 2] <= bounds[2])
                & (boxes[:, 3] <= bounds[3])
                & ~_overlaps(boxes, self.placed, LABEL_PAD_PX).any(axis=1)
            )
            if allowed.any() or radius > largest:
                break
            radius *= 2
        starts, ends = _nearest_points(anchor, boxes)
        lengths = np.hypot(*(ends - starts).T)
        cost = lengths - (gap_px if anchor[0] == anchor[2] else 0.0)
        cost += 0.05 * np.hypot(centres[:, 0] - (anchor[0] + anchor[2]) / 2,
                                centres[:, 1] - (anchor[1] + anchor[3]) / 2)  # fmt: skip
        cost += COVER_MARKER_PX * _overlaps(boxes, self.markers, 0.5).sum(axis=1)
        cost += COVER_LINE_PX * _overlaps(boxes, self.lines, 0.0).any(axis=1)
        cost += cover_carrier_px * _covered(boxes, others) / (width * height)
        along = starts[:, None, :] + LEADER_SAMPLES[None, :, None] * (ends - starts)[:, None, :]
        crossing = _inside(along.reshape(-1, 2), self.placed).reshape(len(boxes), -1).any(axis=1)
        cost += COVER_MARKER_PX * (crossing & (lengths > leader_px))
        cost[~allowed] = np.inf
        best = int(np.argmin(cost))
        self.placed = np.vstack((self.placed, boxes[best]))
        box = (float(boxes[best, 0]), float(boxes[best, 1]), float(boxes[best, 2]), float(boxes[best, 3]))
        if lengths[best] <= leader_px:
            return box, None
        start, end = starts[best], ends[best]
        # The leader, as dots a few pixels apart, is a line later labels keep off.
        dots = start + np.linspace(0.0, 1.0, max(2, int(lengths[best] / 3.0)))[:, None] * (end - start)
        self.lines = np.vstack((self.lines, np.hstack((dots - 0.5, dots + 0.5))))
        return box, ((float(start[0]), float(start[1])), (float(end[0]), float(end[1])))

    @staticmethod
    def _spots(anchor: Box, width: float, height: float, radius: float, gap_px: float) -> np.ndarray:
        """Candidate label centres [px]: beside a point anchor, and a grid around the anchor."""
        x0, y0, x1, y1 = anchor
        steps_x = np.arange(x0 - radius - width / 2, x1 + radius + width / 2 + 1e-9, SEARCH_STEP_PX)
        steps_y = np.arange(y0 - radius - height / 2, y1 + radius + height / 2 + 1e-9, SEARCH_STEP_PX)
        grid = np.stack(np.meshgrid(steps_x, steps_y), axis=-1).reshape(-1, 2)
        cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
        side = width / 2 + gap_px
        beside = np.asarray(
            [(cx + side, cy), (cx - side, cy), (cx, cy + height / 2 + gap_px), (cx, cy - height / 2 - gap_px),
             (cx, cy)]
        )  # fmt: skip
        return np.vstack((beside, grid))


def _overlaps(boxes: np.ndarray, others: np.ndarray, pad: float) -> np.ndarray:
    """(len(boxes), len(others)): whether each box comes closer than ``pad`` to each other box."""
    return (
        (boxes[:, None, 0] < others[None, :, 2] + pad)
        & (others[None, :, 0] < boxes[:, None, 2] + pad)
        & (boxes[:, None, 1] < others[None, :, 3] + pad)
        & (others[None, :, 1] < boxes[:, None, 3] + pad)
    )


def _covered(boxes: np.ndarray, others: np.ndarray) -> np.ndarray:
    """The area of each box that the other boxes cover (summed over them) [px²]."""
    low = np.maximum(boxes[:, None, :2], others[None, :, :2])
    high = np.minimum(boxes[:, None, 2:], others[None, :, 2:])
    across, up = np.clip(high - low, 0.0, None).transpose(2, 0, 1)
    return np.asarray((across * up).sum(axis=1))


def _inside(points: np.ndarray, boxes: np.ndarray) -> np.ndarray:
    """(len(points), len(boxes)): whether each point lies inside each box."""
    return (
        (boxes[None, :, 0] < points[:, None, 0])
        & (points[:, None, 0] < boxes[None, :, 2])
        & (boxes[None, :, 1] < points[:, None, 1])
        & (points[:, None, 1] < boxes[None, :, 3])
    )


def _nearest_points(anchor: Box, boxes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The nearest points of the anchor and of each box [px], each (len(boxes), 2).

    Along an axis where the two overlap, both points lie in the middle of the overlap, so a box
    touching or covering the anchor is at distance 0.
    """
    lows, highs = np.asarray(anchor[:2]), np.asarray(anchor[2:])
    below, above = boxes[:, 2:] < lows, boxes[:, :2] > highs
    middle = (np.maximum(lows, boxes[:, :2]) + np.minimum(highs, boxes[:, 2:])) / 2
    starts = np.where(below, lows, np.where(above, highs, middle))
    ends = np.where(below, boxes[:, 2:], np.where(above, boxes[:, :2], middle))
    return starts, ends
