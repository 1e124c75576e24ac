version: 1
description: >
  DARKO in the pybullet world (headless), in the paper's flat: from the start in the
  corridor drive the base along it, turn to face the bedroom, drive into the bedroom's
  doorway, point the wrist camera at the floor ahead, take a LiDAR scan and a camera image,
  and fold the arm back home. A first tree that moves the simulated robot and reads its
  sensors.
main: main

blackboard:
  bedroom_door: [4.5, 0.0, 1.5708]
  # The camera on the hand looks down and ahead of the base.
  look_ahead: [0.0, -0.3, 0.0, -1.9, 0.0, 1.6, 0.785]

world:
  type: darko
  scene: flat   # its start is in the corridor, at [3, -1.5, 0]

trees:
  main:
    root:
      sequence:
        name: Tour
        memory: true
        children:
          - MoveBase: {name: AlongCorridor, target: [4.5, -1.5, 0.0]}
          # Turned in the corridor, which is 3 m wide: the doorway is 1 m, the base 0.67 m x 0.76 m.
          - MoveBase: {name: FaceBedroom, target: [4.5, -1.5, 1.5708]}
          - MoveBase: {name: ToBedroomDoor, target: "{bedroom_door}"}
          - MoveArm: {name: LookAhead, target: "{look_ahead}"}
          - Scan: {name: Scan}
          - Capture: {name: Capture, stride: 4}
          - MoveArm: {name: Home, target: home}
