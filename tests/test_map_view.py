"""The top-down picture of an episode: the search's own path is drawn apart from the exploration's."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from godhs_bt.map_view import SEARCH_PATH_COLOUR, draw
from godhs_bt.mapping.grid import OccupancyGrid


def picture(tmp_path: Path, events: list[dict[str, Any]], name: str) -> np.ndarray:
    import matplotlib.colors
    import matplotlib.image

    log = tmp_path / f"{name}.jsonl"
    log.write_text("".join(json.dumps(e) + "\n" for e in events), encoding="utf-8")
    pixels = matplotlib.image.imread(draw(log, tmp_path / f"{name}.png"))[:, :, :3]
    colour = np.array(matplotlib.colors.to_rgb(SEARCH_PATH_COLOUR))
    return np.all(np.abs(pixels - colour) < 0.05, axis=2)


def test_the_search_s_path_is_drawn_in_its_own_colour(tmp_path: Path) -> None:
    grid = OccupancyGrid(bounds_m=((0.0, 6.0), (-3.0, 0.0)))
    explored = [
        {"event": "path", "tick": 10, "base": [[1, 0.5, -1.5, 0.0], [10, 3.0, -1.5, 0.0]], "ee": []},
        {"event": "map", "tick": 10, "grid": grid.to_record(), "trajectory": [[0.5, -1.5], [3.0, -1.5]]},
    ]
    searched = [{"event": "path", "tick": 40, "base": [[40, 3.0, -0.5, 0.0], [60, 5.5, -0.5, 0.0]], "ee": []}]
    assert not picture(tmp_path, explored, "explored").any()
    drawn = picture(tmp_path, explored + searched, "searched")
    # A line of the search's colour, from where the exploration ended to its end: many pixels wide.
    assert drawn.sum() > 100 and np.ptp(np.nonzero(drawn)[1]) > 100
