version: 1
name: family_house
description: >-
  A family house on one floor, 18 m x 12 m: eleven rooms off a long hall. Living room, dining room
  (open to the hall and to the kitchen), kitchen, laundry and a guest restroom on one side; the
  parents' bedroom, a bathroom, the kids' room, a second bedroom and a study on the other. Items are
  where a family keeps them, with the usual few in the wrong room.
start: [1, 6, 0]
rooms:
  - {id: hall, type: hall, x: [0, 18], y: [5, 7]}
  - {id: living_room, type: living_room, x: [0, 6], y: [7, 12]}
  - {id: dining_room, type: dining_room, x: [6, 10], y: [7, 12]}
  - {id: kitchen, type: kitchen, x: [10, 14], y: [7, 12]}
  - {id: laundry, type: laundry_room, x: [14, 16], y: [7, 12]}
  - {id: guest_restroom, type: restroom, x: [16, 18], y: [7, 12]}
  - {id: master_bedroom, type: bedroom, x: [0, 5], y: [0, 5]}
  - {id: bathroom, type: bathroom, x: [5, 7.5], y: [0, 5]}
  - {id: kids_room, type: kids_room, x: [7.5, 11], y: [0, 5]}
  - {id: guest_bedroom, type: bedroom, x: [11, 14.5], y: [0, 5]}
  - {id: study, type: study, x: [14.5, 18], y: [0, 5]}
doors:
  - {rooms: [hall, living_room], at: [3, 7], width_m: 2, open: true}
  - {rooms: [hall, dining_room], at: [8, 7], width_m: 2, open: true}
  - {rooms: [dining_room, kitchen], at: [10, 9.5], width_m: 2, open: true}
  - {rooms: [hall, kitchen], at: [12, 7], width_m: 1, open: false}
  - {rooms: [hall, laundry], at: [15, 7], width_m: 1, open: false}
  - {rooms: [hall, guest_restroom], at: [17, 7], width_m: 1, open: false}
  - {rooms: [hall, master_bedroom], at: [2.5, 5], width_m: 1, open: false}
  - {rooms: [hall, bathroom], at: [6.25, 5], width_m: 1, open: false}
  - {rooms: [hall, kids_room], at: [9.25, 5], width_m: 1, open: false}
  - {rooms: [hall, guest_bedroom], at: [12.75, 5], width_m: 1, open: false}
  - {rooms: [hall, study], at: [16.25, 5], width_m: 1, open: false}
