# A toy cube on the felt coaster (a flat support fixed to the table).
family: pick_place
relations: [on]
items: [block_red, block_natural]
references: [coaster_felt]
