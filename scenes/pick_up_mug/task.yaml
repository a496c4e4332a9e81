# A mug (red or white) lifted 10 cm off the table and held there.
family: pick_up
items: [mug_red, mug_white]
lift_height_m: 0.10
