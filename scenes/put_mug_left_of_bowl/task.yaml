# A mug to the left of a bowl, as the picture shows it.
family: pick_place
relations: [left_of]
items: [mug_red, mug_white]
references: [bowl_blue, bowl_white, bowl_wood]
