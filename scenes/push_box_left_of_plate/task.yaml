# The tea box pushed to the left of a plate, as the picture shows it, never lifted.
family: push_to
relations: [left_of]
items: [box_tea]
references: [plate_white, plate_green]
