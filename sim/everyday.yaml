# Everyday things the catalogue (godhs_bt.catalogue.ITEMS) does not name, for generated homes that
# declare them under the names people use (`godhs-bt scene generate --everyday N`): each is declared
# in the scene's `item_types:` and put where people keep it, by the entries of `placements:` (the
# format of placements.yaml beside this file). The project's own judgement of where such things are
# kept, MIT; written without the offline prior's tables, which are what the homes measure.
#
# A name here must not be a catalogue item type nor a carrier model. No `like:` hints are given:
# the homes measure what a reasoner makes of the bare name.
novel:
  shape: box
  size_m: [0.13, 0.03, 0.2]
  rgba: [0.2, 0.3, 0.6]
  category: stationery
  placements:
    - {room_type: bedroom, model: nightstand, feature: top, weight: 3}
    - {room_type: living_room, model: shelf, feature: inside, weight: 3}
    - {room_type: study, model: shelf, feature: inside, weight: 2}
    - {room_type: living_room, model: coffee_table, feature: top, weight: 1}
yogurt:
  shape: cylinder
  size_m: [0.07, 0.08]
  rgba: [0.95, 0.95, 0.9]
  category: food
  placements:
    - {room_type: kitchen, model: fridge, feature: inside, weight: 1}
sneaker:
  shape: box
  size_m: [0.28, 0.1, 0.1]
  rgba: [0.9, 0.9, 0.95]
  category: clothes
  placements:
    - {room_type: hall, model: shelf, feature: inside, weight: 3}
    - {room_type: bedroom, model: wardrobe, feature: inside, weight: 2}
    - {room_type: corridor, model: shelf, feature: inside, weight: 2}
hairbrush:
  shape: box
  size_m: [0.22, 0.06, 0.04]
  rgba: [0.3, 0.2, 0.15]
  category: toiletries
  placements:
    - {room_type: bathroom, model: sink, feature: top, weight: 3}
    - {room_type: bedroom, model: dresser, feature: top, weight: 2}
    - {room_type: bathroom, model: shelf, feature: inside, weight: 1}
mitten:
  shape: box
  size_m: [0.12, 0.03, 0.2]
  rgba: [0.8, 0.1, 0.2]
  category: clothes
  placements:
    - {room_type: hall, model: dresser, feature: inside, weight: 2}
    - {room_type: hall, model: shelf, feature: inside, weight: 2}
    - {room_type: bedroom, model: wardrobe, feature: inside, weight: 1}
candlestick:
  shape: cylinder
  size_m: [0.08, 0.22]
  rgba: [0.85, 0.7, 0.2]
  category: household
  placements:
    - {room_type: dining_room, model: table, feature: top, weight: 3}
    - {room_type: living_room, model: shelf, feature: top, weight: 2}
    - {room_type: living_room, model: coffee_table, feature: top, weight: 1}
screwdriver:
  shape: cylinder
  size_m: [0.03, 0.2]
  rgba: [0.9, 0.7, 0.1]
  category: tools
  placements:
    - {room_type: garage, model: shelf, feature: inside, weight: 3}
    - {room_type: storage_room, model: shelf, feature: inside, weight: 2}
    - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 1}
wristwatch:
  shape: box
  size_m: [0.05, 0.05, 0.02]
  rgba: [0.6, 0.6, 0.65]
  category: electronics
  placements:
    - {room_type: bedroom, model: nightstand, feature: top, weight: 3}
    - {room_type: bedroom, model: dresser, feature: top, weight: 2}
necklace:
  shape: box
  size_m: [0.06, 0.06, 0.02]
  rgba: [0.9, 0.8, 0.3]
  category: other
  placements:
    - {room_type: bedroom, model: dresser, feature: top, weight: 2}
    - {room_type: bedroom, model: nightstand, feature: inside, weight: 2}
    - {room_type: bedroom, model: dresser, feature: inside, weight: 1}
cookie:
  shape: box
  size_m: [0.15, 0.1, 0.05]
  rgba: [0.7, 0.5, 0.25]
  category: packaged_food
  placements:
    - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 3}
    - {room_type: kitchen, model: counter, feature: top, weight: 2}
    - {room_type: living_room, model: coffee_table, feature: top, weight: 1}
dish_soap:
  shape: cylinder
  size_m: [0.07, 0.2]
  rgba: [0.2, 0.7, 0.3]
  category: household
  placements:
    - {room_type: kitchen, model: counter, feature: top, weight: 3}
    - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 2}
