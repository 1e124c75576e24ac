version: 1
name: studio
description: >-
  A three-room studio: one main room to live and sleep in, a small kitchen through an open doorway
  and a bathroom behind a door. Few carriers, so a search is short; the items are where a single
  occupant keeps them, a few left lying about.
start: [3.5, 3.5, 0]
rooms:
  - {id: main, type: living_room, x: [0, 6], y: [0, 5]}
  - {id: kitchen, type: kitchen, x: [0, 3], y: [5, 8]}
  - {id: bath, type: bathroom, x: [3, 6], y: [5, 8]}
doors:
  - {rooms: [main, kitchen], at: [1.5, 5], width_m: 2, open: true}
  - {rooms: [main, bath], at: [4.5, 5], width_m: 1, open: false}
carriers:
  # main
  - {id: bed, model: bed, room: main, pose: [4.95, 1, 3.1416], size_m: [2, 1.6, 0.5]}
  - {id: nightstand, model: nightstand, room: main, pose: [5.75, 2.075, 3.1416], size_m: [0.4, 0.45, 0.55]}
  - {id: sofa, model: sofa, room: main, pose: [0.5, 2.5, 0], size_m: [0.9, 2, 0.85]}
  - {id: coffee_table, model: coffee_table, room: main, pose: [2.2, 2.5, 0], size_m: [0.6, 1, 0.45]}
  - {id: tv_stand, model: tv_stand, room: main, pose: [1.5, 0.275, 1.5708], size_m: [0.45, 1.6, 0.5]}
  - {id: wardrobe, model: wardrobe, room: main, pose: [3.2, 4.65, -1.5708], size_m: [0.6, 1.2, 2]}
  - {id: desk, model: desk, room: main, pose: [5.6, 3.2, 3.1416], size_m: [0.7, 1.4, 0.75]}
  - {id: desk_chair, model: chair, room: main, pose: [4.7, 3.2, 0], size_m: [0.5, 0.5, 0.9]}
  # kitchen
  - {id: counter, model: counter, room: kitchen, pose: [0.7, 7.65, -1.5708], size_m: [0.6, 1.2, 0.9]}
  - {id: kitchen_cabinet, model: kitchen_cabinet, room: kitchen, pose: [1.8, 7.65, -1.5708], size_m: [0.6, 0.8, 0.9]}
  - {id: fridge, model: fridge, room: kitchen, pose: [2.6, 6.65, 3.1416], size_m: [0.7, 0.7, 1.8]}
  - {id: pantry_cabinet, model: kitchen_cabinet, room: kitchen, pose: [0.35, 6, 0], size_m: [0.6, 0.8, 0.9]}
  # bath
  - {id: bathtub, model: bathtub, room: bath, pose: [4, 7.575, -1.5708], size_m: [0.75, 1.7, 0.55]}
  - {id: sink, model: sink, room: bath, pose: [5.7, 6, 3.1416], size_m: [0.5, 0.6, 0.85]}
  - {id: toilet, model: toilet, room: bath, pose: [5.6, 7, 3.1416], size_m: [0.7, 0.4, 0.8]}
items:
  - {type: pillow, carrier: bed, feature: top}
  - {type: blanket, carrier: bed, feature: top}
  - {type: phone, carrier: nightstand, feature: top}
  - {type: glasses, carrier: nightstand, feature: inside}
  - {type: remote_control, carrier: sofa, feature: top}
  - {type: mug, carrier: coffee_table, feature: top}
  - {type: book, carrier: coffee_table, feature: bottom}
  - {type: plant, carrier: tv_stand, feature: top}
  - {type: shirt, carrier: wardrobe, feature: inside}
  - {type: bag, carrier: wardrobe, feature: inside}
  - {type: laptop, carrier: desk, feature: top}
  - {type: notebook, carrier: desk, feature: top}
  - {type: pen, carrier: desk, feature: top}
  - {type: keys, carrier: desk, feature: top}  # misplaced
  - {type: milk, carrier: fridge, feature: inside}
  - {type: orange, carrier: fridge, feature: inside}
  - {type: cheese, carrier: fridge, feature: inside}
  - {type: bread, carrier: counter, feature: top}
  - {type: knife, carrier: counter, feature: top}
  - {type: plate, carrier: kitchen_cabinet, feature: inside}
  - {type: bowl, carrier: kitchen_cabinet, feature: inside}
  - {type: pot, carrier: pantry_cabinet, feature: inside}
  - {type: shampoo, carrier: bathtub, feature: top}
  - {type: towel, carrier: bathtub, feature: sides}
  - {type: soap, carrier: sink, feature: top}
  - {type: toothbrush, carrier: sink, feature: top}
  - {type: toilet_paper, carrier: toilet, feature: top}
  - {type: apple, carrier: sofa, feature: top}  # misplaced
  - {type: shoe, carrier: bed, feature: sides}  # misplaced
