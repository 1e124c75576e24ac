version: 1
name: corridor_apartment
description: >-
  An apartment along a 15 m corridor, 1.6 m wide: living room (open doorway), kitchen, bedroom and
  bathroom on one side; storage room, home office, a second bedroom, a restroom and a laundry on the
  other, each behind a door. Rooms far down the corridor cost a long drive, so the order of the
  search matters.
start: [0.8, 0.8, 0]
rooms:
  - {id: corridor, type: corridor, x: [0, 15], y: [0, 1.6]}
  - {id: living_room, type: living_room, x: [0, 5], y: [1.6, 6.6]}
  - {id: kitchen, type: kitchen, x: [5, 8.5], y: [1.6, 6.6]}
  - {id: bedroom, type: bedroom, x: [8.5, 12], y: [1.6, 6.6]}
  - {id: bathroom, type: bathroom, x: [12, 15], y: [1.6, 6.6]}
  - {id: storage, type: storage_room, x: [0, 2.5], y: [-4, 0]}
  - {id: office, type: office, x: [2.5, 6.5], y: [-4, 0]}
  - {id: bedroom_2, type: bedroom, x: [6.5, 10.5], y: [-4, 0]}
  - {id: restroom, type: restroom, x: [10.5, 12.5], y: [-4, 0]}
  - {id: laundry, type: laundry_room, x: [12.5, 15], y: [-4, 0]}
doors:
  - {rooms: [corridor, living_room], at: [2.5, 1.6], width_m: 2, open: true}
  - {rooms: [corridor, kitchen], at: [6.75, 1.6], width_m: 1, open: false}
  - {rooms: [corridor, bedroom], at: [10.25, 1.6], width_m: 1, open: false}
  - {rooms: [corridor, bathroom], at: [13.5, 1.6], width_m: 1, open: false}
  - {rooms: [corridor, storage], at: [1.25, 0], width_m: 1, open: false}
  - {rooms: [corridor, office], at: [4.5, 0], width_m: 1, open: false}
  - {rooms: [corridor, bedroom_2], at: [8.5, 0], width_m: 1, open: false}
  - {rooms: [corridor, restroom], at: [11.5, 0], width_m: 1, open: false}
  - {rooms: [corridor, laundry], at: [13.75, 0], width_m: 1, open: false}
carriers:
  # corridor
  - {id: corridor_shelf, model: shelf, room: corridor, pose: [14.775, 0.8, 3.1416], size_m: [0.35, 0.8, 1.8]}
  # living_room
  - {id: sofa, model: sofa, room: living_room, pose: [2.5, 6.1, -1.5708], size_m: [0.9, 2, 0.85]}
  - {id: coffee_table, model: coffee_table, room: living_room, pose: [2.5, 4.45, -1.5708], size_m: [0.6, 1, 0.45]}
  - {id: tv_stand, model: tv_stand, room: living_room, pose: [0.275, 4, 0], size_m: [0.45, 1.6, 0.5]}
  - {id: living_shelf, model: shelf, room: living_room, pose: [4.775, 4, 3.1416], size_m: [0.35, 0.8, 1.8]}
  # kitchen
  - {id: fridge, model: fridge, room: kitchen, pose: [5.5, 6.2, -1.5708], size_m: [0.7, 0.7, 1.8]}
  - {id: counter_1, model: counter, room: kitchen, pose: [6.65, 6.25, -1.5708], size_m: [0.6, 1.2, 0.9]}
  - {id: counter_2, model: counter, room: kitchen, pose: [7.85, 6.25, -1.5708], size_m: [0.6, 1.2, 0.9]}
  - {id: kitchen_cabinet, model: kitchen_cabinet, room: kitchen, pose: [8.15, 3.5, 3.1416], size_m: [0.6, 0.8, 0.9]}
  - {id: kitchen_table, model: table, room: kitchen, pose: [5.45, 3.5, 0], size_m: [0.8, 0.8, 0.75]}
  # bedroom
  - {id: bed, model: bed, room: bedroom, pose: [10.5, 5.55, -1.5708], size_m: [2, 1.6, 0.5]}
  - {id: nightstand, model: nightstand, room: bedroom, pose: [9.425, 6.35, -1.5708], size_m: [0.4, 0.45, 0.55]}
  - {id: wardrobe, model: wardrobe, room: bedroom, pose: [8.85, 2.9, 0], size_m: [0.6, 1.2, 2]}
  - {id: dresser, model: dresser, room: bedroom, pose: [11.7, 3, 3.1416], size_m: [0.5, 1, 0.9]}
  # bathroom
  - {id: bathtub, model: bathtub, room: bathroom, pose: [13, 6.175, -1.5708], size_m: [0.75, 1.7, 0.55]}
  - {id: bathroom_sink, model: sink, room: bathroom, pose: [14.7, 4, 3.1416], size_m: [0.5, 0.6, 0.85]}
  - {id: bathroom_toilet, model: toilet, room: bathroom, pose: [14.6, 2.8, 3.1416], size_m: [0.7, 0.4, 0.8]}
  - {id: bathroom_cabinet, model: kitchen_cabinet, room: bathroom, pose: [12.35, 4, 0], size_m: [0.6, 0.8, 0.9]}
  # storage
  - {id: storage_shelf_1, model: shelf, room: storage, pose: [0.7, -3.775, 1.5708], size_m: [0.35, 0.8, 1.8]}
  - {id: storage_shelf_2, model: shelf, room: storage, pose: [1.8, -3.775, 1.5708], size_m: [0.35, 0.8, 1.8]}
  - {id: storage_cabinet, model: kitchen_cabinet, room: storage, pose: [0.35, -2, 0], size_m: [0.6, 0.8, 0.9]}
  # office
  - {id: desk, model: desk, room: office, pose: [4.5, -3.6, 1.5708], size_m: [0.7, 1.4, 0.75]}
  - {id: office_chair, model: chair, room: office, pose: [4.5, -2.95, -1.5708], size_m: [0.5, 0.5, 0.9]}
  - {id: office_shelf_1, model: shelf, room: office, pose: [2.725, -2, 0], size_m: [0.35, 0.8, 1.8]}
  - {id: office_shelf_2, model: shelf, room: office, pose: [6.275, -2, 3.1416], size_m: [0.35, 0.8, 1.8]}
  # bedroom_2
  - {id: bed_2, model: bed, room: bedroom_2, pose: [9.45, -3.2, 3.1416], size_m: [2, 1.4, 0.5]}
  - {id: nightstand_2, model: nightstand, room: bedroom_2, pose: [10.25, -2.225, 3.1416], size_m: [0.4, 0.45, 0.55]}
  - {id: wardrobe_2, model: wardrobe, room: bedroom_2, pose: [6.85, -2.5, 0], size_m: [0.6, 1.2, 2]}
  # restroom
  - {id: restroom_toilet, model: toilet, room: restroom, pose: [11.5, -3.6, 1.5708], size_m: [0.7, 0.4, 0.8]}
  - {id: restroom_sink, model: sink, room: restroom, pose: [10.8, -2, 0], size_m: [0.5, 0.6, 0.85]}
  # laundry
  - {id: laundry_shelf, model: shelf, room: laundry, pose: [14.775, -2, 3.1416], size_m: [0.35, 0.8, 1.8]}
  - {id: laundry_cabinet, model: kitchen_cabinet, room: laundry, pose: [13.3, -3.65, 1.5708], size_m: [0.6, 0.8, 0.9]}
  - {id: laundry_sink, model: sink, room: laundry, pose: [14.2, -3.7, 1.5708], size_m: [0.5, 0.6, 0.85]}
