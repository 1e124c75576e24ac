# Where the scene generator (godhs_bt.sim.generator) puts items: the default placement table.
#
# Each key is an item type of the catalogue (godhs_bt.catalogue.ITEMS); its value is a list of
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
egg:
  - {room_type: kitchen, model: fridge, feature: inside, weight: 5}
lettuce:
  - {room_type: kitchen, model: fridge, feature: inside, weight: 5}
potato:
  - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 3}
  - {room_type: kitchen, model: counter, feature: top, weight: 1}
lemon:
  - {room_type: kitchen, model: fridge, feature: inside, weight: 3}
  - {room_type: kitchen, model: counter, feature: top, weight: 2}
pear:
  - {room_type: kitchen, model: counter, feature: top, weight: 3}
  - {room_type: kitchen, model: fridge, feature: inside, weight: 2}
  - {room_type: dining_room, model: table, feature: top, weight: 1}
strawberry:
  - {room_type: kitchen, model: fridge, feature: inside, weight: 5}
cereal:
  - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 4}
  - {room_type: kitchen, model: counter, feature: top, weight: 1}
cracker_box:
  - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 4}
sugar_box:
  - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 4}
pudding_box:
  - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 3}
  - {room_type: kitchen, model: fridge, feature: inside, weight: 1}
gelatin_box:
  - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 3}
cake_mix:
  - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 3}
tomato_soup_can:
  - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 4}
  - {room_type: storage_room, model: shelf, feature: inside, weight: 1}
master_chef_can:
  - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 3}
  - {room_type: kitchen, model: counter, feature: top, weight: 1}
potted_meat_can:
  - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 3}
  - {room_type: storage_room, model: shelf, feature: inside, weight: 1}
candy_bar:
  - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 2}
  - {room_type: living_room, model: coffee_table, feature: top, weight: 1}
chocolate_box:
  - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 2}
  - {room_type: living_room, model: coffee_table, feature: top, weight: 1}
sparkling_water:
  - {room_type: kitchen, model: fridge, feature: inside, weight: 4}
  - {room_type: storage_room, model: shelf, feature: inside, weight: 1}
mustard_bottle:
  - {room_type: kitchen, model: fridge, feature: inside, weight: 4}
  - {room_type: dining_room, model: table, feature: top, weight: 1}
jar:
  - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 3}
  - {room_type: kitchen, model: fridge, feature: inside, weight: 2}
wine_bottle:
  - {room_type: kitchen, model: counter, feature: top, weight: 2}
  - {room_type: kitchen, model: fridge, feature: inside, weight: 2}
  - {room_type: dining_room, model: table, feature: top, weight: 1}
coffee_pod:
  - {room_type: kitchen, model: counter, feature: top, weight: 2}
  - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 2}
fork:
  - {room_type: kitchen, model: counter, feature: inside, weight: 3}
  - {room_type: dining_room, model: table, feature: top, weight: 1}
spoon:
  - {room_type: kitchen, model: counter, feature: inside, weight: 3}
  - {room_type: dining_room, model: table, feature: top, weight: 1}
spatula:
  - {room_type: kitchen, model: counter, feature: inside, weight: 3}
  - {room_type: kitchen, model: counter, feature: top, weight: 1}
pan:
  - {room_type: kitchen, model: counter, feature: inside, weight: 3}
  - {room_type: kitchen, model: counter, feature: top, weight: 1}
teapot:
  - {room_type: kitchen, model: counter, feature: top, weight: 2}
  - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 2}
chopping_board:
  - {room_type: kitchen, model: counter, feature: top, weight: 3}
  - {room_type: kitchen, model: counter, feature: inside, weight: 1}
salt_shaker:
  - {room_type: kitchen, model: counter, feature: top, weight: 2}
  - {room_type: dining_room, model: table, feature: top, weight: 2}
water_bottle:
  - {room_type: kitchen, model: fridge, feature: inside, weight: 2}
  - {room_type: office, model: desk, feature: top, weight: 1}
  - {room_type: bedroom, model: nightstand, feature: top, weight: 1}
