# The sponge next to a bowl (edge gap 1-10 cm).
family: pick_place
relations: [next_to]
items: [sponge]
references: [bowl_white, bowl_wood, "bowl_blue:green"]
