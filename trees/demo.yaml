version: 1
description: >
  A first look at godhs-bt, with the fake world: a robot searches the rooms of a
  small flat for an orange, in the order a ranking gives. In the living room it
  sees a fruit bowl, which points to the kitchen; the ranking changes on the
  blackboard and the ranked expansion reorders the rooms not yet searched, so the
  kitchen comes next instead of last.
main: main

blackboard:
  target: orange
  rooms: [living_room, bedroom, bathroom, kitchen]

world:
  type: fake
  tick_period_s: 0.1
  speed_mps: 1.0
  start: hall
  places:
    hall:        {xy: [0, 0]}
    living_room: {xy: [-3, 3], objects: [sofa, fruit_bowl, tv]}
    bedroom:     {xy: [6, 3], objects: [bed, wardrobe]}
    bathroom:    {xy: [4, -3], objects: [sink, bathtub]}
    kitchen:     {xy: [-3, -3], items: [orange], objects: [fridge, counter]}

trees:
  main:
    root:
      sequence:
        name: ObjectSearch
        memory: true
        children:
          - Log: {message: searching the rooms in ranked order}
          - ranked:
              name: Rooms
              over: "{rooms}"
              as: room
              preempt: false
              reason: "{ranking_reason}"
              child:
                subtree:
                  ref: search_room
                  name: Room
                  params: {room: "{room}", target: "{target}", ranking: "{rooms}"}

  search_room:
    description: Walk to a room, look around, re-rank on what was seen, then search it.
    params: [room, target, ranking, {duration_s: 2.0}]
    root:
      sequence:
        name: SearchRoom
        memory: true
        children:
          - GoToPlace: {place: "{room}"}
          - ObservePlace: {seen: "{seen}"}
          - PromoteHinted:
              ranking: "{ranking}"
              seen: "{seen}"
              why: "{/ranking_reason}"
              hints: {fruit_bowl: kitchen, towel: bathroom, pillow: bedroom}
          - SearchPlace: {place: "{room}", target: "{target}", duration_s: "{duration_s}"}