lunch_box:
  - {room_type: kitchen, model: counter, feature: top, weight: 2}
  - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 2}
hammer:
  - {room_type: garage, model: shelf, feature: inside, weight: 3}
  - {room_type: garage, model: table, feature: top, weight: 2}
  - {room_type: storage_room, model: shelf, feature: inside, weight: 1}
scissors:
  - {room_type: study, model: desk, feature: top, weight: 2}
  - {room_type: office, model: desk, feature: top, weight: 2}
  - {room_type: kitchen, model: counter, feature: inside, weight: 1}
flashlight:
  - {room_type: garage, model: shelf, feature: top, weight: 2}
  - {room_type: hall, model: dresser, feature: inside, weight: 1}
  - {room_type: bedroom, model: nightstand, feature: inside, weight: 1}
power_drill:
  - {room_type: garage, model: shelf, feature: inside, weight: 3}
  - {room_type: garage, model: table, feature: top, weight: 2}
adjustable_wrench:
  - {room_type: garage, model: shelf, feature: inside, weight: 3}
  - {room_type: garage, model: table, feature: top, weight: 1}
flat_screwdriver:
  - {room_type: garage, model: shelf, feature: inside, weight: 3}
  - {room_type: garage, model: table, feature: top, weight: 1}
phillips_screwdriver:
  - {room_type: garage, model: shelf, feature: inside, weight: 3}
  - {room_type: garage, model: table, feature: top, weight: 1}
measuring_tape:
  - {room_type: garage, model: shelf, feature: inside, weight: 2}
  - {room_type: garage, model: table, feature: top, weight: 1}
  - {room_type: storage_room, model: shelf, feature: inside, weight: 1}
duct_tape:
  - {room_type: garage, model: shelf, feature: inside, weight: 2}
  - {room_type: storage_room, model: shelf, feature: inside, weight: 2}
clamp:
  - {room_type: garage, model: shelf, feature: inside, weight: 2}
  - {room_type: garage, model: table, feature: top, weight: 2}
padlock:
  - {room_type: garage, model: shelf, feature: inside, weight: 2}
  - {room_type: hall, model: dresser, feature: inside, weight: 1}
light_bulb:
  - {room_type: storage_room, model: shelf, feature: inside, weight: 3}
  - {room_type: garage, model: shelf, feature: inside, weight: 1}
battery:
  - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 2}
  - {room_type: study, model: desk, feature: top, weight: 1}
  - {room_type: storage_room, model: shelf, feature: inside, weight: 1}
plunger:
  - {room_type: bathroom, model: toilet, feature: sides, weight: 3}
  - {room_type: restroom, model: toilet, feature: sides, weight: 3}
scrub_brush:
  - {room_type: laundry_room, model: shelf, feature: inside, weight: 2}
  - {room_type: kitchen, model: counter, feature: inside, weight: 2}
  - {room_type: bathroom, model: toilet, feature: sides, weight: 1}
watering_can:
  - {room_type: garage, model: shelf, feature: sides, weight: 2}
  - {room_type: living_room, model: shelf, feature: sides, weight: 1}
electric_toothbrush:
  - {room_type: bathroom, model: sink, feature: top, weight: 4}
  - {room_type: restroom, model: sink, feature: top, weight: 1}
hair_conditioner:
  - {room_type: bathroom, model: bathtub, feature: top, weight: 3}
  - {room_type: bathroom, model: shelf, feature: inside, weight: 1}
lipstick:
  - {room_type: bedroom, model: dresser, feature: top, weight: 2}
  - {room_type: bathroom, model: sink, feature: top, weight: 1}
mascara:
  - {room_type: bedroom, model: dresser, feature: top, weight: 2}
  - {room_type: bathroom, model: shelf, feature: inside, weight: 1}
face_moisturizer:
  - {room_type: bathroom, model: sink, feature: top, weight: 2}
  - {room_type: bedroom, model: dresser, feature: top, weight: 1}
hair_straightener:
  - {room_type: bathroom, model: shelf, feature: inside, weight: 2}
  - {room_type: bedroom, model: dresser, feature: inside, weight: 1}
