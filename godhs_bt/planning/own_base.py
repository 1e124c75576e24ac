"""What the robot's own base hides of a view: the pairs of CH and EE poses whose camera looks through it.

DetermineEEPoses scores a camera pose against the carrier alone, and the reach test of
DetermineCHPoses asks only whether the arm gets the camera there. A camera held low beside the
base (the lower boards of a shelf, the floor beside a bed) may then look across the base's own
body: in a generated home the one view of a shelf's bottom board had the base standing between
the camera and the book on it, a third of the image DARKO's chassis, and the search went on to
the next room with the book unseen. The CH stage therefore refuses a pair whose base hides more
than a share of what the EE pose was chosen to see (:data:`BASE_HIDES_MAX`) when another CH pose
reaching it hides less (:class:`~godhs_bt.planning.chassis_plan.CHPlanner`): the greedy choice
and IK take those instead. Where every one hides as much (the floor beside a bed in a narrow
gap, seen from over the base that stands in it), the least hiding are kept: refusing them all
would lose the whole view for the part hidden.

The base is its collision box in the base frame (``base_link``'s shapes in the URDF, as
:class:`~godhs_bt.planning.chassis.ArmReach` keeps it), and a point is hidden when the segment from
the camera to it crosses the box (the slab test); the points under the base, on the floor it
stands on, are left out of the share. The arm's own links are not tested: IK places them, and
their shapes differ per solution.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from godhs_bt.planning.chassis import CHPose
from godhs_bt.planning.viewpoints import EEPose

# A CH pose whose base hides more than this share of the points an EE pose sees does not take
# that pose where another hides less: the points it hides are seen by no other pose of the plan,
# which chose this one for them.
BASE_HIDES_MAX = 0.1
# At most this many of a pose's points are tested, spread evenly over them: the share, not
# each point, decides.
SIGHT_SAMPLES = 64


def hidden_shares(
    ch_poses: Sequence[CHPose],
    ee_poses: Sequence[EEPose],
    sights: Sequence[np.ndarray],
    box: tuple[Sequence[float], Sequence[float]],
    pairs: np.ndarray | None = None,
) -> np.ndarray:
    """The share of each EE pose's ``sights`` (N x 3 world points each) that the base's ``box``
    (lower and upper corner in the base frame [m]) hides with the base at each CH pose.

    Args:
        ch_poses: where the base stands, C of them.
        ee_poses: the camera poses, E of them.
        sights: per EE pose, the points it is to see [m]; an empty one hides nothing.
        box: the base's box in its own frame [m].
        pairs: C x E bool, the pairs to test (the others get 0); None: all.

    Returns:
        C x E shares in [0, 1].
    """
    low, high = (np.asarray(corner, dtype=float) for corner in box)
    shares = np.zeros((len(ch_poses), len(ee_poses)))
    if not len(ch_poses) or not len(ee_poses):
        return shares
    table = np.array([pose.as_tuple() for pose in ch_poses], dtype=float)
    cos, sin = np.cos(table[:, 2]), np.sin(table[:, 2])
    for e, (pose, sight) in enumerate(zip(ee_poses, sights, strict=True)):
        rows = np.arange(len(ch_poses)) if pairs is None else np.flatnonzero(pairs[:, e])
        sight = np.asarray(sight, dtype=float).reshape(-1, 3)
        if not len(rows) or not len(sight):
            continue
        if len(sight) > SIGHT_SAMPLES:
            sight = sight[np.linspace(0, len(sight) - 1, SIGHT_SAMPLES).round().astype(int)]
        # Camera and points in each base frame (rows x ...): rotate by -theta about z.
        camera = _in_base(pose.position[None, None, :], table[rows], cos[rows], sin[rows])[:, 0]
        points = _in_base(sight[None], table[rows], cos[rows], sin[rows])
        # The floor the base stands on is hidden from every view of this CH pose alike: it is the
        # pose's cost, not the view's, and refusing the pair would not show it.
        beyond = ~np.all((points[..., :2] >= low[:2]) & (points[..., :2] <= high[:2]), axis=-1)
        hidden = _crosses(camera[:, None, :], points, low, high) & beyond
        shares[rows, e] = hidden.sum(axis=1) / np.maximum(beyond.sum(axis=1), 1)
    return shares


def _in_base(points: np.ndarray, poses: np.ndarray, cos: np.ndarray, sin: np.ndarray) -> np.ndarray:
    """World points (1 x N x 3, or R x N x 3) in the frames of R base poses (x, y, theta): R x N x 3."""
    dx = points[..., 0] - poses[:, 0, None]
    dy = points[..., 1] - poses[:, 1, None]
    x = cos[:, None] * dx + sin[:, None] * dy
    y = -sin[:, None] * dx + cos[:, None] * dy
    z = np.broadcast_to(points[..., 2], x.shape)
    return np.stack([x, y, z], axis=-1)


def _crosses(start: np.ndarray, end: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """Whether each segment from ``start`` to ``end`` (broadcast, ... x 3) meets the box [low, high]."""
    direction = end - start
    with np.errstate(divide="ignore", invalid="ignore"):
        t0 = (low - start) / direction
        t1 = (high - start) / direction
    # A segment parallel to a slab is within it throughout, or never.
    within = (start >= low) & (start <= high)
    near = np.where(direction == 0, np.where(within, -np.inf, np.inf), np.minimum(t0, t1))
    far = np.where(direction == 0, np.where(within, np.inf, -np.inf), np.maximum(t0, t1))
    enter = np.maximum(near.max(axis=-1), 0.0)
    leave = np.minimum(far.min(axis=-1), 1.0)
    return np.asarray(enter <= leave)


__all__ = ["BASE_HIDES_MAX", "SIGHT_SAMPLES", "hidden_shares"]
