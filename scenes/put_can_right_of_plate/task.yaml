# The soda can to the right of a plate, as the picture shows it.
family: pick_place
relations: [right_of]
items: [can_soda]
references: [plate_white, plate_green]