sponge:
  - {room_type: kitchen, model: counter, feature: top, weight: 3}
  - {room_type: bathroom, model: bathtub, feature: top, weight: 1}
washcloth:
  - {room_type: bathroom, model: shelf, feature: inside, weight: 2}
  - {room_type: bathroom, model: bathtub, feature: sides, weight: 1}
soap_dispenser:
  - {room_type: bathroom, model: sink, feature: top, weight: 3}
  - {room_type: restroom, model: sink, feature: top, weight: 3}
  - {room_type: kitchen, model: counter, feature: top, weight: 1}
soap_bottle:
  - {room_type: bathroom, model: sink, feature: top, weight: 2}
  - {room_type: bathroom, model: bathtub, feature: top, weight: 2}
  - {room_type: kitchen, model: counter, feature: top, weight: 1}
tissue_box:
  - {room_type: living_room, model: coffee_table, feature: top, weight: 2}
  - {room_type: bedroom, model: nightstand, feature: top, weight: 2}
  - {room_type: bathroom, model: shelf, feature: top, weight: 1}
hand_towel:
  - {room_type: bathroom, model: shelf, feature: inside, weight: 2}
  - {room_type: kitchen, model: counter, feature: top, weight: 1}
  - {room_type: restroom, model: sink, feature: top, weight: 1}
toothpaste:
  - {room_type: bathroom, model: sink, feature: top, weight: 3}
  - {room_type: bathroom, model: shelf, feature: inside, weight: 1}
razor:
  - {room_type: bathroom, model: sink, feature: top, weight: 2}
  - {room_type: bathroom, model: shelf, feature: inside, weight: 1}
comb:
  - {room_type: bathroom, model: sink, feature: top, weight: 2}
  - {room_type: bedroom, model: dresser, feature: top, weight: 1}
deodorant:
  - {room_type: bathroom, model: shelf, feature: inside, weight: 2}
  - {room_type: bedroom, model: dresser, feature: top, weight: 1}
hat:
  - {room_type: hall, model: shelf, feature: top, weight: 3}
  - {room_type: bedroom, model: wardrobe, feature: top, weight: 2}
glove:
  - {room_type: hall, model: dresser, feature: inside, weight: 2}
  - {room_type: bedroom, model: wardrobe, feature: inside, weight: 1}
boot:
  - {room_type: hall, model: shelf, feature: sides, weight: 3}
  - {room_type: corridor, model: shelf, feature: sides, weight: 2}
  - {room_type: bedroom, model: wardrobe, feature: inside, weight: 1}
handbag:
  - {room_type: hall, model: chair, feature: top, weight: 2}
  - {room_type: bedroom, model: wardrobe, feature: inside, weight: 2}
  - {room_type: bedroom, model: bed, feature: top, weight: 1}
backpack:
  - {room_type: hall, model: shelf, feature: sides, weight: 2}
  - {room_type: kids_room, model: desk, feature: bottom, weight: 2}
  - {room_type: bedroom, model: bed, feature: sides, weight: 1}
helmet:
  - {room_type: garage, model: shelf, feature: top, weight: 2}
  - {room_type: hall, model: shelf, feature: top, weight: 2}
sock:
  - {room_type: bedroom, model: dresser, feature: inside, weight: 4}
  - {room_type: bedroom, model: bed, feature: bottom, weight: 1}
jacket:
  - {room_type: bedroom, model: wardrobe, feature: inside, weight: 3}
  - {room_type: hall, model: chair, feature: top, weight: 2}
trousers:
  - {room_type: bedroom, model: wardrobe, feature: inside, weight: 3}
  - {room_type: bedroom, model: dresser, feature: inside, weight: 2}
scarf:
  - {room_type: hall, model: dresser, feature: inside, weight: 2}
  - {room_type: bedroom, model: wardrobe, feature: inside, weight: 2}
dress:
  - {room_type: bedroom, model: wardrobe, feature: inside, weight: 4}
sweater:
  - {room_type: bedroom, model: wardrobe, feature: inside, weight: 2}
  - {room_type: bedroom, model: dresser, feature: inside, weight: 2}
  - {room_type: living_room, model: sofa, feature: top, weight: 1}
