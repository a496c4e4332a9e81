# A toy cube (red or natural wood) put into a bowl on the robot's +y side (the bowl the nearer the robot:
# farther from the camera, where it hides no cube behind it), then the top drawer of a library drawer unit (two stacked, on the -y side; the
# bottom one's low handle brings the arm down past the +y side) pulled out past 60 % of its travel.
family: sequence
instruction: "{step1} and {step2}"
steps:
  - family: pick_place
    instruction: "Put the {item} {relation} the {reference}"
    relations: [in]
    items: [block_red, block_natural]
    references: [bowl_white, bowl_wood]
    item_x: [0.48, 0.6]
    item_abs_y: [0.2, 0.3]
    reference_x: [0.36, 0.46]
    reference_y: [-0.3, -0.22]
  - family: open
    instruction: "open the {part} of the {cabinet}"
    layouts: [stack2]
    targets: [top]
    front_y: [-0.25, -0.21]
