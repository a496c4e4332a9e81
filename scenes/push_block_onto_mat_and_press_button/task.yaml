# The blue toy brick (or the green arch block) pushed onto the woven mat or the felt coaster on the robot's
# +y side, never lifted, then one button of the library panel on the -y side pressed, named by its colour.
family: sequence
instruction: "{step1}, then {step2}"
steps:
  - family: push_to
    instruction: "Push the {item} {relation} the {reference}"
    relations: [on]
    items: [block_blue, block_arch]
    references: [mat_woven, coaster_felt]
    reference_x: [0.44, 0.58]
    reference_y: [0.1, 0.2]
  - family: press
    instruction: "press the {button}"
    naming: colour
    panel_x: [0.45, 0.56]
    panel_y: [-0.2, -0.12]
