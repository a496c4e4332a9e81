# The green cup behind the tea box: farther from the viewer than the box.
family: pick_place
relations: [behind]
items: [cup_green]
references: [box_tea]