items:
  - {type: keys, carrier: corridor_shelf, feature: top}
  - {type: umbrella, carrier: corridor_shelf, feature: sides}
  - {type: shoe, carrier: corridor_shelf, feature: inside}
  - {type: remote_control, carrier: coffee_table, feature: top}
  - {type: pillow, carrier: sofa, feature: top}
  - {type: plant, carrier: tv_stand, feature: top}
  - {type: book, carrier: living_shelf, feature: inside}
  - {type: candle, carrier: coffee_table, feature: top}
  - {type: orange, carrier: fridge, feature: inside}
  - {type: milk, carrier: fridge, feature: inside}
  - {type: tomato, carrier: fridge, feature: inside}
  - {type: pot, carrier: counter_1, feature: top}
  - {type: bread, carrier: counter_2, feature: top}
  - {type: plate, carrier: kitchen_cabinet, feature: inside}
  - {type: apple, carrier: kitchen_table, feature: top}
  - {type: cup, carrier: kitchen_table, feature: top}
  - {type: pillow, carrier: bed, feature: top}
  - {type: glasses, carrier: nightstand, feature: top}
  - {type: shirt, carrier: wardrobe, feature: inside}
  - {type: hairdryer, carrier: dresser, feature: top}
  - {type: phone, carrier: bed, feature: top}  # misplaced
  - {type: shampoo, carrier: bathtub, feature: top}
  - {type: toothbrush, carrier: bathroom_sink, feature: top}
  - {type: towel, carrier: bathroom_cabinet, feature: inside}
  - {type: medicine, carrier: bathroom_cabinet, feature: inside}
  - {type: box, carrier: storage_shelf_1, feature: inside}
  - {type: basket, carrier: storage_shelf_2, feature: top}
  - {type: spray_bottle, carrier: storage_cabinet, feature: inside}
  - {type: laptop, carrier: desk, feature: top}
  - {type: notebook, carrier: desk, feature: top}
  - {type: pen, carrier: desk, feature: top}
  - {type: book, carrier: office_shelf_1, feature: inside}
  - {type: clock, carrier: office_shelf_2, feature: top}
  - {type: mug, carrier: desk, feature: top}  # misplaced
  - {type: blanket, carrier: bed_2, feature: top}
  - {type: book, carrier: nightstand_2, feature: inside}
  - {type: bag, carrier: wardrobe_2, feature: inside}
  - {type: toilet_paper, carrier: restroom_toilet, feature: top}
  - {type: soap, carrier: restroom_sink, feature: top}
  - {type: towel, carrier: laundry_shelf, feature: inside}
  - {type: shirt, carrier: laundry_cabinet, feature: top}
  - {type: wallet, carrier: laundry_cabinet, feature: top}  # misplaced
