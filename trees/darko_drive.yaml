version: 1
description: >
  DARKO in the pybullet world (headless): drive the base through the corridor of the
  paper's flat to the bedroom door and turn to face the room. A first tree that
  moves the simulated robot.
main: main

blackboard:
  bedroom_door: [4.5, 0.0, 1.5708]

world:
  type: darko
  start: [1.0, -1.5, 0.0]

trees:
  main:
    root:
      sequence:
        name: Drive
        memory: true
        children:
          - MoveBase: {name: ToCorridorEnd, target: [4.5, -1.5, 0.0]}
          - MoveBase: {name: ToBedroomDoor, target: "{bedroom_door}", path: [[4.5, -0.8]]}
