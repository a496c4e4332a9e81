# An orange or a lemon (which lies on its side) lifted 10 cm off the table and held there.
family: pick_up
items: [orange, lemon]
lift_height_m: 0.10
