# Breadth: the item, the reference and the relation drawn per seed (a reference fitting the relation,
# an item fitting the reference). "Place" rather than "Put": no instruction reads as a named task's.
family: pick_place
instruction: "Place the {item} {relation} the {reference}"
relations: [in, on, next_to, left_of, right_of, in_front_of, behind]
items: [block_red, block_natural, block_blue, apple, orange, lemon, mug_red, cup_green, sponge]
references: [bowl_blue, bowl_white, bowl_wood, basket, plate_white, plate_green, coaster_felt, mug_white, box_tea]