belt:
  - {room_type: bedroom, model: dresser, feature: inside, weight: 2}
  - {room_type: bedroom, model: wardrobe, feature: inside, weight: 2}
tablet:
  - {room_type: living_room, model: sofa, feature: top, weight: 2}
  - {room_type: bedroom, model: nightstand, feature: top, weight: 2}
  - {room_type: study, model: desk, feature: top, weight: 1}
keyboard:
  - {room_type: study, model: desk, feature: top, weight: 3}
  - {room_type: office, model: desk, feature: top, weight: 3}
mouse:
  - {room_type: study, model: desk, feature: top, weight: 3}
  - {room_type: office, model: desk, feature: top, weight: 3}
headphones:
  - {room_type: study, model: desk, feature: top, weight: 2}
  - {room_type: bedroom, model: nightstand, feature: top, weight: 2}
  - {room_type: living_room, model: sofa, feature: top, weight: 1}
camera:
  - {room_type: living_room, model: shelf, feature: inside, weight: 2}
  - {room_type: study, model: shelf, feature: inside, weight: 1}
  - {room_type: bedroom, model: dresser, feature: inside, weight: 1}
portable_speaker:
  - {room_type: living_room, model: shelf, feature: top, weight: 2}
  - {room_type: bedroom, model: nightstand, feature: top, weight: 1}
  - {room_type: kitchen, model: counter, feature: top, weight: 1}
router:
  - {room_type: living_room, model: tv_stand, feature: top, weight: 2}
  - {room_type: study, model: shelf, feature: top, weight: 2}
hard_drive:
  - {room_type: study, model: desk, feature: top, weight: 2}
  - {room_type: office, model: desk, feature: top, weight: 2}
usb_drive:
  - {room_type: study, model: desk, feature: top, weight: 2}
  - {room_type: office, model: desk, feature: top, weight: 2}
game_console:
  - {room_type: living_room, model: tv_stand, feature: inside, weight: 3}
  - {room_type: living_room, model: tv_stand, feature: top, weight: 2}
video_game:
  - {room_type: living_room, model: tv_stand, feature: inside, weight: 3}
  - {room_type: kids_room, model: shelf, feature: inside, weight: 2}
desk_lamp:
  - {room_type: study, model: desk, feature: top, weight: 3}
  - {room_type: office, model: desk, feature: top, weight: 2}
  - {room_type: bedroom, model: nightstand, feature: top, weight: 1}
watch:
  - {room_type: bedroom, model: nightstand, feature: top, weight: 3}
  - {room_type: bedroom, model: dresser, feature: top, weight: 2}
toaster:
  - {room_type: kitchen, model: counter, feature: top, weight: 5}
coffee_machine:
  - {room_type: kitchen, model: counter, feature: top, weight: 5}
kettle:
  - {room_type: kitchen, model: counter, feature: top, weight: 5}
electronic_cable:
  - {room_type: study, model: desk, feature: top, weight: 2}
  - {room_type: bedroom, model: nightstand, feature: inside, weight: 1}
  - {room_type: office, model: desk, feature: bottom, weight: 1}
stuffed_toy:
  - {room_type: kids_room, model: bed, feature: top, weight: 4}
  - {room_type: kids_room, model: shelf, feature: inside, weight: 2}
  - {room_type: living_room, model: sofa, feature: top, weight: 1}
action_figure:
  - {room_type: kids_room, model: shelf, feature: inside, weight: 3}
  - {room_type: kids_room, model: desk, feature: top, weight: 1}
board_game:
  - {room_type: living_room, model: shelf, feature: inside, weight: 3}
  - {room_type: kids_room, model: shelf, feature: inside, weight: 2}
card_game:
  - {room_type: living_room, model: shelf, feature: inside, weight: 2}
  - {room_type: living_room, model: coffee_table, feature: top, weight: 1}
rubiks_cube:
  - {room_type: kids_room, model: desk, feature: top, weight: 2}
  - {room_type: kids_room, model: shelf, feature: inside, weight: 1}
