version: 1
description: >
  The strongest geometric baseline, without semantics: explore as GODHS does, then always search
  the nearest carrier not yet searched, by the length of the base's path from where it stands
  (rooms play no part), every feature its model has in the catalogue's order, until the target
  is in view.
  `godhs-bt run nearest --scene flat --target orange`
main: main

blackboard:
  target: orange
  order: both
  searched_carriers: []

world:
  type: darko
  scene: flat
  fidelity: kinematic

trees:
  main:
    root:
      sequence:
        name: NearestSearch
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
      sequence:
        name: Nearest
        memory: true
        children:
          - Order: {name: Nearest, by: nearest, ranking: "{/carrier_ranking}"}
          - ranked:
              name: Carriers
              over: "{/carrier_ranking}"
              as: carrier
              child:
                selector:
                  name: CarrierThenNearest
                  memory: true
                  children:
                    - subtree: {ref: "coverage.yaml#carrier", name: Carrier, params: {carrier: "{carrier}", target: "{/target}", order: "{/order}", feature_order: given, seed: 0}}
                    # Not there: from where the robot now stands, the nearest of those left.
                    - sequence:
                        name: NextNearest
                        memory: true
                        children:
                          - AppendBlackboard: {key: "{/searched_carriers}", value: "{carrier}"}
                          - Order: {name: Nearest, by: nearest, exclude: "{/searched_carriers}", ranking: "{/carrier_ranking}"}
                          - Failure: {name: NotFound}
