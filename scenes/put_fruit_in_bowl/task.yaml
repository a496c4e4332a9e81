# An orange, a lemon or a green apple into a bowl (wooden, white, or a blue one re-glazed).
family: pick_place
relations: [in]
items: [orange, lemon, apple_green]
references: [bowl_wood, bowl_white, "bowl_blue:pink"]
