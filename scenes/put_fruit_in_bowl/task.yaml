# An orange or an apple (red or green) into a bowl (wooden, white, or a blue one re-glazed).
family: pick_place
relations: [in]
items: [orange, apple, apple_green]
references: [bowl_wood, bowl_white, "bowl_blue:pink"]
