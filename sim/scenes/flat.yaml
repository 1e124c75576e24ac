version: 1
name: flat
description: >-
  The flat of the GODHS paper: 18 m x 12 m, seven rooms around a corridor (open doorways to the
  living room and the kitchen, doors to the bedroom, the study, the bathroom and the restroom),
  furnished as a lived-in flat. The paper's feasibility example, an orange inside the fridge, is
  here, with everyday things where people keep them and a few left in the wrong place.
start: [3, -1.5, 0]
rooms:
  - {id: corridor, type: corridor, x: [0, 6], y: [-3, 0]}
  - {id: living_room, type: living_room, x: [-6, 3], y: [0, 6]}
  - {id: kitchen, type: kitchen, x: [-6, 0], y: [-6, 0]}
  - {id: bedroom, type: bedroom, x: [3, 12], y: [0, 6]}
  - {id: study, type: study, x: [6, 12], y: [-6, 0]}
  - {id: bathroom, type: bathroom, x: [3, 6], y: [-6, -3]}
  - {id: restroom, type: restroom, x: [0, 3], y: [-6, -3]}
doors:
  - {rooms: [corridor, living_room], at: [1.5, 0], width_m: 2, open: true}
  - {rooms: [corridor, kitchen], at: [0, -1.5], width_m: 2, open: true}
  - {rooms: [corridor, bedroom], at: [4.5, 0], width_m: 1, open: false}
  - {rooms: [corridor, study], at: [6, -1.5], width_m: 1, open: false}
  - {rooms: [corridor, bathroom], at: [4.5, -3], width_m: 1, open: false}
  - {rooms: [corridor, restroom], at: [1.5, -3], width_m: 1, open: false}
carriers:
  # corridor
  - {id: shoe_shelf, model: shelf, room: corridor, pose: [3, -2.775, 1.5708], size_m: [0.35, 0.8, 1.8]}
  # kitchen
  - {id: fridge, model: fridge, room: kitchen, pose: [-5.55, -5.6, 1.5708], size_m: [0.7, 0.7, 1.8]}
  - {id: counter_stove, model: counter, room: kitchen, pose: [-4.55, -5.65, 1.5708], size_m: [0.6, 1.2, 0.9]}
  - {id: counter_sink, model: counter, room: kitchen, pose: [-3.3, -5.65, 1.5708], size_m: [0.6, 1.2, 0.9]}
  - {id: kitchen_cabinet_1, model: kitchen_cabinet, room: kitchen, pose: [-2.2, -5.65, 1.5708], size_m: [0.6, 0.8, 0.9]}
  - {id: kitchen_cabinet_2, model: kitchen_cabinet, room: kitchen, pose: [-1.35, -5.65, 1.5708], size_m: [0.6, 0.8, 0.9]}
  - {id: counter_west, model: counter, room: kitchen, pose: [-5.65, -3, 0], size_m: [0.6, 1.2, 0.9]}
  - {id: kitchen_cabinet_3, model: kitchen_cabinet, room: kitchen, pose: [-5.65, -1.9, 0], size_m: [0.6, 0.8, 0.9]}
  - {id: pantry_shelf, model: shelf, room: kitchen, pose: [-4, -0.225, -1.5708], size_m: [0.35, 0.8, 1.8]}
  - {id: kitchen_table, model: table, room: kitchen, pose: [-3, -2.6, 0], size_m: [1.2, 0.8, 0.75]}
  - {id: kitchen_chair_1, model: chair, room: kitchen, pose: [-3.3, -3.3, 1.5708], size_m: [0.5, 0.5, 0.9]}
  - {id: kitchen_chair_2, model: chair, room: kitchen, pose: [-2.7, -3.3, 1.5708], size_m: [0.5, 0.5, 0.9]}
  - {id: kitchen_chair_3, model: chair, room: kitchen, pose: [-3.3, -1.9, -1.5708], size_m: [0.5, 0.5, 0.9]}
  - {id: kitchen_chair_4, model: chair, room: kitchen, pose: [-2.7, -1.9, -1.5708], size_m: [0.5, 0.5, 0.9]}
  # living_room
  - {id: sofa, model: sofa, room: living_room, pose: [-3, 5.5, -1.5708], size_m: [0.9, 2, 0.85]}
  - {id: coffee_table, model: coffee_table, room: living_room, pose: [-3, 3.8, -1.5708], size_m: [0.6, 1, 0.45]}
  - {id: tv_stand, model: tv_stand, room: living_room, pose: [-3, 0.275, 1.5708], size_m: [0.45, 1.6, 0.5]}
  - {id: living_shelf_1, model: shelf, room: living_room, pose: [-5.775, 2.5, 0], size_m: [0.35, 0.8, 1.8]}
  - {id: living_shelf_2, model: shelf, room: living_room, pose: [-5.775, 3.5, 0], size_m: [0.35, 0.8, 1.8]}
  - {id: armchair_sofa, model: sofa, room: living_room, pose: [2.5, 3, 3.1416], size_m: [0.9, 2, 0.85]}
  # bedroom
  - {id: bed, model: bed, room: bedroom, pose: [10.95, 3, 3.1416], size_m: [2, 1.6, 0.5]}
  - {id: nightstand_left, model: nightstand, room: bedroom, pose: [11.75, 4.075, 3.1416], size_m: [0.4, 0.45, 0.55]}
  - {id: nightstand_right, model: nightstand, room: bedroom, pose: [11.75, 1.925, 3.1416], size_m: [0.4, 0.45, 0.55]}
  - {id: wardrobe, model: wardrobe, room: bedroom, pose: [7, 5.65, -1.5708], size_m: [0.6, 1.2, 2]}
  - {id: dressing_table, model: dresser, room: bedroom, pose: [9, 5.7, -1.5708], size_m: [0.5, 1, 0.9]}
  - {id: bedroom_shelf, model: shelf, room: bedroom, pose: [3.225, 3, 0], size_m: [0.35, 0.8, 1.8]}
  # study
  - {id: desk, model: desk, room: study, pose: [11.6, -3, 3.1416], size_m: [0.7, 1.4, 0.75]}
  - {id: desk_chair, model: chair, room: study, pose: [10.7, -3, 0], size_m: [0.5, 0.5, 0.9]}
  - {id: study_shelf_1, model: shelf, room: study, pose: [8, -5.775, 1.5708], size_m: [0.35, 0.8, 1.8]}
  - {id: study_shelf_2, model: shelf, room: study, pose: [9, -5.775, 1.5708], size_m: [0.35, 0.8, 1.8]}
  - {id: study_shelf_3, model: shelf, room: study, pose: [9, -0.225, -1.5708], size_m: [0.35, 0.8, 1.8]}
  # bathroom
  - {id: bathtub, model: bathtub, room: bathroom, pose: [3.425, -5.1, 0], size_m: [0.75, 1.7, 0.55]}
  - {id: bathroom_sink, model: sink, room: bathroom, pose: [5.7, -3.6, 3.1416], size_m: [0.5, 0.6, 0.85]}
  - {id: bathroom_toilet, model: toilet, room: bathroom, pose: [5.4, -5.6, 1.5708], size_m: [0.7, 0.4, 0.8]}
  - {id: bathroom_cabinet, model: kitchen_cabinet, room: bathroom, pose: [3.35, -3.75, 0], size_m: [0.6, 0.8, 0.9]}
  # restroom
  - {id: restroom_toilet, model: toilet, room: restroom, pose: [1.5, -5.6, 1.5708], size_m: [0.7, 0.4, 0.8]}
  - {id: restroom_sink, model: sink, room: restroom, pose: [0.3, -4, 0], size_m: [0.5, 0.6, 0.85]}
  - {id: restroom_cabinet, model: kitchen_cabinet, room: restroom, pose: [2.65, -4.5, 3.1416], size_m: [0.6, 0.8, 0.9]}
