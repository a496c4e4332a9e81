# A turn step, then a pick-and-place one: the lever of the library mixer tap (on the robot's -y side)
# turned to the left of the picture, then a mug (red or white) put on a plate, both on the +y side.
family: sequence
instruction: "{step1} and {step2}"
steps:
  - family: turn
    instruction: "Turn the {part} of the {object} to the {side}"
    side: left
    tap_x: [0.44, 0.54]
    tap_y: [-0.2, -0.12]
  - family: pick_place
    instruction: "put the {item} {relation} the {reference}"
    relations: [on]
    items: [mug_red, mug_white]
    references: [plate_white, plate_green]
    item_x: [0.34, 0.44]
    item_abs_y: [0.2, 0.3]
    reference_x: [0.5, 0.6]
    reference_y: [-0.3, -0.22]
