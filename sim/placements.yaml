# Where the scene generator (godhs_bt.sim.generator) puts items: the default placement table.
#
# Each key is an item type of the catalogue (godhs_bt.sim.catalogue.ITEMS); its value is a list of
# entries, each naming a room type, a carrier model and one of that model's features, with a
# positive weight:
#
#   orange:
#     - {room_type: kitchen, model: fridge, feature: inside, weight: 5}
#
# For an item of a type, the generator draws an entry among those whose room type and model occur
# in the scene, with probability proportional to its weight, then one of the matching carriers.
# Item types not listed here are never generated. Pass your own table with
# `godhs-bt scene generate --placements FILE`; it is checked the same way (unknown item type,
# room type, model, or a feature the model lacks are errors naming the entry and its line).
orange:
  - {room_type: kitchen, model: fridge, feature: inside, weight: 5}
  - {room_type: kitchen, model: table, feature: top, weight: 3}
  - {room_type: kitchen, model: counter, feature: top, weight: 2}
  - {room_type: living_room, model: coffee_table, feature: top, weight: 1}
apple:
  - {room_type: kitchen, model: fridge, feature: inside, weight: 4}
  - {room_type: kitchen, model: counter, feature: top, weight: 3}
  - {room_type: dining_room, model: table, feature: top, weight: 2}
milk:
  - {room_type: kitchen, model: fridge, feature: inside, weight: 9}
  - {room_type: kitchen, model: counter, feature: top, weight: 1}
cheese:
  - {room_type: kitchen, model: fridge, feature: inside, weight: 1}
bread:
  - {room_type: kitchen, model: counter, feature: top, weight: 3}
  - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 2}
  - {room_type: dining_room, model: table, feature: top, weight: 1}
cup:
  - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 4}
  - {room_type: kitchen, model: counter, feature: top, weight: 2}
  - {room_type: living_room, model: coffee_table, feature: top, weight: 1}
  - {room_type: office, model: desk, feature: top, weight: 1}
mug:
  - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 3}
  - {room_type: study, model: desk, feature: top, weight: 2}
  - {room_type: office, model: desk, feature: top, weight: 2}
plate:
  - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 4}
  - {room_type: dining_room, model: table, feature: top, weight: 3}
  - {room_type: dining_room, model: kitchen_cabinet, feature: inside, weight: 2}
pot:
  - {room_type: kitchen, model: counter, feature: inside, weight: 3}
  - {room_type: kitchen, model: counter, feature: top, weight: 1}
knife:
  - {room_type: kitchen, model: counter, feature: inside, weight: 3}
  - {room_type: kitchen, model: counter, feature: top, weight: 1}
book:
  - {room_type: living_room, model: shelf, feature: inside, weight: 4}
  - {room_type: study, model: shelf, feature: inside, weight: 4}
  - {room_type: bedroom, model: nightstand, feature: top, weight: 2}
  - {room_type: living_room, model: coffee_table, feature: top, weight: 1}
laptop:
  - {room_type: study, model: desk, feature: top, weight: 4}
  - {room_type: office, model: desk, feature: top, weight: 4}
  - {room_type: living_room, model: sofa, feature: top, weight: 1}
  - {room_type: bedroom, model: bed, feature: top, weight: 1}
remote_control:
  - {room_type: living_room, model: coffee_table, feature: top, weight: 4}
  - {room_type: living_room, model: sofa, feature: top, weight: 3}
  - {room_type: living_room, model: tv_stand, feature: top, weight: 2}
pillow:
  - {room_type: bedroom, model: bed, feature: top, weight: 4}
  - {room_type: living_room, model: sofa, feature: top, weight: 2}
blanket:
  - {room_type: bedroom, model: wardrobe, feature: inside, weight: 2}
  - {room_type: living_room, model: sofa, feature: top, weight: 1}
shirt:
  - {room_type: bedroom, model: wardrobe, feature: inside, weight: 4}
  - {room_type: bedroom, model: dresser, feature: inside, weight: 2}
  - {room_type: laundry_room, model: shelf, feature: top, weight: 2}