carriers:
  # hall
  - {id: shoe_rack, model: shelf, room: hall, pose: [0.225, 6, 0], size_m: [0.35, 0.8, 1.8]}
  - {id: hall_cabinet, model: kitchen_cabinet, room: hall, pose: [17.75, 6, 3.1416], size_m: [0.4, 0.8, 0.9]}
  # living_room
  - {id: sofa, model: sofa, room: living_room, pose: [0.5, 9.5, 0], size_m: [0.9, 2, 0.85]}
  - {id: coffee_table, model: coffee_table, room: living_room, pose: [2.2, 9.5, 0], size_m: [0.6, 1, 0.45]}
  - {id: tv_stand, model: tv_stand, room: living_room, pose: [5.725, 9.5, 3.1416], size_m: [0.45, 1.6, 0.5]}
  - {id: bookshelf_1, model: shelf, room: living_room, pose: [2, 11.775, -1.5708], size_m: [0.35, 0.8, 1.8]}
  - {id: bookshelf_2, model: shelf, room: living_room, pose: [4, 11.775, -1.5708], size_m: [0.35, 0.8, 1.8]}
  # dining_room
  - {id: dining_table, model: table, room: dining_room, pose: [8, 9.8, 0], size_m: [1.6, 0.9, 0.75]}
  - {id: dining_chair_1, model: chair, room: dining_room, pose: [7.6, 9.05, 1.5708], size_m: [0.5, 0.5, 0.9]}
  - {id: dining_chair_2, model: chair, room: dining_room, pose: [8.4, 9.05, 1.5708], size_m: [0.5, 0.5, 0.9]}
  - {id: dining_chair_3, model: chair, room: dining_room, pose: [7.6, 10.55, -1.5708], size_m: [0.5, 0.5, 0.9]}
  - {id: dining_chair_4, model: chair, room: dining_room, pose: [8.4, 10.55, -1.5708], size_m: [0.5, 0.5, 0.9]}
  - {id: sideboard, model: dresser, room: dining_room, pose: [7, 11.7, -1.5708], size_m: [0.5, 1, 0.9]}
  # kitchen
  - {id: fridge, model: fridge, room: kitchen, pose: [13.5, 11.6, -1.5708], size_m: [0.7, 0.7, 1.8]}
  - {id: counter_stove, model: counter, room: kitchen, pose: [12.2, 11.65, -1.5708], size_m: [0.6, 1.2, 0.9]}
  - {id: counter_sink, model: counter, room: kitchen, pose: [10.95, 11.65, -1.5708], size_m: [0.6, 1.2, 0.9]}
  - {id: kitchen_cabinet_1, model: kitchen_cabinet, room: kitchen, pose: [13.65, 9, 3.1416], size_m: [0.6, 0.8, 0.9]}
  - {id: kitchen_cabinet_2, model: kitchen_cabinet, room: kitchen, pose: [13.65, 8.1, 3.1416], size_m: [0.6, 0.8, 0.9]}
  # laundry
  - {id: laundry_shelf, model: shelf, room: laundry, pose: [14.225, 10, 0], size_m: [0.35, 0.8, 1.8]}
  - {id: laundry_cabinet, model: kitchen_cabinet, room: laundry, pose: [15, 11.65, -1.5708], size_m: [0.6, 0.8, 0.9]}
  - {id: laundry_sink, model: sink, room: laundry, pose: [15.7, 8.5, 3.1416], size_m: [0.5, 0.6, 0.85]}
  # guest_restroom
  - {id: guest_toilet, model: toilet, room: guest_restroom, pose: [17, 11.6, -1.5708], size_m: [0.7, 0.4, 0.8]}
  - {id: guest_sink, model: sink, room: guest_restroom, pose: [16.3, 9.5, 0], size_m: [0.5, 0.6, 0.85]}
  # master_bedroom
  - {id: double_bed, model: bed, room: master_bedroom, pose: [1.05, 2, 0], size_m: [2, 1.6, 0.5]}
  - {id: nightstand_1, model: nightstand, room: master_bedroom, pose: [0.25, 0.925, 0], size_m: [0.4, 0.45, 0.55]}
  - {id: nightstand_2, model: nightstand, room: master_bedroom, pose: [0.25, 3.075, 0], size_m: [0.4, 0.45, 0.55]}
  - {id: master_wardrobe, model: wardrobe, room: master_bedroom, pose: [4.65, 2.5, 3.1416], size_m: [0.6, 1.2, 2]}
  - {id: dressing_table, model: dresser, room: master_bedroom, pose: [3.5, 0.3, 1.5708], size_m: [0.5, 1, 0.9]}
  # bathroom
  - {id: bathtub, model: bathtub, room: bathroom, pose: [6, 0.425, 1.5708], size_m: [0.75, 1.7, 0.55]}
  - {id: bathroom_sink, model: sink, room: bathroom, pose: [5.3, 3, 0], size_m: [0.5, 0.6, 0.85]}
  - {id: bathroom_toilet, model: toilet, room: bathroom, pose: [7.1, 2, 3.1416], size_m: [0.7, 0.4, 0.8]}
  - {id: bathroom_cabinet, model: kitchen_cabinet, room: bathroom, pose: [7.15, 3.6, 3.1416], size_m: [0.6, 0.8, 0.9]}
  # kids_room
  - {id: kids_bed, model: bed, room: kids_room, pose: [8.55, 0.95, 0], size_m: [2, 0.9, 0.45]}
  - {id: toy_shelf, model: shelf, room: kids_room, pose: [10.775, 2.5, 3.1416], size_m: [0.35, 0.8, 1.8]}
  - {id: kids_bookshelf, model: shelf, room: kids_room, pose: [10.775, 3.4, 3.1416], size_m: [0.35, 0.8, 1.8]}
  - {id: kids_desk, model: desk, room: kids_room, pose: [7.9, 3.5, 0], size_m: [0.7, 1.4, 0.75]}
  - {id: kids_chair, model: chair, room: kids_room, pose: [8.55, 3.5, 3.1416], size_m: [0.5, 0.5, 0.9]}
  # guest_bedroom
  - {id: guest_bed, model: bed, room: guest_bedroom, pose: [13.45, 1.3, 3.1416], size_m: [2, 1.4, 0.5]}
  - {id: guest_nightstand, model: nightstand, room: guest_bedroom, pose: [14.25, 2.275, 3.1416], size_m: [0.4, 0.45, 0.55]}
  - {id: guest_wardrobe, model: wardrobe, room: guest_bedroom, pose: [11.35, 3.7, 0], size_m: [0.6, 1.2, 2]}
  # study
  - {id: study_desk, model: desk, room: study, pose: [17.6, 2.5, 3.1416], size_m: [0.7, 1.4, 0.75]}
  - {id: study_chair, model: chair, room: study, pose: [16.7, 2.5, 0], size_m: [0.5, 0.5, 0.9]}
  - {id: study_shelf_1, model: shelf, room: study, pose: [15.5, 0.225, 1.5708], size_m: [0.35, 0.8, 1.8]}
  - {id: study_shelf_2, model: shelf, room: study, pose: [16.5, 0.225, 1.5708], size_m: [0.35, 0.8, 1.8]}
