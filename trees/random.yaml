version: 1
description: >
  The paper's random search: explore as GODHS does, then rooms, carriers and features each in a
  random order drawn from the episode's seed (`--set seed=N`), until the target is in view. The
  levels are trees/coverage.yaml's.
  `godhs-bt run random --scene flat --target orange --set seed=3`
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
        name: RandomSearch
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
        ref: "coverage.yaml#levels"
        name: Search
        params: {target: "{/target}", order: "{/order}", room_order: random, carrier_order: random, feature_order: random, seed: "{/seed}"}
