# A red cube or an arched toy block to the right of a plate, as the picture shows it.
family: pick_place
relations: [right_of]
items: [block_red, block_arch]
references: [plate_white, plate_green]
