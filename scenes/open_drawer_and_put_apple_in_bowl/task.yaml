# The top or bottom drawer of a library drawer unit (two stacked, on the robot's -y side) pulled out past
# 60 % of its travel, then an apple (red or green) put into a bowl on the +y side (the apple the farther
# from the robot, in full view; the bowl the nearer).
family: sequence
instruction: "{step1} and {step2}"
steps:
  - family: open
    instruction: "Open the {part} of the {cabinet}"
    layouts: [stack2]
    front_y: [-0.25, -0.21]
  - family: pick_place
    instruction: "put the {item} {relation} the {reference}"
    relations: [in]
    items: [apple, apple_green]
    references: [bowl_white, bowl_wood]
    item_x: [0.48, 0.6]
    item_abs_y: [0.2, 0.3]
    reference_x: [0.36, 0.46]
    reference_y: [-0.3, -0.22]
