# Three steps: a toy cube put on the felt coaster on the robot's +y side, one button of the library panel
# (near the robot, between the two, named by its colour) pressed, then an open drawer of a library drawer unit
# (the top one of two stacked, on the -y side) pushed shut.
family: sequence
instruction: "{step1}, {step2} and {step3}"
steps:
  - family: pick_place
    instruction: "Put the {item} {relation} the {reference}"
    relations: [on]
    items: [block_red, block_natural]
    references: [coaster_felt]
    item_x: [0.34, 0.42]
    item_abs_y: [0.24, 0.3]
    reference_x: [0.5, 0.6]
    reference_y: [-0.3, -0.24]
  - family: press
    instruction: "press the {button}"
    naming: colour
    panel_x: [0.34, 0.4]
    panel_y: [0.04, 0.1]
  - family: close
    instruction: "close the {part} of the {cabinet}"
    layouts: [stack2]
    targets: [top]
    front_y: [-0.25, -0.21]
