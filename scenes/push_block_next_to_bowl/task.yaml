# A toy cube (red or natural wood) pushed along the table next to a bowl (edge gap 1-10 cm), never lifted.
family: push_to
relations: [next_to]
items: [block_red, block_natural]
references: [bowl_white, bowl_wood, bowl_blue]
