version: 1
description: >
  Inspect one feature of one carrier (the Feature level of GODHS, paper Sec. III-B): the
  carrier's cloud, its feature map, EE poses that see it, CH poses that reach them (IK for each
  pair), their order, then for each view in turn drive the base to its CH pose, move the arm to
  its EE pose, capture and look for the target. For `inside` behind a door or drawer the robot
  first drives to the first CH pose of a plan made without sight lines and opens it (from the
  next CH poses when it does not open, at most three), then plans again with it open; a shelf's
  inside, a top, a bottom or sides are planned once. Succeeds when an
  item of the target's type is in view; fails, with the reason in {plan_reason}, when the
  feature cannot be planned or no view shows the target. Defaults: the orange inside the
  fridge of the paper's flat.
  `godhs-bt run trees/inspect.yaml --set carrier=kitchen_table --set feature=top --set target=apple`
main: main

blackboard:
  carrier: fridge
  feature: inside
  target: orange
  order: both

world:
  type: darko
  scene: flat
  fidelity: kinematic

trees:
  plan:
    description: The five planning stages, writing {pose_plan}.
    params: [carrier, feature, order, {occlusion: true}, {swept: true}]
    root:
      sequence:
        name: Plan
        memory: true
        children:
          - GetCarrierCloud: {carrier: "{carrier}", swept: "{swept}", cloud: "{/carrier_cloud}", floor: "{/floor_map}", reason: "{/plan_reason}"}
          - PredictFeatureMap: {feature: "{feature}", cloud: "{/carrier_cloud}", floor: "{/floor_map}", feature_map: "{/feature_map}", reason: "{/plan_reason}"}
          - DetermineEEPoses: {occlusion: "{occlusion}", cloud: "{/carrier_cloud}", floor: "{/floor_map}", feature_map: "{/feature_map}", ee_plan: "{/ee_plan}", reason: "{/plan_reason}"}
          - DetermineCHPoses: {cloud: "{/carrier_cloud}", floor: "{/floor_map}", ee_plan: "{/ee_plan}", ch_plan: "{/ch_plan}", reason: "{/plan_reason}"}
          - SortPoses: {order: "{order}", cloud: "{/carrier_cloud}", floor: "{/floor_map}", ee_plan: "{/ee_plan}", ch_plan: "{/ch_plan}", plan: "{/pose_plan}", reason: "{/plan_reason}"}

  main:
    root:
      sequence:
        name: Inspect
        memory: true
        children:
          - GetCarrierCloud: {name: LookUp, carrier: "{carrier}"}
          # Three ways to plan, each behind its own guard, so that a plan failing in one does not
          # fall through to another: one plan with sight lines; for an inside behind a door or
          # drawer (closed, its inside is hidden) a plan of where to stand, the door opened
          # from there, and a plan with it open.
          - selector:
              name: PlanFeature
              memory: true
              children:
                - sequence:
                    name: InView
                    memory: true
                    children:
                      - selector:
                          name: NotBehindDoor
                          memory: true
                          children:
                            - inverter: {child: {CheckBlackboard: {name: IsInside, key: "{feature}", value: inside}}}
                            - CheckBlackboard: {name: NoOpening, key: "{carrier_opening}", value: ""}
                      - subtree: {ref: plan, name: PlanInView, params: {carrier: "{carrier}", feature: "{feature}", order: "{order}"}}
                - sequence:
                    name: BehindDoor
                    memory: true
                    children:
                      - CheckBlackboard: {name: IsInside, key: "{feature}", value: inside}
                      - CheckBlackboard: {name: HasOpening, key: "{carrier_opening}", op: ne, value: ""}
                      - subtree:
                          ref: plan
                          name: PlanClosed
                          params: {carrier: "{carrier}", feature: "{feature}", order: "{order}", occlusion: false}
                      # From the closed plan's CH poses in turn, until one opens it; failing all,
                      # FAILURE naming each pose and what stopped the door there.
                      - subtree: {ref: "inspect_mapped.yaml#open_door", name: OpenDoor, params: {carrier: "{carrier}", handle: "{carrier}", plan: "{pose_plan}"}}
                      # Open, the door stands where it is: the robot may stand in its sweep, before the opening.
                      - subtree: {ref: plan, name: PlanOpen, params: {carrier: "{carrier}", feature: "{feature}", order: "{order}", swept: false}}
          - ranked:
              name: Views
              over: "{pose_plan.views}"
              as: view
              child:
                sequence:
                  name: View
                  memory: true
                  children:
                    - subtree: {ref: visit, params: {ch: "{view.ch}", joints: "{view.joints}"}}
                    - TargetVisible: {target: "{target}"}

  visit:
    description: One view of {pose_plan}, as the robot takes it - the base to its CH pose, the arm to its EE pose, a capture.
    params: [ch, joints]
    root:
      sequence:
        name: Visit
        memory: true
        children:
          - NavigateToCHPose: {pose: "{ch}"}
          - NavigateToEEPose: {joints: "{joints}"}
          - Capture: {with_cloud: false}

  tour:
    description: >
      Every view of {pose_plan} in its order, looking for nothing (a view that fails is passed
      by, as in main); what `godhs-bt bench planner` executes for each order. It ends in
      FAILURE once all views have been taken.
    root:
      ranked:
        name: Tour
        over: "{pose_plan.views}"
        as: view
        child:
          success_is_failure:
            child: {subtree: {ref: visit, params: {ch: "{view.ch}", joints: "{view.joints}"}}}
