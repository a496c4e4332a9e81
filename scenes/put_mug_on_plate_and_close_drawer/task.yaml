# A mug (red or white) put on a plate on the robot's +y side, then an open drawer of a library drawer unit
# (two or three stacked, on the -y side; not the bottom one, whose low handle brings the arm down past
# the mug) pushed shut: two steps, two rounds.
family: sequence
instruction: "{step1} and {step2}"
steps:
  - family: pick_place
    instruction: "Put the {item} {relation} the {reference}"
    relations: [on]
    items: [mug_red, mug_white]
    references: [plate_white, plate_green]
    item_x: [0.34, 0.44]
    item_abs_y: [0.2, 0.3]
    reference_x: [0.5, 0.6]
    reference_y: [-0.3, -0.22]
  - family: close
    instruction: "close the {part} of the {cabinet}"
    layouts: [stack2, stack3]
    targets: [middle, top]
    front_y: [-0.25, -0.21]
