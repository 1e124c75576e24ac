"""The tables the prior's derivation reads besides the data sets: the sources' citations, the
project's own mappings of catalogue labels onto the sources' (proxies, receptacle stand-ins) and
the feature table, for which no data set exists.

They are judgements and references, not method: :mod:`godhs_bt.reasoning.derivation` combines
them with the annotations and documents how. They sit apart so that a label added to the
catalogue is given its proxies here, beside the others, without reading the derivation.
"""

from __future__ import annotations

# ProcTHOR's room fields -> room types.
PROCTHOR_ROOMS = {
    "inKitchens": "kitchen",
    "inLivingRooms": "living_room",
    "inBedrooms": "bedroom",
    "inBathrooms": "bathroom",
}
BASE_ROOMS = tuple(PROCTHOR_ROOMS.values())

# Catalogue carrier models no source names -> the Housekeep receptacles ("room|receptacle" or all
# rooms' "receptacle") they stand for.
MODEL_SOURCES = {
    "kitchen_cabinet": ("kitchen|bottom_cabinet", "kitchen|top_cabinet"),
    "wardrobe": ("closet|bottom_cabinet", "closet|shelf"),
    "desk": ("home_office|table",),
    "side_table": ("bedroom|bottom_cabinet",),
    "tv_stand": ("living_room|bottom_cabinet", "television_room|bottom_cabinet"),
    "dresser": ("chest",),
}

# Catalogue item types absent from the sources -> the Housekeep categories closest in where they are kept.
ITEM_PROXIES = {
    "milk": ("sparkling_water", "chocolate_milk_pods"),
    "egg_carton": ("strawberry", "sparkling_water"),
    "blanket": ("cushion", "bath_sheet"),
    "shirt": ("hat", "cloth"),
    "toothbrush": ("electric_toothbrush", "toothbrush_holder"),
    "shampoo": ("hair_conditioner",),
    "wallet": ("handbag",),
    "glasses": ("magnifying_glass", "headphones"),
    "notebook": ("folder", "book"),
    "toy": ("stuffed_toy", "toy_vehicle"),
    "candle": ("candle_holder",),
    "bag": ("handbag", "backpack"),
    "basket": ("easter_basket", "storage_bin"),
    "hairdryer": ("hair_dryer",),
    "cheese": ("butter_dish", "strawberry"),
    "butter": ("butter_dish",),
    "umbrella": ("hat", "backpack"),
    "medicine": ("antidepressant", "dietary_supplement"),
    "shoe": ("sneaker",),
    "toothpaste": ("toothbrush_holder", "electric_toothbrush"),
    "razor": ("electric_toothbrush", "beard_color_gel"),
    "comb": ("hair_straightener", "hairdryer"),
    "deodorant": ("skin_moisturizer", "face_moisturizer"),
    # Clothes are kept where Housekeep's hats and gloves are (wardrobes, dressers, beds).
    "sock": ("glove", "shoe"),
    "jacket": ("hat", "backpack"),
    "trousers": ("hat", "cloth"),
    "dress": ("hat", "cloth"),
    "sweater": ("hat", "cloth"),
    "scarf": ("hat", "glove"),
    "belt": ("hat", "handbag"),
    "game_console": ("nintendo_switch", "video_game"),
    # AI2-THOR annotates their rooms but no receptacle holds them in ProcTHOR's houses.
    "boot": ("shoe",),
    "scrub_brush": ("dustpan_and_brush", "sponge"),
}

# Catalogue item types that ProcTHOR and ALFRED do not name -> the AI2-THOR object types kept in
# the same rooms and on the same furniture. They give the item ProcTHOR's room annotation and the
# curated carrier evidence (the mean over the proxies); the project's own judgement, MIT.
THOR_PROXIES = {
    "orange": ("Apple", "Tomato"),
    "banana": ("Apple", "Bread"),
    "milk": ("Egg", "Lettuce"),
    "egg_carton": ("Egg",),
    "cheese": ("Egg", "Lettuce"),
    "butter": ("Egg", "Lettuce"),
    "shoe": ("Boots",),
    "soap": ("SoapBar",),
    "toothbrush": ("SoapBar", "SoapBottle"),
    "shampoo": ("SoapBottle", "SoapBar"),
    "towel": ("Towel", "HandTowel"),
    "keys": ("KeyChain",),
    "wallet": ("CreditCard",),
    "glasses": ("Watch", "CellPhone"),
    "notebook": ("Book", "Pen"),
    "toy": ("TeddyBear",),
    "blanket": ("Pillow",),
    "medicine": ("SoapBottle", "TissueBox"),
    "toothpaste": ("SoapBottle", "SoapBar"),
    "razor": ("SoapBar", "SoapBottle"),
    "comb": ("SoapBar", "TissueBox"),
    "deodorant": ("SoapBottle",),
    "game_console": ("RemoteControl", "Laptop"),
    # Housekeep names these, but its judgements rank their rooms by popular receptacles (a backpack
    # in the bathroom, cereal in the living room); what AI2-THOR keeps alike says where they belong.
    "backpack": ("Boots", "TeddyBear"),
    "jacket": ("Boots", "TeddyBear"),
    "sock": ("Boots", "TeddyBear"),
    "belt": ("Boots", "TeddyBear"),
    "helmet": ("Boots",),
    "keyboard": ("Laptop",),
    "cereal": ("Bread", "PepperShaker"),
    "cracker_box": ("Bread", "PepperShaker"),
    "sugar_box": ("Bread", "PepperShaker"),
    "gelatin_box": ("Bread", "PepperShaker"),
    "tomato_soup_can": ("Bread", "PepperShaker"),
    "master_chef_can": ("Bread", "PepperShaker"),
    "candy_bar": ("Bread", "PepperShaker"),
    "chocolate_box": ("Bread", "PepperShaker"),
    "jar": ("Bread", "PepperShaker"),
    "coffee_pod": ("Bread", "PepperShaker"),
    "lunch_box": ("Bread", "Bowl"),
    "chopping_board": ("Knife", "Plate"),
    "toy_basketball": ("BasketBall",),
    "board_game": ("TeddyBear", "Book"),
    "electric_toothbrush": ("SoapBottle", "SoapBar"),
    "hair_conditioner": ("SoapBottle", "SoapBar"),
    "face_moisturizer": ("SoapBottle", "SoapBar"),
    "soap_dispenser": ("SoapBottle", "SoapBar"),
    "hair_straightener": ("SoapBar", "Cloth"),
    "washcloth": ("Towel", "HandTowel"),
    "sponge": ("DishSponge",),
}

