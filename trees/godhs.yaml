version: 1
description: >
  GODHS (the paper's Algorithm 1): explore the unknown home, type its rooms and list its
  carriers; ask the language model in which order to search the rooms; in each room, which of
  its carriers could hold the target and in which order; on each carrier, which of its features;
  then plan and take the views of each feature until the target is in view. Every ranking is the
  model's (the offline prior by default, `--llm ollama:qwen2.5:7b` for a real one), every carrier,
  cloud and room the robot's own. Defaults: the orange in the paper's flat.
  `godhs-bt run godhs --scene flat --target orange`
main: main

blackboard:
  target: orange
  order: both
  # What revises the rankings (paper Sec. III-C): after a room or a carrier searched without
  # finding the target, the model ranks those left again, told what was searched.
  rerank_after_room: true
  rerank_after_carrier: true
  # ... and when a capture of the search shows a carrier of the room being searched that the
  # carrier list lacked: the model classifies and ranks the room's carriers again with it.
  rerank_on_new_carriers: true
  # ... and when every room is searched in vain, the carriers its classification left out.
  search_left_out: true
  second_pass: false
  searched_rooms: []
  searched_carriers: []
  tried_carriers: []
  rooms_reason: ""
  carriers_reason: ""
  new_carriers_reason: ""

world:
  type: darko
  scene: flat
  fidelity: kinematic

trees:
  main:
    root:
      sequence:
        name: ObjectSearch
        memory: true
        children:
          - subtree: {ref: explore, name: ExploreHome}
          - subtree: {ref: search, name: Search}

  search:
    description: >
      Algorithm 1 from line 9, in a home explored: the model ranks the rooms, then each room is
      searched in that order. When every room is searched and the target not found, the carriers
      the model's classification left out are searched too, room by room in the model's order:
      the classification saves time, it does not make a target unfindable (a bottle kept in a
      kitchen cabinet). `godhs-bt bench search` starts here from a home explored once.
    root:
      selector:
        name: Search
        memory: true
        children:
          - subtree: {ref: rooms, name: RankedSearch}
          - sequence:
              name: LeftOut
              memory: true
              children:
                - CheckBlackboard: {name: SearchLeftOut, key: "{/search_left_out}", value: true}
                - SetBlackboard: {name: SecondPass, key: "{/second_pass}", value: true}
                - SetBlackboard: {key: "{/searched_rooms}", value: []}
                - SetBlackboard: {key: "{/rooms_reason}", value: "every room searched: now the carriers the model left out"}
                - subtree: {ref: rooms, name: LeftOutSearch}

  rooms:
    description: The model ranks the rooms, then each room is searched in that order, ranked again after each.
    root:
      sequence:
        name: Rooms
        memory: true
        children:
          - SortRooms: {name: SortRooms, target: "{/target}", candidates: "{/room_names}", room_objects: "{/named_room_objects}", ranking: "{/room_ranking}"}
          - ranked:
              name: Rooms
              over: "{/room_ranking}"
              as: room
              reason: "{/rooms_reason}"
              child:
                selector:
                  name: RoomOrReRank
                  memory: true
                  children:
                    - subtree: {ref: room, name: Room, params: {room: "{room}", target: "{/target}", order: "{/order}"}}
                    # Searched without success: the model ranks the rooms left, told what was searched.
                    - sequence:
                        name: ReRankRooms
                        memory: true
                        children:
                          - CheckBlackboard: {name: AfterRoom, key: "{/rerank_after_room}", value: true}
                          - AppendBlackboard: {key: "{/searched_rooms}", value: "{room}"}
                          - SetBlackboard: {key: "{/rooms_reason}", value: "a room searched without finding the target"}
                          - SortRooms: {target: "{/target}", candidates: "{/room_names}", room_objects: "{/named_room_objects}", searched: "{/searched_rooms}", ranking: "{/room_ranking}"}
                          - Failure: {name: RoomNotFound}

  explore:
    description: >
      Algorithm 1, lines 2-8 and 11-12: explore the unknown home, cut the map into rooms and
      type them, list the carriers and fuse their clouds; then name the rooms by their types.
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
          - NameRooms: {name: NameRooms}

  room:
    description: The Room level - keep the carriers that could hold the target, rank them, search each.
    params: [room, target, order]
    root:
      sequence:
        name: Room
        memory: true
        children:
          - RoomCarriers: {room: "{room}", index: "{/room_index}", carriers: "{/carrier_map}", ids: "{/room_carriers}", room_type: "{/room_type}", goal: "{/room_goal}"}
          # No separate drive into the room: each carrier's approach pose is driven to with the
          # folded arm's reach in mind, which a drive to the room's centre is not (it can put the
          # arm against the furniture in the middle, a kitchen table).
          # The model keeps the carriers that could hold the target; in the pass over what it
          # left out, the room's carriers not tried yet are the candidates instead.
          - selector:
              name: Candidates
              memory: true
              children:
                - sequence:
                    name: NotTriedYet
                    memory: true
                    children:
                      - CheckBlackboard: {name: IsSecondPass, key: "{/second_pass}", value: true}
                      - CheckBlackboard: {name: HasCarriers, key: "{/room_carriers}", op: ne, value: []}
                      - Order: {by: given, items: "{/room_carriers}", exclude: "{/tried_carriers}", ranking: "{/room_candidates}"}
                      - CheckBlackboard: {name: AnyLeft, key: "{/room_candidates}", op: ne, value: []}
                - sequence:
                    name: FirstPass
                    memory: true
                    children:
                      - CheckBlackboard: {name: IsFirstPass, key: "{/second_pass}", value: false}
                      - ClassifyCarrier: {target: "{target}", candidates: "{/room_carriers}", room: "{/room_type}", carriers: "{/room_candidates}"}
          - SortCarriers: {target: "{target}", candidates: "{/room_candidates}", room: "{/room_type}", ranking: "{/carrier_ranking}"}
          # The room's ranked carriers, and beside them a watch for carriers of the room that the
          # search's captures show and the list lacked (DetectNewCarriers in the views): ranked
          # again with them, so the expansion adds them and reorders those not started.
          - parallel:
              name: SearchRoom
              policy: success_on_selected
              selected: [Carriers]
              children:
                - ranked:
                    name: Carriers
                    over: "{/carrier_ranking}"
                    as: carrier
                    reason: "{/carriers_reason}"
                    child:
                      selector:
                        name: CarrierOrReRank
                        memory: true
                        children:
                          - subtree: {ref: carrier, name: Carrier, params: {carrier: "{carrier}", target: "{target}", order: "{order}"}}
                          - sequence:
                              name: ReRankCarriers
                              memory: true
                              children:
                                - AppendBlackboard: {name: Tried, key: "{/tried_carriers}", value: "{carrier}"}
                                - CheckBlackboard: {name: AfterCarrier, key: "{/rerank_after_carrier}", value: true}
                                - AppendBlackboard: {key: "{/searched_carriers}", value: "{carrier}"}
                                - SortCarriers: {target: "{target}", candidates: "{/room_candidates}", room: "{/room_type}", searched: "{/searched_carriers}", ranking: "{/carrier_ranking}"}
                                # The reason in the tick the ranking changes: the watch beside
                                # may have set its own meanwhile.
                                - SetBlackboard: {key: "{/carriers_reason}", value: "a carrier searched without finding the target"}
                                - Failure: {name: CarrierNotFound}
                - selector:
                    name: OnNewCarriers
                    memory: true
                    children:
                      - sequence:
                          name: WatchNewCarriers
                          memory: true
                          children:
                            - CheckBlackboard: {name: RerankOnNew, key: "{/rerank_on_new_carriers}", value: true}
                            - repeat:
                                times: forever
                                child:
                                  # A model that fails to answer leaves the ranking as it was.
                                  failure_is_success:
                                    child:
                                      sequence:
                                        name: ReRankNewCarriers
                                        memory: true
                                        children:
                                          - WatchRoomCarriers: {room: "{room}"}
                                          - ClassifyCarrier: {target: "{target}", candidates: "{/room_carriers}", room: "{/room_type}", carriers: "{/room_candidates}"}
                                          - SortCarriers: {target: "{target}", candidates: "{/room_candidates}", room: "{/room_type}", searched: "{/searched_carriers}", ranking: "{/carrier_ranking}"}
                                          - SetBlackboard: {key: "{/carriers_reason}", value: "{/new_carriers_reason}"}
                      - Running: {name: NotWatching}

  carrier:
    description: The Carrier level - ask which of the carrier's features to search and in which order, search each.
    params: [carrier, target, order]
    root:
      sequence:
        name: Carrier
        memory: true
        children:
          - CarrierFeatures: {carrier: "{carrier}", carriers: "{/carrier_map}", label: "{/carrier_label}", features: "{/carrier_features}"}
          - ReasonFeatures: {target: "{target}", carrier: "{/carrier_label}", candidates: "{/carrier_features}", room: "{/room_type}", features: "{/feature_ranking}"}
          - ranked:
              name: Features
              over: "{/feature_ranking}"
              as: feature
              child:
                subtree: {ref: "inspect_mapped.yaml#feature", name: Feature, params: {carrier: "{carrier}", feature: "{feature}", target: "{target}", order: "{order}"}}
