"""The GODHS behaviours (leaves of the search tree), imported as ``godhs_bt.behaviours``.

Every behaviour type defined or re-exported here is registered in the default
registry under its ``type_id``.
"""

from .arm import MoveArm
from .base import MoveBase
from .carriers import CloseCarrier, OpenCarrier
from .reasoning import ClassifyCarrier, InferRoom, ReasonFeatures, SortCarriers, SortRooms
from .sensors import Capture, Scan

__all__ = [
    "Capture",
    "ClassifyCarrier",
    "CloseCarrier",
    "InferRoom",
    "MoveArm",
    "MoveBase",
    "OpenCarrier",
    "ReasonFeatures",
    "Scan",
    "SortCarriers",
    "SortRooms",
]