reading_glasses:
  shape: box
  size_m: [0.14, 0.05, 0.04]
  rgba: [0.1, 0.1, 0.1]
  category: other
  placements:
    - {room_type: bedroom, model: nightstand, feature: top, weight: 3}
    - {room_type: living_room, model: coffee_table, feature: top, weight: 2}
    - {room_type: study, model: desk, feature: top, weight: 1}
ketchup:
  shape: cylinder
  size_m: [0.06, 0.19]
  rgba: [0.8, 0.05, 0.05]
  category: food
  placements:
    - {room_type: kitchen, model: fridge, feature: inside, weight: 3}
    - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 1}
stapler:
  shape: box
  size_m: [0.16, 0.05, 0.07]
  rgba: [0.8, 0.1, 0.1]
  category: stationery
  placements:
    - {room_type: study, model: desk, feature: top, weight: 3}
    - {room_type: office, model: desk, feature: top, weight: 3}
    - {room_type: study, model: shelf, feature: inside, weight: 1}
phone_charger:
  shape: box
  size_m: [0.05, 0.05, 0.03]
  rgba: [0.95, 0.95, 0.95]
  category: electronics
  placements:
    - {room_type: bedroom, model: nightstand, feature: top, weight: 3}
    - {room_type: office, model: desk, feature: top, weight: 2}
    - {room_type: living_room, model: tv_stand, feature: top, weight: 1}
hoodie:
  shape: box
  size_m: [0.35, 0.3, 0.08]
  rgba: [0.3, 0.3, 0.35]
  category: clothes
  placements:
    - {room_type: bedroom, model: wardrobe, feature: inside, weight: 3}
    - {room_type: bedroom, model: bed, feature: top, weight: 1}
    - {room_type: living_room, model: sofa, feature: top, weight: 1}
kitchen_towel:
  shape: box
  size_m: [0.25, 0.15, 0.03]
  rgba: [0.9, 0.85, 0.7]
  category: household
  placements:
    - {room_type: kitchen, model: counter, feature: top, weight: 3}
    - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 1}
sunglasses:
  shape: box
  size_m: [0.14, 0.05, 0.04]
  rgba: [0.05, 0.05, 0.05]
  category: other
  placements:
    - {room_type: hall, model: dresser, feature: top, weight: 3}
    - {room_type: hall, model: shelf, feature: top, weight: 2}
    - {room_type: bedroom, model: nightstand, feature: top, weight: 1}
slipper:
  shape: box
  size_m: [0.26, 0.1, 0.07]
  rgba: [0.6, 0.4, 0.5]
  category: clothes
  placements:
    - {room_type: bedroom, model: bed, feature: bottom, weight: 2}
    - {room_type: hall, model: shelf, feature: inside, weight: 2}
    - {room_type: bedroom, model: wardrobe, feature: inside, weight: 1}
notepad:
  shape: box
  size_m: [0.15, 0.1, 0.01]
  rgba: [0.95, 0.9, 0.5]
  category: stationery
  placements:
    - {room_type: study, model: desk, feature: top, weight: 3}
    - {room_type: office, model: desk, feature: top, weight: 3}
    - {room_type: kitchen, model: counter, feature: top, weight: 1}
teddy_bear:
  shape: box
  size_m: [0.2, 0.15, 0.25]
  rgba: [0.6, 0.4, 0.2]
  category: toys
  placements:
    - {room_type: kids_room, model: bed, feature: top, weight: 3}
    - {room_type: kids_room, model: shelf, feature: inside, weight: 2}
    - {room_type: bedroom, model: bed, feature: top, weight: 1}
ladle:
  shape: cylinder
  size_m: [0.08, 0.3]
  rgba: [0.7, 0.7, 0.7]
  category: kitchenware
  placements:
    - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 3}
    - {room_type: kitchen, model: counter, feature: top, weight: 2}
earring:
  shape: box
  size_m: [0.03, 0.03, 0.02]
  rgba: [0.9, 0.8, 0.4]
  category: other
  placements:
    - {room_type: bedroom, model: dresser, feature: top, weight: 2}
    - {room_type: bedroom, model: nightstand, feature: top, weight: 2}
    - {room_type: bathroom, model: sink, feature: top, weight: 1}
rolling_pin:
  shape: cylinder
  size_m: [0.05, 0.4]
  rgba: [0.85, 0.7, 0.5]
  category: kitchenware
  placements:
    - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 3}
    - {room_type: kitchen, model: counter, feature: top, weight: 1}
