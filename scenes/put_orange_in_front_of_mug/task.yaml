# The orange in front of a mug: nearer the viewer than the mug.
family: pick_place
relations: [in_front_of]
items: [orange]
references: [mug_red, mug_white]
