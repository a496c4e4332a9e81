# An apple (red or green) on a plate (white dinner plate or green side plate).
family: pick_place
relations: [on]
items: [apple, apple_green]
references: [plate_white, plate_green]
