# A slide step, then a pick_up one (pick_up only as the last step: its success holds the item up): the
# lid of the library sliding box (on the robot's -y side) slid open, then a toy cube (red or natural
# wood) on the +y side picked up and held above the table.
family: sequence
instruction: "{step1}, then {step2}"
# Low clutter only (the sequence's default minus can_soda and cup_green, as the pick_up family's own list
# has none tall): a can or cup in front of the 3.2 cm cube hides it, and a box lifted from the picture
# then lands on the can (dev seeds 5024, 5033, 5042: the oracle's pick_up never reached the block).
distractor_objects: [banana, carrot, lemon, sponge]
steps:
  - family: slide
    instruction: "Slide the {part} of the {object} {to}"
    to: open
    box_y: [-0.2, -0.12]
  - family: pick_up
    instruction: "pick up the {item}"
    items: [block_red, block_natural]
    item_y: [0.14, 0.22]
