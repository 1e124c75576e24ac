version: 1
name: many_carriers
description: >-
  A home with several carriers of the same type in a room: a kitchen with four kitchen cabinets, two
  counters and four chairs, a library with nine shelves, a bedroom with two nightstands and two
  wardrobes, a storage room with four shelves and four cabinets. Knowing the room does not say which
  carrier holds an item; the order among look-alike carriers decides the cost.
start: [5, 1, 0]
rooms:
  - {id: hall, type: hall, x: [0, 10], y: [0, 2]}
  - {id: kitchen, type: kitchen, x: [0, 5], y: [2, 7]}
  - {id: library, type: study, x: [5, 10], y: [2, 7]}
  - {id: bedroom, type: bedroom, x: [0, 5], y: [-5, 0]}
  - {id: storage, type: storage_room, x: [5, 10], y: [-5, 0]}
doors:
  - {rooms: [hall, kitchen], at: [2.5, 2], width_m: 2, open: true}
  - {rooms: [hall, library], at: [7.5, 2], width_m: 1, open: false}
  - {rooms: [hall, bedroom], at: [2.5, 0], width_m: 1, open: false}
  - {rooms: [hall, storage], at: [7.5, 0], width_m: 1, open: false}
carriers:
  # hall
  - {id: hall_shelf_1, model: shelf, room: hall, pose: [0.225, 1, 0], size_m: [0.35, 0.8, 1.8]}
  - {id: hall_shelf_2, model: shelf, room: hall, pose: [9.775, 1, 3.1416], size_m: [0.35, 0.8, 1.8]}
  # kitchen
  - {id: kitchen_cabinet_1, model: kitchen_cabinet, room: kitchen, pose: [0.5, 6.65, -1.5708], size_m: [0.6, 0.8, 0.9]}
  - {id: kitchen_cabinet_2, model: kitchen_cabinet, room: kitchen, pose: [1.35, 6.65, -1.5708], size_m: [0.6, 0.8, 0.9]}
  - {id: kitchen_cabinet_3, model: kitchen_cabinet, room: kitchen, pose: [2.2, 6.65, -1.5708], size_m: [0.6, 0.8, 0.9]}
  - {id: kitchen_cabinet_4, model: kitchen_cabinet, room: kitchen, pose: [3.05, 6.65, -1.5708], size_m: [0.6, 0.8, 0.9]}
  - {id: fridge, model: fridge, room: kitchen, pose: [4.4, 6.6, -1.5708], size_m: [0.7, 0.7, 1.8]}
  - {id: counter_1, model: counter, room: kitchen, pose: [4.65, 4, 3.1416], size_m: [0.6, 1.2, 0.9]}
  - {id: counter_2, model: counter, room: kitchen, pose: [4.65, 2.75, 3.1416], size_m: [0.6, 1.2, 0.9]}
  - {id: kitchen_table, model: table, room: kitchen, pose: [2, 4, 0], size_m: [1.2, 0.8, 0.75]}
  - {id: chair_1, model: chair, room: kitchen, pose: [1.7, 3.25, 1.5708], size_m: [0.5, 0.5, 0.9]}
  - {id: chair_2, model: chair, room: kitchen, pose: [2.3, 3.25, 1.5708], size_m: [0.5, 0.5, 0.9]}
  - {id: chair_3, model: chair, room: kitchen, pose: [1.7, 4.75, -1.5708], size_m: [0.5, 0.5, 0.9]}
  - {id: chair_4, model: chair, room: kitchen, pose: [2.3, 4.75, -1.5708], size_m: [0.5, 0.5, 0.9]}
  # library
  - {id: shelf_1, model: shelf, room: library, pose: [5.5, 6.775, -1.5708], size_m: [0.35, 0.8, 1.8]}
  - {id: shelf_2, model: shelf, room: library, pose: [6.4, 6.775, -1.5708], size_m: [0.35, 0.8, 1.8]}
  - {id: shelf_3, model: shelf, room: library, pose: [7.3, 6.775, -1.5708], size_m: [0.35, 0.8, 1.8]}
  - {id: shelf_4, model: shelf, room: library, pose: [8.2, 6.775, -1.5708], size_m: [0.35, 0.8, 1.8]}
  - {id: shelf_5, model: shelf, room: library, pose: [9.1, 6.775, -1.5708], size_m: [0.35, 0.8, 1.8]}
  - {id: shelf_6, model: shelf, room: library, pose: [5.225, 3.5, 0], size_m: [0.35, 0.8, 1.8]}
  - {id: shelf_7, model: shelf, room: library, pose: [5.225, 4.5, 0], size_m: [0.35, 0.8, 1.8]}
  - {id: shelf_8, model: shelf, room: library, pose: [9.775, 3.5, 3.1416], size_m: [0.35, 0.8, 1.8]}
  - {id: shelf_9, model: shelf, room: library, pose: [9.775, 4.5, 3.1416], size_m: [0.35, 0.8, 1.8]}
  - {id: reading_desk, model: desk, room: library, pose: [7.5, 4.5, 0], size_m: [0.7, 1.4, 0.75]}
  - {id: reading_chair, model: chair, room: library, pose: [8.15, 4.5, 3.1416], size_m: [0.5, 0.5, 0.9]}
  # bedroom
  - {id: bed, model: bed, room: bedroom, pose: [1.05, -2.5, 0], size_m: [2, 1.6, 0.5]}
  - {id: nightstand_1, model: nightstand, room: bedroom, pose: [0.25, -3.575, 0], size_m: [0.4, 0.45, 0.55]}
  - {id: nightstand_2, model: nightstand, room: bedroom, pose: [0.25, -1.425, 0], size_m: [0.4, 0.45, 0.55]}
  - {id: wardrobe_1, model: wardrobe, room: bedroom, pose: [4.65, -1.2, 3.1416], size_m: [0.6, 1.2, 2]}
  - {id: wardrobe_2, model: wardrobe, room: bedroom, pose: [4.65, -3.8, 3.1416], size_m: [0.6, 1.2, 2]}
  - {id: dresser, model: dresser, room: bedroom, pose: [2.5, -4.7, 1.5708], size_m: [0.5, 1, 0.9]}
  # storage
  - {id: storage_shelf_1, model: shelf, room: storage, pose: [5.5, -4.775, 1.5708], size_m: [0.35, 0.8, 1.8]}
  - {id: storage_shelf_2, model: shelf, room: storage, pose: [6.4, -4.775, 1.5708], size_m: [0.35, 0.8, 1.8]}
  - {id: storage_shelf_3, model: shelf, room: storage, pose: [7.3, -4.775, 1.5708], size_m: [0.35, 0.8, 1.8]}
  - {id: storage_shelf_4, model: shelf, room: storage, pose: [8.2, -4.775, 1.5708], size_m: [0.35, 0.8, 1.8]}
  - {id: storage_cabinet_1, model: kitchen_cabinet, room: storage, pose: [5.35, -2, 0], size_m: [0.6, 0.8, 0.9]}
  - {id: storage_cabinet_2, model: kitchen_cabinet, room: storage, pose: [5.35, -2.85, 0], size_m: [0.6, 0.8, 0.9]}
  - {id: storage_cabinet_3, model: kitchen_cabinet, room: storage, pose: [9.65, -2, 3.1416], size_m: [0.6, 0.8, 0.9]}
  - {id: storage_cabinet_4, model: kitchen_cabinet, room: storage, pose: [9.65, -2.85, 3.1416], size_m: [0.6, 0.8, 0.9]}
