"""What the search's levels rank and walk, from what the robot mapped (Algorithm 1, lines 9-17).

GODHS asks the language model to rank rooms, carriers and features by their names. The robot's
map names rooms by segmentation label (``room_3``) and carriers by class and instance
(``fridge_1``); these behaviours turn that into the lists the ranked expansions of
trees/godhs.yaml walk, log what the search starts, and watch for carriers seen on the way:

* :mod:`.rooms`: NameRooms (each room named by its inferred type and a number, ``kitchen_1``)
  and RoomCarriers (the carriers of one named room);
* :mod:`.carriers`: CarrierFeatures (one carrier's class and its model's features) and
  MarkSearched (the ``search`` events the metrics count);
* :mod:`.order`: Order, the baselines' rankings without a language model;
* :mod:`.new_carriers`: DetectNewCarriers and WatchRoomCarriers, the re-ranking on carriers the
  exploration missed.
"""

from __future__ import annotations

from .rooms import RoomEntry, named_room_carriers

__all__ = ["RoomEntry", "named_room_carriers"]