# Catalogue carrier models that ProcTHOR and ALFRED name otherwise -> their receptacle types, whose
# curated evidence the model takes (ALFRED's cabinets and drawers hold what kitchen cabinets and
# dressers do; a nightstand is a side table with a drawer).
CURATED_MODELS = {
    "kitchen_cabinet": ("Cabinet",),
    "counter": ("CounterTop", "Cabinet"),
    "side_table": ("SideTable", "Drawer"),
    "dresser": ("Dresser", "Drawer"),
    "wardrobe": ("Drawer",),
    "tv_stand": ("TVStand", "Cabinet"),
}
# The carrier that makes a room a study: a label's curated evidence there (over its best receptacle's)
# is how much a study or an office claims it.
DESK = "desk"
# The carrier a restroom lacks and a bathroom has.
BATH = "bathtub"
# Where on a carrier to look, per catalogue model (GODHS paper examples; catalogue features).
FEATURES = {
    "table": {"top": 0.9, "bottom": 0.4},
    "coffee_table": {"top": 0.9, "bottom": 0.4},
    "counter": {"top": 0.9, "inside": 0.6, "sides": 0.1},
    "kitchen_cabinet": {"inside": 0.9, "top": 0.5, "sides": 0.1},
    "fridge": {"inside": 0.9, "top": 0.4, "sides": 0.1},
    "shelf": {"inside": 0.9, "top": 0.5, "sides": 0.1},
    "wardrobe": {"inside": 0.9, "top": 0.3},
    "bed": {"top": 0.9, "bottom": 0.4, "sides": 0.3},
    "sofa": {"top": 0.9, "bottom": 0.3, "sides": 0.3},
    "desk": {"top": 0.9, "bottom": 0.3},
    "nightstand": {"top": 0.9, "inside": 0.6},
    "tv_stand": {"top": 0.8, "inside": 0.6},
    "bathtub": {"top": 0.9, "sides": 0.1},
    "sink": {"top": 0.9},
    "toilet": {"top": 0.8, "sides": 0.2},
    "chair": {"top": 0.9, "bottom": 0.3},
    "dresser": {"top": 0.8, "inside": 0.8},
}

GENERIC_CARRIERS = ("table", "counter", "shelf", "kitchen_cabinet", "desk", "coffee_table", "sofa", "bed")
GENERIC_ROOMS = ("living_room", "kitchen", "bedroom", "dining_room", "study", "office", "bathroom")
GENERIC_FEATURES = {"top": 0.8, "inside": 0.5, "bottom": 0.3, "sides": 0.2}
FEATURE_THRESHOLD = 0.25

HOUSEKEEP = (
    "Housekeep (Kant et al., 'Housekeep: Tidying Virtual Households using Commonsense Reasoning', "
    "ECCV 2022), human placement annotations, file cos_eor/scripts/orm/amt_data/data.npy of its "
    "repository; MIT, see HOUSEKEEP_LICENSE"
)
PROCTHOR_ROOMS_SOURCE = (
    "ProcTHOR (Deitke et al., 'ProcTHOR: Large-Scale Embodied AI Using Procedural Generation', "
    "NeurIPS 2022), procthor/databases/placement-annotations.json; Apache-2.0, see PROCTHOR_LICENSE"
)
PROCTHOR_RECEPTACLES_SOURCE = (
    "ProcTHOR (Deitke et al., NeurIPS 2022), procthor/databases/receptacles.json; "
    "Apache-2.0, see PROCTHOR_LICENSE"
)
ALFRED = (
    "ALFRED (Shridhar et al., 'ALFRED: A Benchmark for Interpreting Grounded Instructions for "
    "Everyday Tasks', CVPR 2020), gen/constants.py VAL_RECEPTACLE_OBJECTS; MIT, see ALFRED_LICENSE"
)