items:
  - {type: keys, carrier: hall_cabinet, feature: top}
  - {type: umbrella, carrier: shoe_rack, feature: sides}
  - {type: shoe, carrier: shoe_rack, feature: inside}
  - {type: bag, carrier: hall_cabinet, feature: sides}
  - {type: remote_control, carrier: coffee_table, feature: top}
  - {type: pillow, carrier: sofa, feature: top}
  - {type: blanket, carrier: sofa, feature: top}
  - {type: book, carrier: bookshelf_1, feature: inside}
  - {type: vase, carrier: bookshelf_2, feature: top}
  - {type: plant, carrier: tv_stand, feature: top}
  - {type: toy, carrier: sofa, feature: bottom}  # misplaced
  - {type: plate, carrier: dining_table, feature: top}
  - {type: bowl, carrier: dining_table, feature: top}
  - {type: candle, carrier: sideboard, feature: top}
  - {type: cup, carrier: sideboard, feature: inside}
  - {type: orange, carrier: fridge, feature: inside}
  - {type: milk, carrier: fridge, feature: inside}
  - {type: egg_carton, carrier: fridge, feature: inside}
  - {type: butter, carrier: fridge, feature: inside}
  - {type: pot, carrier: counter_stove, feature: top}
  - {type: knife, carrier: counter_sink, feature: top}
  - {type: bread, carrier: counter_sink, feature: top}
  - {type: mug, carrier: kitchen_cabinet_1, feature: inside}
  - {type: bottle, carrier: kitchen_cabinet_2, feature: inside}
  - {type: apple, carrier: kitchen_cabinet_1, feature: top}
  - {type: basket, carrier: laundry_shelf, feature: inside}
  - {type: towel, carrier: laundry_shelf, feature: top}
  - {type: spray_bottle, carrier: laundry_cabinet, feature: inside}
  - {type: shirt, carrier: laundry_cabinet, feature: top}
  - {type: toilet_paper, carrier: guest_toilet, feature: top}
  - {type: soap, carrier: guest_sink, feature: top}
  - {type: glasses, carrier: nightstand_1, feature: top}
  - {type: phone, carrier: nightstand_2, feature: top}
  - {type: book, carrier: nightstand_2, feature: inside}
  - {type: shirt, carrier: master_wardrobe, feature: inside}
  - {type: hairdryer, carrier: dressing_table, feature: top}
  - {type: shampoo, carrier: bathtub, feature: top}
  - {type: toothbrush, carrier: bathroom_sink, feature: top}
  - {type: medicine, carrier: bathroom_cabinet, feature: inside}
  - {type: towel, carrier: bathroom_cabinet, feature: inside}
  - {type: toy, carrier: kids_bed, feature: top}
  - {type: toy, carrier: toy_shelf, feature: inside}
  - {type: book, carrier: kids_bookshelf, feature: inside}
  - {type: notebook, carrier: kids_desk, feature: top}
  - {type: pen, carrier: kids_desk, feature: top}
  - {type: banana, carrier: kids_desk, feature: top}  # misplaced
  - {type: pillow, carrier: guest_bed, feature: top}
  - {type: clock, carrier: guest_nightstand, feature: top}
  - {type: box, carrier: guest_wardrobe, feature: top}
  - {type: laptop, carrier: study_desk, feature: top}
  - {type: notebook, carrier: study_desk, feature: top}
  - {type: book, carrier: study_shelf_1, feature: inside}
  - {type: box, carrier: study_shelf_2, feature: top}
  - {type: wallet, carrier: study_desk, feature: top}
  - {type: mug, carrier: study_desk, feature: top}  # misplaced
  - {type: remote_control, carrier: bathroom_cabinet, feature: top}  # misplaced
