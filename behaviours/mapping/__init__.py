"""The exploration phase of GODHS as behaviours (Algorithm 1, lines 2-8, 11-12).

GODHS explores an unknown home until the scene map is complete: go to a frontier, turn LiDAR scans
into a room map M_R, merge it into the scene map (M_S <- M_S ∪ (M_R \\ M_S)), detect objects
with SemSeg, then cut the map into rooms R and infer each room's type. The algorithms and the
state machines are the libraries' (:mod:`godhs_bt.mapping`, :mod:`godhs_bt.navigation`); these
behaviours are the adapters that start that work, step it once per tick, put maps, carriers and
rooms on the blackboard and report:

* :mod:`.maps`: UpdateMap, a scan (and a capture's depth points) into the grid and M_S;
* :mod:`.carriers`: DetectCarriers (SemSeg into the carrier list and the item sightings) and
  ListCarriers (the carrier list as plain data);
* :mod:`.rooms`: SegmentRooms (the grid cut into rooms) and InferRoomTypes (one ``infer_room``
  query per room);
* :mod:`.navigate`: NavigateTo, a goal driven to on the grid;
* :mod:`.explore`: Explore, the nearest-frontier exploration
  (:class:`~godhs_bt.mapping.exploration.Exploration`);
* :mod:`.carrier_clouds`: GetCarrierPCL, each carrier's cloud M_C and footprint M_C*
  (:class:`~godhs_bt.mapping.carrier_clouds.CarrierClouds`);
* :mod:`.common`: the parameters and keys they share.

The heavy libraries (numpy, scipy, scikit-image, open3d) are imported when a behaviour first
runs: the registry and the CLI import these modules to list and check the types. What
``godhs-bt map show`` draws is logged as ``map`` events, each once, when it is final: Explore's
grid, path and carriers when it ends, SegmentRooms' rooms, InferRoomTypes' types, ListCarriers'
carriers.
"""