items:
  - {type: orange, carrier: fridge, feature: inside}  # the paper's feasibility example
  - {type: milk, carrier: fridge, feature: inside}
  - {type: cheese, carrier: fridge, feature: inside}
  - {type: butter, carrier: fridge, feature: inside}
  - {type: egg_carton, carrier: fridge, feature: inside}
  - {type: tomato, carrier: fridge, feature: inside}
  - {type: pot, carrier: counter_stove, feature: top}
  - {type: knife, carrier: counter_sink, feature: top}
  - {type: bread, carrier: counter_west, feature: top}
  - {type: plate, carrier: kitchen_cabinet_1, feature: inside}
  - {type: cup, carrier: kitchen_cabinet_2, feature: inside}
  - {type: bowl, carrier: kitchen_cabinet_2, feature: inside}
  - {type: bottle, carrier: pantry_shelf, feature: inside}
  - {type: apple, carrier: kitchen_table, feature: top}
  - {type: banana, carrier: kitchen_table, feature: top}
  - {type: wallet, carrier: counter_west, feature: top}  # misplaced
  - {type: remote_control, carrier: coffee_table, feature: top}
  - {type: candle, carrier: coffee_table, feature: top}
  - {type: pillow, carrier: sofa, feature: top}
  - {type: toy, carrier: sofa, feature: bottom}  # misplaced
  - {type: plant, carrier: tv_stand, feature: top}
  - {type: book, carrier: living_shelf_1, feature: inside}
  - {type: vase, carrier: living_shelf_2, feature: top}
  - {type: clock, carrier: living_shelf_2, feature: inside}
  - {type: pillow, carrier: bed, feature: top}
  - {type: blanket, carrier: bed, feature: top}
  - {type: shoe, carrier: bed, feature: bottom}
  - {type: glasses, carrier: nightstand_left, feature: top}
  - {type: phone, carrier: nightstand_right, feature: top}
  - {type: mug, carrier: nightstand_right, feature: top}  # misplaced
  - {type: shirt, carrier: wardrobe, feature: inside}
  - {type: hairdryer, carrier: dressing_table, feature: top}
  - {type: book, carrier: bedroom_shelf, feature: inside}
  - {type: laptop, carrier: desk, feature: top}
  - {type: pen, carrier: desk, feature: top}
  - {type: notebook, carrier: desk, feature: top}
  - {type: bag, carrier: desk, feature: bottom}
  - {type: book, carrier: study_shelf_1, feature: inside}
  - {type: box, carrier: study_shelf_2, feature: top}
  - {type: banana, carrier: desk, feature: top}  # misplaced
  - {type: shampoo, carrier: bathtub, feature: top}
  - {type: towel, carrier: bathroom_cabinet, feature: inside}
  - {type: soap, carrier: bathroom_sink, feature: top}
  - {type: toothbrush, carrier: bathroom_sink, feature: top}
  - {type: medicine, carrier: bathroom_cabinet, feature: inside}
  - {type: toilet_paper, carrier: restroom_toilet, feature: top}
  - {type: spray_bottle, carrier: restroom_cabinet, feature: inside}
  - {type: soap, carrier: restroom_sink, feature: top}
  - {type: keys, carrier: shoe_shelf, feature: top}
  - {type: umbrella, carrier: shoe_shelf, feature: sides}
  - {type: shoe, carrier: shoe_shelf, feature: inside}
  - {type: keys, carrier: bathroom_sink, feature: top}  # misplaced
