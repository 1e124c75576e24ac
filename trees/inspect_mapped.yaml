version: 1
description: >
  Inspect one feature of a carrier the robot found itself: explore the unknown home (LiDAR and
  camera into the map, SemSeg into the carrier list, GetCarrierPCL's fused clouds), then plan
  the feature from the robot's own cloud of the carrier, its box estimated from that cloud and
  the map (GetMappedCarrier), and take the views as trees/inspect.yaml does. Nothing of the
  scene file is read but by the world and SemSeg. Carriers are named as the robot found them
  (fridge_1, shelf_2; `godhs-bt map show` draws them). Defaults: the orange inside the fridge of
  the paper's flat.
  `godhs-bt run trees/inspect_mapped.yaml --set carrier=table_1 --set feature=top --set target=apple`
main: main

blackboard:
  carrier: fridge_1
  feature: inside
  target: orange
  order: both

world:
  type: darko
  scene: flat
  fidelity: kinematic

trees:
  explore:
    description: Explore the unknown home and fuse every carrier's cloud (as trees/explore.yaml does).
    root:
      sequence:
        name: Explore
        memory: true
        children:
          - Explore: {name: Explore}
          - SegmentRooms: {name: SegmentRooms}
          - ListCarriers: {name: ListCarriers}
          - GetCarrierPCL: {name: GetCarrierPCL}

  main:
    root:
      sequence:
        name: Inspect
        memory: true
        children:
          - subtree: {ref: explore, name: ExploreHome}
          - subtree: {ref: feature, name: Feature, params: {carrier: "{carrier}", feature: "{feature}", target: "{target}", order: "{order}"}}

  feature:
    description: >
      The Feature level (paper Sec. III-B): plan one feature of one carrier of the robot's own
      list from its cloud and box, open the door or drawer first for an inside, take the views in
      order and succeed at the first that shows the target.
    params: [carrier, feature, target, order]
    root:
      sequence:
        name: Feature
        memory: true
        children:
          - SetBlackboard: {name: ThisFeature, key: "{/feature}", value: "{feature}"}
          - SetBlackboard: {name: NothingOpened, key: "{/opened_handle}", value: ""}
          # What the metrics count: the carrier once its first feature inspection starts.
          - MarkSearched: {name: SearchingCarrier, level: carrier, carrier: "{carrier}"}
          - GetMappedCarrier: {name: LookUp, carrier: "{carrier}"}
          # Near the carrier on the explored map first: the CH poses' routes are short ones. Where
          # the map has no room before its front, or no way there, the views' own routes go on.
          - selector:
              name: ApproachIfPossible
              memory: true
              children:
                - subtree: {ref: drive, name: ToCarrier, params: {pose: "{/carrier_approach}"}}
                - Success: {name: FromHere}
          # A door or drawer opened for an inside is closed again when its views did not show the
          # target (or its plan failed): left open, it stands where the map shows free floor, and
          # the routes to the next carriers run into it.
          - selector:
              name: InspectThenClose
              memory: true
              children:
                - sequence:
                    name: Inspect
                    memory: true
                    children:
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
                                        - inverter: {child: {CheckBlackboard: {name: IsInside, key: "{/feature}", value: inside}}}
                                        - CheckBlackboard: {name: NoOpening, key: "{/carrier_opening}", value: ""}
                                  - subtree: {ref: plan, name: PlanInView, params: {carrier: "{carrier}", feature: "{feature}", order: "{order}"}}
                            - sequence:
                                name: BehindDoor
                                memory: true
                                children:
                                  - CheckBlackboard: {name: IsInside, key: "{/feature}", value: inside}
                                  - CheckBlackboard: {name: HasOpening, key: "{/carrier_opening}", op: ne, value: ""}
                                  - subtree:
                                      ref: plan
                                      name: PlanClosed
                                      params: {carrier: "{carrier}", feature: "{feature}", order: "{order}", occlusion: false}
                                  # Marked before it opens: a door stopped half open (against a wall or the
                                  # robot) is closed again behind the failed inside, not left across the
                                  # floor the map shows free.
                                  - SetBlackboard: {name: Opened, key: "{/opened_handle}", value: "{/carrier_handle}"}
                                  # From the closed plan's CH poses in turn, until one opens it; failing all,
                                  # FAILURE naming each pose and what stopped the door there.
                                  - subtree: {ref: open_door, name: OpenDoor, params: {carrier: "{carrier}", handle: "{/carrier_handle}", plan: "{/pose_plan}", approach: "{/carrier_approach}"}}
                                  # Open: the closed front no longer hides the inside, and the door stands before it.
                                  - subtree: {ref: plan, name: PlanOpen, params: {carrier: "{carrier}", feature: "{feature}", order: "{order}", opened: true, swept: false}}
                      - ranked:
                          name: Views
                          over: "{/pose_plan.views}"
                          as: view
                          child:
                            sequence:
                              name: View
                              memory: true
                              children:
                                # ... and the region once its first view pose is executed.
                                - MarkSearched: {name: SearchingRegion, level: region, carrier: "{carrier}", feature: "{feature}"}
                                - subtree: {ref: visit, params: {ch: "{view.ch}", joints: "{view.joints}"}}
                                - TargetVisible: {target: "{target}"}
                - sequence:
                    name: CloseBehind
                    memory: true
                    children:
                      - CheckBlackboard: {name: Opened, key: "{/opened_handle}", op: ne, value: ""}
                      # From where the last view left the robot, or else from where it opened it.
                      - selector:
                          name: Close
                          memory: true
                          children:
                            # The arm out of the door's way first: a door closed on the arm
                            # holds it fast, and every later motion touches the carrier.
                            - sequence:
                                name: CloseFromHere
                                memory: true
                                children:
                                  - MoveArm: {name: FoldFirst, target: home}
                                  - CloseCarrier: {name: CloseHere, carrier: "{/opened_handle}"}
                            - sequence:
                                name: CloseFromDoor
                                memory: true
                                children:
                                  - subtree: {ref: drive, name: BackToDoor, params: {pose: "{/door_pose}"}}
                                  - CloseCarrier: {name: CloseAtDoor, carrier: "{/opened_handle}"}
                      - SetBlackboard: {name: Closed, key: "{/opened_handle}", value: ""}
                      - Failure: {name: NotInView}

  plan:
    description: The five planning stages, writing {pose_plan}.
    params: [carrier, feature, order, {occlusion: true}, {swept: true}, {opened: false}]
    root:
      sequence:
        name: Plan
        memory: true
        children:
          - GetMappedCarrier: {carrier: "{carrier}", swept: "{swept}", opened: "{opened}", cloud: "{/carrier_cloud}", floor: "{/floor_map}", handle: "{/carrier_handle}", approach: "{/carrier_approach}", reason: "{/plan_reason}"}
          - PredictFeatureMap: {feature: "{feature}", cloud: "{/carrier_cloud}", floor: "{/floor_map}", feature_map: "{/feature_map}", reason: "{/plan_reason}"}
          - DetermineEEPoses: {occlusion: "{occlusion}", cloud: "{/carrier_cloud}", floor: "{/floor_map}", feature_map: "{/feature_map}", ee_plan: "{/ee_plan}", reason: "{/plan_reason}"}
          - DetermineCHPoses: {cloud: "{/carrier_cloud}", floor: "{/floor_map}", ee_plan: "{/ee_plan}", ch_plan: "{/ch_plan}", reason: "{/plan_reason}"}
          - SortPoses: {order: "{order}", cloud: "{/carrier_cloud}", floor: "{/floor_map}", ee_plan: "{/ee_plan}", ch_plan: "{/ch_plan}", plan: "{/pose_plan}", reason: "{/plan_reason}"}

  open_door:
    description: >
      Open a carrier's door or drawer from the CH poses of its closed plan (its sweep kept free of
      the base), in the order the plan visits them, then from its approach pose, at most `most`:
      the base to one, the door opened from there ({/door_pose} is where it stood); when the door
      does not open (the base in its way after all, out of reach, no way to the pose) from the
      next. Failing all, FAILURE naming each pose and what stopped the door there (an error of
      cause door_not_opened), so that the search goes on to its next feature.
    params: [carrier, handle, plan, {approach: []}, {most: 3}]
    root:
      selector:
        name: OpenFromSomePose
        memory: true
        children:
          - sequence:
              name: Tries
              memory: true
              children:
                - SetBlackboard: {name: NoTriesYet, key: "{door_tries}", value: []}
                - DoorPoses: {most: "{most}", approach: "{approach}", plan: "{plan}", poses: "{door_poses}"}
                - ranked:
                    name: Poses
                    over: "{door_poses}"
                    as: door
                    child:
                      sequence:
                        name: OpenFromPose
                        memory: true
                        children:
                          - SetBlackboard: {name: DoorPose, key: "{/door_pose}", value: "{door.ch}"}
                          - subtree: {ref: drive, name: ToDoor, params: {pose: "{door.ch}"}}
                          - OpenCarrier: {carrier: "{handle}", at: "{door.ch}", tries: "{door_tries}"}
          - OpeningFailed: {carrier: "{carrier}", poses: "{door_poses}", tries: "{door_tries}"}

  visit:
    description: One view of {pose_plan}, as the robot takes it - the base to its CH pose, the arm to its EE pose, a capture.
    params: [ch, joints]
    root:
      sequence:
        name: Visit
        memory: true
        children:
          - subtree: {ref: drive, name: ToCHPose, params: {pose: "{ch}"}}
          - NavigateToEEPose: {joints: "{joints}"}
          - Capture: {with_cloud: false}
          # A carrier the carrier list lacks joins it (with its room and cloud) as it is seen.
          - DetectNewCarriers: {}

  drive:
    description: >
      The base to a CH pose, and when the drive fails where the base stands (no route from
      there, a motion blocked; not a pose with no room for the base) the recoveries in turn, each
      followed by the drive again, as Nav2's RecoveryNode does: the contacts marked on the map
      forgotten, the way the base came retraced (it drove in, so that way was free), a step
      aside. Bounded in tries and simulated time; each step is a recovery event. The search's
      trees (godhs and the baselines) drive to every CH pose through it.
    params: [pose]
    root:
      recovery:
        name: DriveOrRecover
        retries: 3
        seconds: 90
        condition: {CheckBlackboard: {name: StuckHere, key: "{/base_stuck}", value: true}}
        child: {NavigateToCHPose: {name: Drive, pose: "{pose}"}}
        recoveries:
          - ClearContacts: {name: ClearContacts}
          - Retrace: {name: Retrace, distance_m: 1.0}
          - MoveSideways: {name: MoveSideways, distance_m: 0.3}