lego_duplo:
  - {room_type: kids_room, model: shelf, feature: inside, weight: 2}
  - {room_type: kids_room, model: bed, feature: bottom, weight: 2}
toy_vehicle:
  - {room_type: kids_room, model: shelf, feature: inside, weight: 2}
  - {room_type: kids_room, model: bed, feature: bottom, weight: 1}
  - {room_type: living_room, model: sofa, feature: bottom, weight: 1}
toy_airplane:
  - {room_type: kids_room, model: shelf, feature: top, weight: 2}
  - {room_type: kids_room, model: shelf, feature: inside, weight: 1}
toy_animal:
  - {room_type: kids_room, model: shelf, feature: inside, weight: 2}
  - {room_type: kids_room, model: bed, feature: top, weight: 1}
jenga:
  - {room_type: living_room, model: shelf, feature: inside, weight: 2}
  - {room_type: kids_room, model: shelf, feature: inside, weight: 1}
puzzle_game:
  - {room_type: living_room, model: shelf, feature: inside, weight: 2}
  - {room_type: kids_room, model: shelf, feature: inside, weight: 2}
toy_instrument:
  - {room_type: kids_room, model: shelf, feature: inside, weight: 2}
  - {room_type: kids_room, model: bed, feature: bottom, weight: 1}
tennis_ball:
  - {room_type: garage, model: shelf, feature: inside, weight: 2}
  - {room_type: kids_room, model: bed, feature: bottom, weight: 1}
baseball:
  - {room_type: garage, model: shelf, feature: inside, weight: 2}
  - {room_type: kids_room, model: shelf, feature: inside, weight: 1}
toy_basketball:
  - {room_type: garage, model: shelf, feature: sides, weight: 2}
  - {room_type: kids_room, model: bed, feature: sides, weight: 2}
crayon:
  - {room_type: kids_room, model: desk, feature: top, weight: 3}
  - {room_type: kids_room, model: shelf, feature: inside, weight: 1}
pencil:
  - {room_type: study, model: desk, feature: top, weight: 3}
  - {room_type: kids_room, model: desk, feature: top, weight: 2}
folder:
  - {room_type: office, model: desk, feature: top, weight: 2}
  - {room_type: study, model: shelf, feature: inside, weight: 2}
newspaper:
  - {room_type: living_room, model: coffee_table, feature: top, weight: 3}
  - {room_type: living_room, model: sofa, feature: top, weight: 1}
  - {room_type: dining_room, model: table, feature: top, weight: 1}
picture_frame:
  - {room_type: living_room, model: shelf, feature: top, weight: 2}
  - {room_type: bedroom, model: nightstand, feature: top, weight: 1}
  - {room_type: living_room, model: tv_stand, feature: top, weight: 1}
credit_card:
  - {room_type: hall, model: dresser, feature: top, weight: 2}
  - {room_type: bedroom, model: nightstand, feature: inside, weight: 1}
  - {room_type: study, model: desk, feature: top, weight: 1}
banana:
  - {room_type: kitchen, model: counter, feature: top, weight: 3}
  - {room_type: dining_room, model: table, feature: top, weight: 1}
egg_carton:
  - {room_type: kitchen, model: fridge, feature: inside, weight: 5}
butter:
  - {room_type: kitchen, model: fridge, feature: inside, weight: 5}
tomato:
  - {room_type: kitchen, model: fridge, feature: inside, weight: 3}
  - {room_type: kitchen, model: counter, feature: top, weight: 2}
bottle:
  - {room_type: kitchen, model: counter, feature: top, weight: 2}
  - {room_type: kitchen, model: fridge, feature: inside, weight: 2}
bowl:
  - {room_type: kitchen, model: kitchen_cabinet, feature: inside, weight: 4}
  - {room_type: dining_room, model: table, feature: top, weight: 1}
clock:
  - {room_type: bedroom, model: nightstand, feature: top, weight: 3}
  - {room_type: living_room, model: shelf, feature: top, weight: 1}
bag:
  - {room_type: hall, model: chair, feature: top, weight: 2}
  - {room_type: bedroom, model: wardrobe, feature: inside, weight: 1}
