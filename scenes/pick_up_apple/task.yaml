# An apple (red or green) lifted 10 cm off the table and held there.
family: pick_up
items: [apple, apple_green]
lift_height_m: 0.10
