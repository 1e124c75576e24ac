version: 1
description: >
  The paper's full coverage search, the baseline without semantics: explore as GODHS does, then
  search the rooms in the order they were explored, in each room its carriers in a spatial sweep
  (by bearing round the room's centre) and on each carrier every feature its model has, in the
  catalogue's order, until the target is in view. The same behaviours as trees/godhs.yaml, no
  language model in the search (the rooms' types are still inferred). trees/random.yaml runs the
  same levels in a seeded random order.
  `godhs-bt run coverage --scene flat --target orange`
main: main

blackboard:
  target: orange
  order: both
  seed: 0

world:
  type: darko
  scene: flat
  fidelity: kinematic

trees:
  main:
    root:
      sequence:
        name: CoverageSearch
        memory: true
        children:
          - subtree: {ref: explore, name: ExploreHome}
          - subtree: {ref: search, name: Search}

  explore:
    description: GODHS's exploration (trees/godhs.yaml), so that every strategy searches the same map.
    root:
      subtree: {ref: "godhs.yaml#explore", name: ExploreHome}

  search:
    description: The search in a home explored; `godhs-bt bench search` starts here.
    root:
      subtree:
        ref: levels
        name: Search
        params: {target: "{/target}", order: "{/order}", room_order: exploration, carrier_order: sweep, feature_order: given, seed: "{/seed}"}

  levels:
    description: Rooms, carriers and features in the orders given (Order's orders), each level a ranked expansion.
    params: [target, order, room_order, carrier_order, feature_order, seed]
    root:
      sequence:
        name: Levels
        memory: true
        children:
          - Order: {name: OrderRooms, items: "{/room_names}", by: "{room_order}", seed: "{seed}", ranking: "{/room_ranking}"}
          - ranked:
              name: Rooms
              over: "{/room_ranking}"
              as: room
              child:
                subtree: {ref: room, name: Room, params: {room: "{room}", target: "{target}", order: "{order}", carrier_order: "{carrier_order}", feature_order: "{feature_order}", seed: "{seed}"}}

  room:
    description: One room - order its carriers, search each.
    params: [room, target, order, carrier_order, feature_order, seed]
    root:
      sequence:
        name: Room
        memory: true
        children:
          - RoomCarriers: {room: "{room}", ids: "{/room_carriers}", room_type: "{/room_type}", goal: "{/room_goal}"}
          # No separate drive into the room: each carrier's approach pose is driven to with the
          # folded arm's reach in mind, which a drive to the room's centre is not (it can put the
          # arm against the furniture in the middle, a kitchen table).
          - Order: {name: OrderCarriers, items: "{/room_carriers}", by: "{carrier_order}", seed: "{seed}", around: "{/room_goal}", ranking: "{/carrier_ranking}"}
          - ranked:
              name: Carriers
              over: "{/carrier_ranking}"
              as: carrier
              child:
                subtree: {ref: carrier, name: Carrier, params: {carrier: "{carrier}", target: "{target}", order: "{order}", feature_order: "{feature_order}", seed: "{seed}"}}

  carrier:
    description: One carrier - every feature its model has, in the order given.
    params: [carrier, target, order, feature_order, seed]
    root:
      sequence:
        name: Carrier
        memory: true
        children:
          - CarrierFeatures: {carrier: "{carrier}", label: "{/carrier_label}", features: "{/carrier_features}"}
          - Order: {name: OrderFeatures, items: "{/carrier_features}", by: "{feature_order}", seed: "{seed}", ranking: "{/feature_ranking}"}
          - ranked:
              name: Features
              over: "{/feature_ranking}"
              as: feature
              child:
                subtree: {ref: "inspect_mapped.yaml#feature", name: Feature, params: {carrier: "{carrier}", feature: "{feature}", target: "{target}", order: "{order}"}}
