version: 1
description: >
  DARKO in the pybullet world (headless): drive the base through the corridor of the
  paper's flat to the bedroom door, turn to face the room, point the wrist camera at the
  floor ahead, take a LiDAR scan and a camera image, and fold the arm back home. A first
  tree that moves the simulated robot and reads its sensors.
main: main

blackboard:
  bedroom_door: [4.5, 0.0, 1.5708]
  # The camera on the hand looks down and ahead of the base.
  look_ahead: [0.0, -0.3, 0.0, -1.9, 0.0, 1.6, 0.785]

world:
  type: darko
  start: [1.0, -1.5, 0.0]

trees:
  main:
    root:
      sequence:
        name: Tour
        memory: true
        children:
          - MoveBase: {name: ToCorridorEnd, target: [4.5, -1.5, 0.0]}
          - MoveBase: {name: ToBedroomDoor, target: "{bedroom_door}", path: [[4.5, -0.8]]}
          - MoveArm: {name: LookAhead, target: "{look_ahead}"}
          - Scan: {name: Scan}
          - Capture: {name: Capture, stride: 4}
          - MoveArm: {name: Home, target: home}
