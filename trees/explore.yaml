version: 1
description: >
  GODHS's exploration phase (Algorithm 1, lines 2-8, 11-12) in the paper's flat: from the start
  in the corridor, explore the unknown home to its last reachable frontier (LiDAR into the
  occupancy grid and the scene map M_S, the wrist camera turned round at each new place, SemSeg
  into the carrier list), cut the map into rooms, infer each room's type from what was seen in
  it, list the carriers with their rooms, and fuse each carrier's point cloud M_C and footprint M_C*
  (GetCarrierPCL; views around a carrier seen too little). Run it in another bundled home with
  `godhs-bt run explore --scene family_house`.
main: main

world:
  type: darko
  scene: flat
  fidelity: kinematic

trees:
  main:
    root:
      sequence:
        name: ExploreHome
        memory: true
        children:
          - Explore: {name: Explore}
          - SegmentRooms: {name: SegmentRooms}
          - InferRoomTypes: {name: InferRoomTypes}
          - ListCarriers: {name: ListCarriers}
          - GetCarrierPCL: {name: GetCarrierPCL}