items:
  - {type: shoe, carrier: hall_shelf_1, feature: inside}
  - {type: keys, carrier: hall_shelf_2, feature: top}
  - {type: umbrella, carrier: hall_shelf_1, feature: sides}
  - {type: plate, carrier: kitchen_cabinet_1, feature: inside}
  - {type: bowl, carrier: kitchen_cabinet_1, feature: inside}
  - {type: cup, carrier: kitchen_cabinet_2, feature: inside}
  - {type: mug, carrier: kitchen_cabinet_2, feature: inside}
  - {type: pot, carrier: kitchen_cabinet_3, feature: inside}
  - {type: bottle, carrier: kitchen_cabinet_4, feature: inside}
  - {type: orange, carrier: fridge, feature: inside}
  - {type: milk, carrier: fridge, feature: inside}
  - {type: cheese, carrier: fridge, feature: inside}
  - {type: knife, carrier: counter_1, feature: top}
  - {type: bread, carrier: counter_2, feature: top}
  - {type: apple, carrier: kitchen_table, feature: top}
  - {type: book, carrier: shelf_1, feature: inside}
  - {type: book, carrier: shelf_3, feature: inside}
  - {type: book, carrier: shelf_5, feature: inside}
  - {type: book, carrier: shelf_8, feature: inside}
  - {type: vase, carrier: shelf_2, feature: top}
  - {type: clock, carrier: shelf_7, feature: top}
  - {type: notebook, carrier: reading_desk, feature: top}
  - {type: glasses, carrier: reading_desk, feature: top}
  - {type: banana, carrier: shelf_6, feature: inside}  # misplaced
  - {type: pillow, carrier: bed, feature: top}
  - {type: phone, carrier: nightstand_1, feature: top}
  - {type: book, carrier: nightstand_2, feature: inside}
  - {type: shirt, carrier: wardrobe_1, feature: inside}
  - {type: blanket, carrier: wardrobe_2, feature: inside}
  - {type: hairdryer, carrier: dresser, feature: top}
  - {type: box, carrier: storage_shelf_1, feature: inside}
  - {type: box, carrier: storage_shelf_3, feature: top}
  - {type: basket, carrier: storage_shelf_4, feature: inside}
  - {type: spray_bottle, carrier: storage_cabinet_1, feature: inside}
  - {type: toilet_paper, carrier: storage_cabinet_3, feature: inside}
  - {type: towel, carrier: storage_cabinet_4, feature: inside}
  - {type: wallet, carrier: storage_cabinet_2, feature: top}  # misplaced
  - {type: remote_control, carrier: kitchen_cabinet_3, feature: top}  # misplaced
