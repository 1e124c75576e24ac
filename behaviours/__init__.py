"""The GODHS behaviours (leaves of the search tree), imported as ``godhs_bt.behaviours``.

Every behaviour type defined or re-exported here is registered in the default
registry under its ``type_id``.
"""

from .base import MoveBase

__all__ = ["MoveBase"]