shoe:
  - {room_type: hall, model: shelf, feature: inside, weight: 4}
  - {room_type: corridor, model: shelf, feature: inside, weight: 3}
  - {room_type: bedroom, model: bed, feature: bottom, weight: 1}
towel:
  - {room_type: bathroom, model: shelf, feature: inside, weight: 3}
  - {room_type: bathroom, model: bathtub, feature: sides, weight: 1}
  - {room_type: laundry_room, model: shelf, feature: inside, weight: 2}
soap:
  - {room_type: bathroom, model: sink, feature: top, weight: 4}
  - {room_type: restroom, model: sink, feature: top, weight: 3}
  - {room_type: bathroom, model: bathtub, feature: top, weight: 1}
toothbrush:
  - {room_type: bathroom, model: sink, feature: top, weight: 1}
toilet_paper:
  - {room_type: restroom, model: toilet, feature: top, weight: 3}
  - {room_type: bathroom, model: toilet, feature: sides, weight: 2}
  - {room_type: storage_room, model: shelf, feature: inside, weight: 1}
shampoo:
  - {room_type: bathroom, model: bathtub, feature: top, weight: 3}
  - {room_type: bathroom, model: shelf, feature: inside, weight: 1}
phone:
  - {room_type: living_room, model: sofa, feature: top, weight: 2}
  - {room_type: bedroom, model: nightstand, feature: top, weight: 3}
  - {room_type: office, model: desk, feature: top, weight: 2}
keys:
  - {room_type: hall, model: dresser, feature: top, weight: 4}
  - {room_type: hall, model: shelf, feature: top, weight: 2}
  - {room_type: corridor, model: dresser, feature: top, weight: 2}
wallet:
  - {room_type: bedroom, model: nightstand, feature: inside, weight: 2}
  - {room_type: hall, model: dresser, feature: top, weight: 2}
glasses:
  - {room_type: bedroom, model: nightstand, feature: top, weight: 3}
  - {room_type: study, model: desk, feature: top, weight: 1}
pen:
  - {room_type: study, model: desk, feature: top, weight: 3}
  - {room_type: office, model: desk, feature: top, weight: 3}
notebook:
  - {room_type: study, model: shelf, feature: inside, weight: 2}
  - {room_type: office, model: desk, feature: top, weight: 2}
  - {room_type: kids_room, model: desk, feature: top, weight: 1}
toy:
  - {room_type: kids_room, model: shelf, feature: inside, weight: 3}
  - {room_type: kids_room, model: bed, feature: bottom, weight: 2}
  - {room_type: living_room, model: sofa, feature: bottom, weight: 1}
plant:
  - {room_type: living_room, model: shelf, feature: top, weight: 2}
  - {room_type: office, model: shelf, feature: top, weight: 1}
vase:
  - {room_type: living_room, model: tv_stand, feature: top, weight: 1}
  - {room_type: dining_room, model: table, feature: top, weight: 1}
candle:
  - {room_type: dining_room, model: table, feature: top, weight: 2}
  - {room_type: living_room, model: coffee_table, feature: top, weight: 1}
box:
  - {room_type: storage_room, model: shelf, feature: sides, weight: 2}
  - {room_type: garage, model: shelf, feature: inside, weight: 3}
  - {room_type: bedroom, model: wardrobe, feature: top, weight: 1}
basket:
  - {room_type: laundry_room, model: shelf, feature: sides, weight: 3}
  - {room_type: laundry_room, model: counter, feature: top, weight: 1}
umbrella:
  - {room_type: hall, model: shelf, feature: sides, weight: 3}
  - {room_type: corridor, model: shelf, feature: sides, weight: 1}
hairdryer:
  - {room_type: bathroom, model: shelf, feature: inside, weight: 2}
  - {room_type: bedroom, model: dresser, feature: inside, weight: 1}
medicine:
  - {room_type: bathroom, model: shelf, feature: inside, weight: 3}
  - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 1}
spray_bottle:
  - {room_type: laundry_room, model: shelf, feature: inside, weight: 2}
  - {room_type: garage, model: shelf, feature: top, weight: 1}
  - {room_type: bathroom, model: sink, feature: top, weight: 1}
